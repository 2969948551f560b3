// fleet_bench [--mornings N] [--first-seed S] [--replan-actions K]
//
// N seeded random care-home mornings (bench/gen/carehome.h), each served by 1, 2 and 3
// robots of mixed abilities under chop's fleet policy (categories, soonest finish,
// preemption) and the quickest-finish baseline (each request in arrival order to the
// robot that would finish it first, kept there, no categories), with the fleet's lower
// bound (exec/fleet_bound.h) under chop's run. Prints the mean response per category for
// each, the targets, and how many runs the independent replay of the concurrency
// rule (tests/exec/fleet_replay.h) accepted. Then times the replans of 3 robots with 30
// open requests (processor time of each next_action() call that replanned).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "exec/fleet_bound.h"
#include "exec/fleet_simulation.h"
#include "exec/fleet_replay.h"
#include "gen/carehome.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "priority/table.h"

namespace {

using namespace chop;

std::string carehome_file(const std::string& f) { return std::string(CHOP_SOURCE_DIR) + "/examples/carehome/" + f; }

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long arg(int argc, char** argv, const char* name, long fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::strtol(argv[i + 1], nullptr, 10);
  return fallback;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

struct Loaded {
  lang::Model model;
  priority::PriorityTable table;
  exec::Durations durations;
  exec::EventsFile events;
  logic::FunctionTable functions;
  exec::Roster roster;
  std::vector<lang::TermId> tasks;

  explicit Loaded(const chop_bench::CarehomeMorning& m) {
    diag::DiagnosticSink sink;
    lang::load_domain_file(model, carehome_file("domain.jshop"), sink);
    lang::load_problem_text(model, "carehome.jshop", m.problem, sink);
    table = priority::read_priorities_file(carehome_file("carehome.priorities"));
    durations = exec::read_durations_file(carehome_file("carehome.durations"));
    events = exec::read_events_text("carehome.events", m.events, *model.terms);
    roster = exec::read_roster(*model.terms, model.problems.front(), part());
    tasks = exec::task_atoms(part().tasks);
  }
  const lang::ProblemPart& part() const { return model.problems.front().parts.front(); }
  exec::SimResult run(exec::FleetPolicy policy, bool record) const {
    exec::FleetSimOptions o;
    o.policy = policy;
    o.preempt_rank = policy == exec::FleetPolicy::QUICKEST_FINISH ? 0 : 1;
    o.durations = &durations;
    o.log = false;
    o.record_worlds = record;
    return exec::simulate_fleet(model, functions, &table, roster, part().atoms, tasks, events.events, o);
  }
};

// Sums of response per category over every request done, and per morning totals.
struct Figures {
  std::map<std::string, double> sum;
  std::map<std::string, std::size_t> count;
  std::vector<double> totals;  // per morning: total response
  std::size_t not_done = 0;
  void add(const exec::SimResult& r) {
    for (const auto& e : r.schedule.entries) {
      if (e.status != exec::RequestStatus::DONE) {
        ++not_done;
        continue;
      }
      sum[e.category] += e.response;
      ++count[e.category];
    }
    totals.push_back(r.schedule.totals.total_response);
  }
  double mean(const std::string& c) const {
    auto it = count.find(c);
    return it == count.end() || it->second == 0 ? 0.0 : sum.at(c) / static_cast<double>(it->second);
  }
};

struct BoundFigures {
  std::map<std::string, double> sum;
  std::map<std::string, std::size_t> count;
  std::vector<double> totals;
  void add(const exec::FleetBound& b, const exec::SimResult& run) {
    for (const auto& q : run.requests) {
      if (b.shortest[q.id] < 0) continue;
      sum[q.category] += b.shortest[q.id];
      ++count[q.category];
    }
    totals.push_back(b.total);
  }
  double mean(const std::string& c) const {
    auto it = count.find(c);
    return it == count.end() || it->second == 0 ? 0.0 : sum.at(c) / static_cast<double>(it->second);
  }
};

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

const char* kCategories[] = {"emergency", "real-time", "daily"};

void mornings(long n, long first) {
  Figures chop_f[4], qf_f[4];
  BoundFigures bound_f[4];
  std::vector<double> ratio_to_bound[4];  // chop's total / the bound, per morning
  std::size_t runs = 0, replayed = 0, violations = 0, requests = 0, falls = 0;
  std::string first_violation;
  double t0 = cpu_seconds();
  for (long s = first; s < first + n; ++s) {
    for (int k = 1; k <= 3; ++k) {
      chop_bench::CarehomeMorning m = chop_bench::random_carehome_morning(static_cast<std::uint64_t>(s), k);
      if (k == 1) {
        requests += static_cast<std::size_t>(m.requests);
        falls += static_cast<std::size_t>(m.falls);
      }
      Loaded l(m);
      exec::SimResult chop_run = l.run(exec::FleetPolicy::PRIORITY, true);
      exec::SimResult qf_run = l.run(exec::FleetPolicy::QUICKEST_FINISH, false);
      for (const exec::SimResult* r : {&chop_run, &qf_run}) {
        ++runs;
        test::ReplayReport rep = test::replay_concurrency(l.model, l.functions, l.roster, l.part().atoms, l.events.events, *r);
        replayed += rep.actions;
        if (!rep.ok()) {
          ++violations;
          if (first_violation.empty()) first_violation = "seed " + std::to_string(s) + ", " + std::to_string(k) + " robots: " + rep.problems.front();
        }
      }
      exec::FleetBound b = exec::fleet_bound(l.model, l.functions, l.roster, chop_run, &l.durations, search::SearchLimits{1, 0.0, 200'000, 1'000'000});
      chop_f[k].add(chop_run);
      qf_f[k].add(qf_run);
      bound_f[k].add(b, chop_run);
      if (b.total > 0) ratio_to_bound[k].push_back(chop_run.schedule.totals.total_response / b.total);
    }
  }
  double secs = cpu_seconds() - t0;
  std::printf("fleet_bench: %ld care-home mornings (seeds %ld..%ld), %.1f requests and %.2f falls a morning, each served by 1, 2 and 3 robots (%.0f s processor time)\n\n",
              n, first, first + n - 1, static_cast<double>(requests) / static_cast<double>(n), static_cast<double>(falls) / static_cast<double>(n), secs);
  std::printf("mean response (minutes) per category; total: mean total response a morning\n");
  std::printf("  %-7s %-17s %10s %10s %10s %10s %9s\n", "robots", "policy", "emergency", "real-time", "daily", "total", "not done");
  for (int k = 1; k <= 3; ++k) {
    auto line = [&](const char* name, auto& f, std::size_t not_done) {
      std::printf("  %-7d %-17s", k, name);
      for (const char* c : kCategories) std::printf(" %10.2f", f.mean(c));
      std::printf(" %10.2f %9zu\n", mean_of(f.totals), not_done);
    };
    line("chop", chop_f[k], chop_f[k].not_done);
    line("quickest-finish", qf_f[k], qf_f[k].not_done);
    line("lower bound", bound_f[k], 0);
  }
  std::printf("\ntargets:\n");
  double e1 = chop_f[1].mean("emergency"), e2 = chop_f[2].mean("emergency");
  std::printf("  chop's emergency mean, 2 robots / 1 robot: %.3f (target <= 0.6)\n", e1 > 0 ? e2 / e1 : 0.0);
  for (int k = 1; k <= 3; ++k)
    std::printf("  %d robot%s: chop's emergency mean %.2f, quickest-finish's %.2f (target: chop's below)\n", k, k == 1 ? "" : "s", chop_f[k].mean("emergency"),
                qf_f[k].mean("emergency"));
  for (int k = 1; k <= 3; ++k)
    std::printf("  %d robot%s: chop's total response / the bound, mean over mornings %.3f, median %.3f, worst %.3f (target <= 1.25 on average)\n", k,
                k == 1 ? "" : "s", mean_of(ratio_to_bound[k]), percentile(ratio_to_bound[k], 0.5), percentile(ratio_to_bound[k], 1.0));
  std::printf("  replay of the concurrency rule: %zu runs, %zu actions, %zu runs broke it%s%s\n", runs, replayed, violations,
              violations ? "; first: " : "", first_violation.c_str());
}

// 3 robots with 30 open requests: 30 at 0, the next one arriving each time one is done,
// every fifth action failing with nothing changed (a replan inside a request).
void replan_timing(long actions) {
  std::vector<double> ms;
  uint64_t planner_calls = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    chop_bench::CarehomeMorning m = chop_bench::random_carehome_morning(seed, 3, 30 + static_cast<int>(actions));
    Loaded l(m);
    exec::FleetOptions fo;
    fo.base.log = false;
    fo.base.duration = [&](lang::TermId a, double cost) { return exec::action_duration(*l.model.terms, &l.durations, a, cost); };
    exec::Fleet fleet(l.model, l.functions, &l.table, l.roster, l.part().atoms, fo);
    std::vector<const exec::Event*> later;
    for (lang::TermId t : l.tasks) fleet.submit(t, 0);
    std::size_t open = l.tasks.size();
    for (const auto& e : l.events.events) {
      if (e.kind == exec::EventKind::FAIL) continue;
      if (open < 30) {
        if (e.kind == exec::EventKind::CHANGE) fleet.change_world(e.change, 0);
        else {
          fleet.submit(e.task, 0);
          ++open;
        }
      } else {
        later.push_back(&e);
      }
    }
    std::size_t next = 0;
    std::vector<double> busy_until(3, -1);
    double t = 0;
    auto count_open = [&] {
      std::size_t o = 0;
      for (const auto& q : fleet.requests()) o += !exec::is_finished(q.status);
      return o;
    };
    long done = 0;
    for (long step = 0; step < 20 * actions && done < actions; ++step) {
      // Every free robot asks; each call that replans with 30 open is timed.
      for (std::size_t r = 0; r < 3; ++r) {
        if (busy_until[r] >= 0) continue;
        std::size_t o = count_open();
        uint64_t before = fleet.stats().replans, calls = fleet.stats().planner_calls;
        double c0 = cpu_seconds();
        auto a = fleet.next_action(r, t);
        double c = cpu_seconds() - c0;
        if (fleet.stats().replans > before && o == 30) {
          ms.push_back(1e3 * c);
          planner_calls += fleet.stats().planner_calls - calls;
        }
        if (a) busy_until[r] = t + exec::action_duration(*l.model.terms, &l.durations, a->action, a->cost);
      }
      // The robot that finishes first reports.
      std::size_t who = 3;
      for (std::size_t r = 0; r < 3; ++r)
        if (busy_until[r] >= 0 && (who == 3 || busy_until[r] < busy_until[who])) who = r;
      if (who == 3) break;
      t = busy_until[who];
      busy_until[who] = -1;
      if (++done % 5 == 0) fleet.action_failed(who, {}, t);
      else fleet.action_done(who, t);
      if (count_open() < 30) {
        while (next < later.size() && later[next]->kind == exec::EventKind::CHANGE) fleet.change_world(later[next++]->change, t);
        if (next < later.size()) fleet.submit(later[next++]->task, t);
      }
    }
  }
  double mean = mean_of(ms);
  std::printf("\nreplanning with 3 robots and 30 open requests (processor time of each next_action() that replanned; seeds 1..10, a request\n"
              "arriving as one is done, every fifth action failing): %zu replans, median %.3f ms, p99 %.3f ms, mean %.3f ms, max %.3f ms;\n"
              "%.1f planner calls a replan (the rest remembered from earlier replans)\n",
              ms.size(), percentile(ms, 0.5), percentile(ms, 0.99), mean, percentile(ms, 1.0),
              static_cast<double>(planner_calls) / static_cast<double>(std::max<std::size_t>(1, ms.size())));
}

}  // namespace

int main(int argc, char** argv) {
  const long n = arg(argc, argv, "--mornings", 1000);
  const long first = arg(argc, argv, "--first-seed", 1);
  const long actions = arg(argc, argv, "--replan-actions", 300);
  if (n > 0) mornings(n, first);
  if (actions > 0) replan_timing(actions);
  return 0;
}
