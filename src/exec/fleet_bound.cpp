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

// The atoms of `world` that mention `robot` (its place, what it holds, what it can do).
bool mentions(const lang::TermStore& ts, TermId atom, TermId robot) {
  if (ts.kind(atom) != TermKind::CONS) return false;
  std::vector<TermId> items = ts.elements(atom);
  return std::find(items.begin() + 1, items.end(), robot) != items.end();
}

// The world a request arrived in, with `robot` as it started the morning (its own atoms
// from the initial world: what it can do, free hands) but standing at `place`.
std::vector<TermId> relaxed(lang::TermStore& ts, const std::vector<lang::SymbolId>& preds, const Robot& robot, TermId place,
                            const std::vector<TermId>& initial, const std::vector<TermId>& arrival) {
  std::vector<TermId> out;
  for (TermId a : arrival)
    if (!mentions(ts, a, robot.name)) out.push_back(a);
  for (TermId a : initial) {
    if (!mentions(ts, a, robot.name)) continue;
    std::vector<TermId> items = ts.elements(a);
    if (items.size() == 3 && items[1] == robot.name && std::find(preds.begin(), preds.end(), ts.symbol_of(items[0])) != preds.end())
      out.push_back(ts.list({items[0], items[1], place}));
    else
      out.push_back(a);
  }
  return with_self(ts, std::move(out), &robot);
}

// Where `robot` stands in `world` (under the first position predicate), or 0.
TermId place_of(const lang::TermStore& ts, const std::vector<lang::SymbolId>& preds, TermId robot, const std::vector<TermId>& world) {
  for (TermId a : world) {
    if (ts.kind(a) != TermKind::CONS) continue;
    std::vector<TermId> items = ts.elements(a);
    if (items.size() == 3 && items[1] == robot && std::find(preds.begin(), preds.end(), ts.symbol_of(items[0])) != preds.end()) return items[2];
  }
  return 0;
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
  search::Planner planner(model, functions);
  search::SearchLimits lim = limits;
  lim.max_plans = 1;
  // Planned for `robot` from `place`: the plan's duration, and every place the robot
  // stands at along it; nullopt when it does not plan.
  struct Try {
    double duration = 0.0;
    std::vector<TermId> visited;
  };
  auto attempt = [&](const Request& q, const Robot& robot, TermId place) -> std::optional<Try> {
    std::vector<TermId> world = preds.empty() ? with_self(ts, run.arrival_worlds[q.id], &robot)
                                              : relaxed(ts, preds, robot, place, initial, run.arrival_worlds[q.id]);
    lang::TaskTree tasks = list_tree(true);
    tasks.children.push_back(atom_tree(ts, q.task, false));
    search::SearchResult res;
    try {
      res = planner.plan_part(world, tasks, lim);
    } catch (const search::PlanningError&) {
      return std::nullopt;
    }
    if (res.plans.empty()) return std::nullopt;
    Try t;
    World w(world);
    for (const auto& step : res.plans.front().steps) {
      t.duration += action_duration(ts, durations, step.action, step.cost);
      if (std::optional<ActionEffects> fx = action_effects(model, functions, w.atoms(), step.action, nullptr)) w.apply(fx->changes);
      if (TermId p = place_of(ts, preds, robot.name, w.atoms())) t.visited.push_back(p);
    }
    return t;
  };
  std::vector<const Request*> requests;
  for (const Request& q : run.requests)
    if (q.id < run.arrival_worlds.size()) requests.push_back(&q);
  // The places a robot can start a request from: where it starts the morning, or any
  // place the plans of the requests take a robot to (it may have been called away from
  // there at an action boundary). Grown until no plan reaches a new place.
  std::set<TermId> places;
  for (const Robot& robot : roster.robots)
    if (TermId p = place_of(ts, preds, robot.name, initial)) places.insert(p);
  for (std::size_t round = 0; round < 8 && !preds.empty(); ++round) {
    std::set<TermId> grown = places;
    for (const Request* q : requests)
      for (const Robot& robot : roster.robots)
        for (TermId place : places)
          if (std::optional<Try> t = attempt(*q, robot, place)) grown.insert(t->visited.begin(), t->visited.end());
    if (grown.size() == places.size()) break;
    places = std::move(grown);
  }
  std::vector<std::pair<double, double>> jobs;
  b.shortest.assign(run.requests.size(), -1.0);
  for (const Request* q : requests) {
    double best = -1.0;
    for (const Robot& robot : roster.robots) {
      std::vector<TermId> starts = preds.empty() ? std::vector<TermId>{0} : std::vector<TermId>(places.begin(), places.end());
      for (TermId place : starts)
        if (std::optional<Try> t = attempt(*q, robot, place); t && (best < 0 || t->duration < best)) best = t->duration;
    }
    b.shortest[q->id] = best;
    if (best < 0) continue;
    b.sum_shortest += best;
    jobs.push_back({q->arrival, best});
  }
  b.srpt = srpt_total(jobs, static_cast<double>(roster.robots.size()));
  b.total = std::max(b.sum_shortest, b.srpt);
  // Per category, as run_figures() orders them.
  b.figures = run_figures(run);
  for (YardstickFigure& f : b.figures) f.response = 0.0;
  b.figures.front().response = b.total;
  for (const Request* q : requests) {
    if (b.shortest[q->id] < 0) continue;
    for (std::size_t i = 1; i < b.figures.size(); ++i)
      if (b.figures[i].category == q->category) b.figures[i].response += b.shortest[q->id];
  }
  std::string pred_names;
  for (lang::SymbolId p : preds) pred_names += (pred_names.empty() ? "" : ", ") + model.name(p);
  b.method = "lower bound: each request from its arrival, on the robot with the shortest plan for it, as the robot started the morning but standing at any of the " +
             std::to_string(places.size()) + " places" + (pred_names.empty() ? "" : " (" + pred_names + ")") +
             " a robot can start a request from; and the " + std::to_string(roster.robots.size()) +
             " robots as one machine that fast serving the shortest remaining first";
  return b;
}

}  // namespace chop::exec
