#include "exec/fleet_bound.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;
using lang::TermKind;

namespace {

// The predicates that say where each robot is: binary, with exactly one atom for every
// robot in the initial world, `(at r1 dock)`.
std::vector<lang::SymbolId> position_predicates(const lang::TermStore& ts, const Roster& roster, const std::vector<TermId>& world) {
  std::map<lang::SymbolId, std::vector<int>> count;  // predicate -> atoms per robot
  for (TermId a : world) {
    if (ts.kind(a) != TermKind::CONS) continue;
    std::vector<TermId> items = ts.elements(a);
    if (items.size() != 3) continue;
    int r = roster.find(items[1]);
    if (r < 0) continue;
    auto& c = count[ts.symbol_of(items[0])];
    c.resize(roster.robots.size(), 0);
    ++c[static_cast<std::size_t>(r)];
  }
  std::vector<lang::SymbolId> out;
  for (const auto& [pred, per_robot] : count)
    if (std::all_of(per_robot.begin(), per_robot.end(), [](int n) { return n == 1; })) out.push_back(pred);
  return out;
}

// Every place a robot could stand at: the places the position predicates name, and the
// constants that share an atom with one of them (the rooms of a distance table).
std::vector<TermId> places(const lang::TermStore& ts, const Roster& roster, const std::vector<lang::SymbolId>& preds, const std::vector<TermId>& world) {
  std::set<TermId> named;
  for (TermId a : world) {
    if (ts.kind(a) != TermKind::CONS) continue;
    std::vector<TermId> items = ts.elements(a);
    if (items.size() == 3 && std::find(preds.begin(), preds.end(), ts.symbol_of(items[0])) != preds.end()) named.insert(items[2]);
  }
  std::set<TermId> all = named;
  for (TermId a : world) {
    if (ts.kind(a) != TermKind::CONS) continue;
    std::vector<TermId> items = ts.elements(a);
    if (std::none_of(items.begin() + 1, items.end(), [&](TermId t) { return named.count(t) != 0; })) continue;
    for (std::size_t i = 1; i < items.size(); ++i)
      if (ts.kind(items[i]) == TermKind::SYMBOL && roster.find(items[i]) < 0) all.insert(items[i]);
  }
  return {all.begin(), all.end()};
}

// The world with robot `r` moved to `place` under every position predicate.
std::vector<TermId> placed(lang::TermStore& ts, const std::vector<lang::SymbolId>& preds, const Robot& robot, TermId place, const std::vector<TermId>& world) {
  std::vector<TermId> out;
  for (TermId a : world) {
    if (ts.kind(a) == TermKind::CONS) {
      std::vector<TermId> items = ts.elements(a);
      if (items.size() == 3 && items[1] == robot.name && std::find(preds.begin(), preds.end(), ts.symbol_of(items[0])) != preds.end()) {
        out.push_back(ts.list({items[0], items[1], place}));
        continue;
      }
    }
    out.push_back(a);
  }
  return with_self(ts, std::move(out), &robot);
}

// Total response of jobs (arrival, size) on one machine of `speed`, shortest remaining first.
double srpt_total(std::vector<std::pair<double, double>> jobs, double speed) {
  std::sort(jobs.begin(), jobs.end());
  std::multimap<double, double> open;  // remaining work -> arrival
  double t = 0.0, total = 0.0;
  std::size_t next = 0;
  while (next < jobs.size() || !open.empty()) {
    if (open.empty()) t = std::max(t, jobs[next].first);
    while (next < jobs.size() && jobs[next].first <= t) {
      open.emplace(jobs[next].second, jobs[next].first);
      ++next;
    }
    auto job = open.begin();
    double finish = t + job->first / speed;
    double arrival_next = next < jobs.size() ? jobs[next].first : std::numeric_limits<double>::infinity();
    if (finish <= arrival_next) {
      total += finish - job->second;
      t = finish;
      open.erase(job);
    } else {
      double left = job->first - (arrival_next - t) * speed;
      double arrived = job->second;
      open.erase(job);
      open.emplace(left, arrived);
      t = arrival_next;
    }
  }
  return total;
}

}  // namespace

FleetBound fleet_bound(const lang::Model& model, const logic::FunctionTable& functions, const Roster& roster, const SimResult& run,
                       const Durations* durations, const search::SearchLimits& limits) {
  lang::TermStore& ts = *model.terms;
  FleetBound b;
  const std::vector<TermId>& initial = run.arrival_worlds.empty() ? run.final_world : run.arrival_worlds.front();
  std::vector<lang::SymbolId> preds = position_predicates(ts, roster, initial);
  std::vector<TermId> where = places(ts, roster, preds, initial);
  search::Planner planner(model, functions);
  search::SearchLimits lim = limits;
  lim.max_plans = 1;
  std::vector<std::pair<double, double>> jobs;
  b.shortest.assign(run.requests.size(), -1.0);
  for (const Request& q : run.requests) {
    if (q.id >= run.arrival_worlds.size()) continue;
    lang::TaskTree tasks = list_tree(true);
    tasks.children.push_back(atom_tree(ts, q.task, false));
    double best = -1.0;
    for (const Robot& robot : roster.robots) {
      std::vector<TermId> spots = preds.empty() ? std::vector<TermId>{0} : where;
      for (TermId place : spots) {
        std::vector<TermId> world = place ? placed(ts, preds, robot, place, run.arrival_worlds[q.id]) : with_self(ts, run.arrival_worlds[q.id], &robot);
        search::SearchResult res;
        try {
          res = planner.plan_part(world, tasks, lim);
        } catch (const search::PlanningError&) {
          continue;
        }
        if (res.plans.empty()) continue;
        double d = 0.0;
        for (const auto& step : res.plans.front().steps) d += action_duration(ts, durations, step.action, step.cost);
        if (best < 0 || d < best) best = d;
      }
    }
    b.shortest[q.id] = best;
    if (best < 0) continue;
    b.sum_shortest += best;
    jobs.push_back({q.arrival, best});
  }
  b.srpt = srpt_total(jobs, static_cast<double>(roster.robots.size()));
  b.total = std::max(b.sum_shortest, b.srpt);
  // Per category, as run_figures() orders them.
  b.figures = run_figures(run);
  for (YardstickFigure& f : b.figures) f.response = 0.0;
  b.figures.front().response = b.total;
  for (const Request& q : run.requests) {
    if (b.shortest[q.id] < 0) continue;
    for (std::size_t i = 1; i < b.figures.size(); ++i)
      if (b.figures[i].category == q.category) b.figures[i].response += b.shortest[q.id];
  }
  std::string pred_names;
  for (lang::SymbolId p : preds) pred_names += (pred_names.empty() ? "" : ", ") + model.name(p);
  b.method = "lower bound: each request from its arrival on the robot with the shortest plan for it from any of " + std::to_string(where.size()) +
             " places" + (pred_names.empty() ? "" : " (" + pred_names + ")") + ", and the " + std::to_string(roster.robots.size()) +
             " robots as one machine that fast, shortest remaining first";
  return b;
}

}  // namespace chop::exec
