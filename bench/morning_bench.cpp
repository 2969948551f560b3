// morning_bench [--mornings N] [--first-seed S] [--deadlines PERCENT] [--replans K] [--list-later] [--no-yardstick]
//
// Runs N seeded random mornings (bench/gen/morning.h) of 4 to 10 requests (4 + seed % 7)
// under four policies, the priority executive with the table's order and with the
// optimal order, arrival order and JSHOP2-style interleaving, and the clairvoyant
// yardstick; prints each policy's mean and worst response per category and its mean and
// worst ratio to the clairvoyant, per category and in total. Then times the replans with
// the optimal order and 20 open requests while the robot works (K arrivals on each of 10
// mornings), with and without the plans remembered between replans.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "lang/printer.h"
#include "morning_support.h"

namespace {

using namespace chop;

struct Figures {
  std::size_t count = 0;
  double sum = 0, worst = 0;
  void add(double v) {
    ++count;
    sum += v;
    worst = std::max(worst, v);
  }
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

struct PolicyFigures {
  std::string name;
  std::map<std::string, Figures> response;  // per category: each request's response
  Figures total_ratio;                      // per morning: total response / clairvoyant
  std::map<std::string, Figures> ratio;     // per category and morning
  std::size_t infinite_ratios = 0;          // the clairvoyant's figure was 0, the policy's not
  std::size_t below_yardstick = 0;          // mornings with a total under the clairvoyant's
  std::size_t impossible = 0;
};

const std::vector<std::string> kCategories{"emergency", "real-time", "daily"};

void add_run(PolicyFigures& p, const exec::SimResult& r, const exec::Clairvoyant& y) {
  for (const auto& e : r.schedule.entries) {
    if (e.status == exec::RequestStatus::DONE) p.response[e.category].add(e.response);
    if (e.status == exec::RequestStatus::IMPOSSIBLE) ++p.impossible;
  }
  auto figs = exec::run_figures(r);
  for (std::size_t i = 0; i < figs.size() && i < y.figures.size(); ++i) {
    double q = exec::yardstick_ratio(figs[i].response, y.figures[i].response);
    if (q < 0) {
      ++p.infinite_ratios;
      continue;
    }
    if (i == 0) {
      p.total_ratio.add(q);
      if (q < 1 - 1e-9) ++p.below_yardstick;
    } else {
      p.ratio[figs[i].category].add(q);
    }
  }
}

double category_total(const exec::SimResult& r, const std::string& c) {
  for (const auto& x : r.schedule.totals.categories)
    if (x.name == c) return x.total_response;
  return 0;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool flag(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return true;
  return false;
}

// Where the robot stands when a request arrives: the first action boundary at or after
// its arrival, and the world then (sorted), in a run with record_worlds.
struct ArrivalState {
  double boundary = -1;
  std::vector<lang::TermId> world;
};

ArrivalState state_at(const exec::SimResult& r, double arrival) {
  for (const auto& a : r.actions)
    if (a.start >= arrival - 1e-9) {
      ArrivalState s{a.start, a.world_before};
      std::sort(s.world.begin(), s.world.end());
      return s;
    }
  return {};
}

// Why an emergency finished later under optimal than under table: the robot stood
// elsewhere (or was busy longer) when it arrived, or, from the same state, the
// executive decided differently afterwards.
const char* later_cause(const exec::SimResult& table, const exec::SimResult& optimal, double arrival) {
  ArrivalState a = state_at(table, arrival), b = state_at(optimal, arrival);
  if (a.world == b.world && std::abs(a.boundary - b.boundary) < 1e-9) return "same state at arrival: decided differently after it";
  if (std::abs(a.boundary - b.boundary) >= 1e-9) return "busy longer when it arrived (next action boundary later)";
  return "robot elsewhere when it arrived (other world)";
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

struct ReplanTimes {
  std::vector<double> cpu_ms;  // processor time of each replan with 20 open requests
  uint64_t planned = 0, replans = 0, exact = 0, heuristic = 0;
};

// The robot at work with 20 open requests: 20 arrive at 0; each time one is done the
// next arrives (a replan at a request's end, where the plans made before start), and
// every third action fails with nothing changed (a replan in the middle of a request,
// from a state no plan has started in). Each replan with 20 open requests is timed
// (processor time of the next_action() call that made it).
ReplanTimes replans_at_work(std::uint64_t seed, long count, bool remember) {
  chop_bench::MorningOptions o;
  o.requests = 20 + static_cast<int>(count);
  o.failures = 0;
  chop_bench::LoadedMorning m(chop_bench::random_morning(seed, o));
  exec::ExecutiveOptions eo;
  eo.order = exec::Order::OPTIMAL;
  eo.remember_plans = remember;
  eo.log = false;
  eo.duration = [&](lang::TermId a, double cost) { return exec::action_duration(*m.model.terms, &m.durations, a, cost); };
  exec::Executive ex(m.model, m.functions, &m.table, m.part().atoms, eo);
  std::vector<const exec::Event*> later;  // requests (with the world change before each) in order
  for (lang::TermId t : m.tasks) ex.submit(t, 0);
  for (const auto& e : m.events.events) {
    if (e.kind == exec::EventKind::FAIL) continue;
    if (ex.requests().size() < 20) {
      if (e.kind == exec::EventKind::CHANGE) ex.change_world(e.change, 0);
      else ex.submit(e.task, 0, e.deadline);
    } else {
      later.push_back(&e);
    }
  }
  ReplanTimes out;
  double t = 0;
  std::size_t next = 0;
  for (long actions = 0; actions < 4 * count; ++actions) {
    std::size_t open = 0;
    for (const auto& q : ex.requests()) open += q.status == exec::RequestStatus::WAITING || q.status == exec::RequestStatus::RUNNING;
    uint64_t before = ex.stats().replans, planned = ex.stats().planner_calls;
    double c0 = cpu_seconds();
    auto a = ex.next_action(t);
    double c = cpu_seconds() - c0;
    if (ex.stats().replans > before && open == 20) {
      out.cpu_ms.push_back(1e3 * c);
      out.planned += ex.stats().planner_calls - planned;
    }
    if (!a) break;
    t += exec::action_duration(*m.model.terms, &m.durations, a->action, a->cost);
    if (actions % 3 == 2) ex.action_failed({}, t);
    else ex.action_done(t);
    std::size_t now_open = 0;
    for (const auto& q : ex.requests()) now_open += q.status == exec::RequestStatus::WAITING || q.status == exec::RequestStatus::RUNNING;
    if (now_open < 20) {  // the next request (and the change that comes with it)
      while (next < later.size() && later[next]->kind == exec::EventKind::CHANGE) ex.change_world(later[next++]->change, t);
      if (next < later.size()) ex.submit(later[next++]->task, t);
    }
  }
  out.replans = out.cpu_ms.size();
  out.exact = ex.stats().optimal_exact;
  out.heuristic = ex.stats().optimal_heuristic;
  return out;
}

void replan_timing(long count) {
  std::printf("\nreplan with the optimal order and 20 open requests (processor time; seeds 1..10, a request arriving as one is done, every third action failing):\n");
  for (bool remember : {false, true}) {
    ReplanTimes all;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      ReplanTimes r = replans_at_work(seed, count, remember);
      all.cpu_ms.insert(all.cpu_ms.end(), r.cpu_ms.begin(), r.cpu_ms.end());
      all.planned += r.planned;
      all.exact += r.exact;
      all.heuristic += r.heuristic;
    }
    double mean = 0;
    for (double x : all.cpu_ms) mean += x / static_cast<double>(std::max<std::size_t>(1, all.cpu_ms.size()));
    std::printf("  %-48s %4zu replans: median %.3f ms, p99 %.3f ms, mean %.3f ms, max %.3f ms; %.1f requests planned a replan\n",
                remember ? "plans remembered from replan to replan:" : "nothing remembered between replans:", all.cpu_ms.size(),
                percentile(all.cpu_ms, 0.5), percentile(all.cpu_ms, 0.99), mean, percentile(all.cpu_ms, 1.0),
                static_cast<double>(all.planned) / static_cast<double>(std::max<std::size_t>(1, all.cpu_ms.size())));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const long mornings = arg(argc, argv, "--mornings", 1000);
  const long first = arg(argc, argv, "--first-seed", 1);
  const long deadlines = arg(argc, argv, "--deadlines", 0);
  const long replans = arg(argc, argv, "--replans", 200);
  // --list-later: print each emergency that finishes later under optimal, and why;
  // --no-yardstick: skip the clairvoyant search (its ratios then read against table).
  const bool list_later = flag(argc, argv, "--list-later");
  const bool yardstick = !flag(argc, argv, "--no-yardstick");
  std::map<std::string, std::size_t> causes;
  std::vector<PolicyFigures> pol(4);
  pol[0].name = "table";
  pol[1].name = "optimal";
  pol[2].name = "arrival";
  pol[3].name = "jshop2";
  PolicyFigures clair;
  clair.name = "clairvoyant";
  std::size_t exact = 0, emergency_later = 0, emergency_requests_later = 0, emergency_requests = 0;
  std::size_t deadline_requests = 0, met_table = 0, met_optimal = 0;
  double lateness_table = 0, lateness_optimal = 0;
  Figures clair_seconds, clair_runs, clair_nodes;
  auto start = std::chrono::steady_clock::now();
  for (long s = first; s < first + mornings; ++s) {
    chop_bench::MorningOptions o;
    o.requests = 4 + static_cast<int>(s % 7);
    o.deadline_percent = static_cast<unsigned>(deadlines);
    chop_bench::LoadedMorning m(chop_bench::random_morning(static_cast<std::uint64_t>(s), o));
    auto run = [&](exec::Policy p, exec::Order order) {
      exec::SimOptions so = m.options(p, order);
      so.record_worlds = list_later;
      return exec::simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
    };
    std::vector<exec::SimResult> runs{run(exec::Policy::PRIORITY, exec::Order::TABLE), run(exec::Policy::PRIORITY, exec::Order::OPTIMAL),
                                      run(exec::Policy::ARRIVAL, exec::Order::TABLE), run(exec::Policy::JSHOP2, exec::Order::TABLE)};
    exec::Clairvoyant y = yardstick ? m.clairvoyant() : exec::Clairvoyant{};
    if (!yardstick) y.figures = exec::run_figures(runs[0]);
    exact += y.exact ? 1 : 0;
    clair_seconds.add(y.seconds);
    clair_runs.add(static_cast<double>(y.runs));
    clair_nodes.add(static_cast<double>(y.nodes));
    for (std::size_t i = 0; i < runs.size(); ++i) add_run(pol[i], runs[i], y);
    add_run(clair, y.run, y);
    if (category_total(runs[1], "emergency") > category_total(runs[0], "emergency") + 1e-9) ++emergency_later;
    for (std::size_t k = 0; k < runs[0].schedule.entries.size(); ++k) {
      const auto& a = runs[0].schedule.entries[k];
      const auto& b = runs[1].schedule.entries[k];
      if (a.category != "emergency") continue;
      ++emergency_requests;
      if (b.finish > a.finish + 1e-9) {
        ++emergency_requests_later;
        const char* cause = later_cause(runs[0], runs[1], a.arrival);
        ++causes[cause];
        if (list_later)
          std::printf("seed %ld: request %u %s (arrives %g) finishes %g under table, %g under optimal: %s\n", s, a.request,
                      lang::term_text(*m.model.terms, a.task).c_str(), a.arrival, a.finish, b.finish, cause);
      }
    }
    deadline_requests += runs[0].schedule.totals.deadlines;
    met_table += runs[0].schedule.totals.met;
    met_optimal += runs[1].schedule.totals.met;
    lateness_table += runs[0].schedule.totals.total_lateness;
    lateness_optimal += runs[1].schedule.totals.total_lateness;
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%ld seeded mornings (seeds %ld..%ld, 4 to 10 requests, durations from bench/domains/morning.durations), %.1f s\n", mornings, first,
              first + mornings - 1, secs);
  std::printf("clairvoyant: exact on %zu mornings, a lower bound on %ld; %.1f schedules simulated a morning on average (worst %.0f), %.0f planner "
              "nodes (worst %.0f), %.1f ms a morning (worst %.0f ms)\n\n",
              exact, mornings - static_cast<long>(exact), clair_runs.mean(), clair_runs.worst, clair_nodes.mean(), clair_nodes.worst,
              1e3 * clair_seconds.mean(), 1e3 * clair_seconds.worst);
  std::printf("response per request (minutes), mean / worst:\n  %-12s", "policy");
  for (const auto& c : kCategories) std::printf("%20s", c.c_str());
  std::printf("%12s\n", "impossible");
  pol.push_back(clair);
  for (const auto& p : pol) {
    std::printf("  %-12s", p.name.c_str());
    for (const auto& c : kCategories) {
      auto it = p.response.find(c);
      Figures f = it == p.response.end() ? Figures{} : it->second;
      std::printf("%20s", (std::to_string(f.mean()).substr(0, 6) + " / " + std::to_string(static_cast<long>(std::lround(f.worst)))).c_str());
    }
    std::printf("%12zu\n", p.impossible);
  }
  pol.pop_back();
  std::printf("\nratio to the clairvoyant schedule, mean / worst (per morning):\n  %-12s%20s", "policy", "total");
  for (const auto& c : kCategories) std::printf("%20s", c.c_str());
  std::printf("%16s\n", "total below it");
  for (const auto& p : pol) {
    std::printf("  %-12s%20s", p.name.c_str(),
                (std::to_string(p.total_ratio.mean()).substr(0, 5) + " / " + std::to_string(p.total_ratio.worst).substr(0, 5)).c_str());
    for (const auto& c : kCategories) {
      auto it = p.ratio.find(c);
      Figures f = it == p.ratio.end() ? Figures{} : it->second;
      std::printf("%20s", (std::to_string(f.mean()).substr(0, 5) + " / " + std::to_string(f.worst).substr(0, 5)).c_str());
    }
    std::printf("%16zu\n", p.below_yardstick);
  }
  std::printf("\nemergencies under optimal vs table: emergency total later on %zu of %ld mornings; %zu of %zu emergency requests finish later\n",
              emergency_later, mornings, emergency_requests_later, emergency_requests);
  for (const auto& [cause, n] : causes) std::printf("  %zu: %s\n", n, cause.c_str());
  if (deadline_requests)
    std::printf("deadlines: %zu requests with one; met %zu (table) vs %zu (optimal); lateness total %.1f (table) vs %.1f (optimal)\n", deadline_requests,
                met_table, met_optimal, lateness_table, lateness_optimal);
  if (replans > 0) replan_timing(replans);
  return 0;
}
