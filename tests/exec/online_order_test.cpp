// The optimal order online, the clairvoyant yardstick and deadlines: on the home-dynamic
// example and on seeded random mornings (bench/gen/morning.h).
#include <gtest/gtest.h>

#include <algorithm>

#include "exec/clairvoyant.h"
#include "exec/simulation.h"
#include "exec_support.h"
#include "io/run_html.h"
#include "io/run_report.h"
#include "lang/printer.h"
#include "morning_support.h"

namespace chop::exec {
namespace {

constexpr double kEps = 1e-9;

// Seeded mornings small enough for the exact yardstick.
chop_bench::Morning morning(uint64_t seed, int requests) {
  chop_bench::MorningOptions o;
  o.requests = requests;
  return chop_bench::random_morning(seed, o);
}

SimResult run_optimal(const chop_bench::LoadedMorning& m) {
  SimOptions so = m.options(Policy::PRIORITY, Order::OPTIMAL);
  return simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
}

double category_response(const SimResult& r, const std::string& category) {
  for (const auto& c : r.schedule.totals.categories)
    if (c.name == category) return c.total_response;
  return 0;
}

// The yardstick's objective: fewer requests not done, then less lateness, then less response.
bool no_worse(const ScheduleTotals& a, const ScheduleTotals& b) {
  if (a.done != b.done) return a.done > b.done;
  if (std::abs(a.total_lateness - b.total_lateness) > kEps) return a.total_lateness < b.total_lateness;
  return a.total_response <= b.total_response + kEps;
}

// The robot at the first action boundary at or after `time`: when, and the world then.
std::pair<double, std::vector<lang::TermId>> state_at(const SimResult& r, double time) {
  for (const ExecutedAction& a : r.actions)
    if (a.start >= time - kEps) {
      std::vector<lang::TermId> w = a.world_before;
      std::sort(w.begin(), w.end());
      return {a.start, w};
    }
  return {-1, {}};
}

// Inside the emergency category the optimal order is held to the table order's finish
// times, so from the same state no emergency is served later. What no policy that does
// not know the future controls is where the robot is (and how long its current action
// lasts) when an emergency arrives: an emergency may finish later only when the two
// robots stood in different states at its arrival, and then the emergencies do not wait
// longer on the whole.
TEST(OptimalOrder, NeverServesAnEmergencyLaterFromTheSameState) {
  double table_total = 0, optimal_total = 0, table_emergency = 0, optimal_emergency = 0;
  std::size_t emergencies = 0, later = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    chop_bench::LoadedMorning m(morning(seed, 4 + static_cast<int>(seed % 7)));
    auto run = [&](Order order) {
      SimOptions so = m.options(Policy::PRIORITY, order);
      so.record_worlds = true;
      return simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
    };
    SimResult table = run(Order::TABLE);
    SimResult optimal = run(Order::OPTIMAL);
    EXPECT_GE(optimal.schedule.totals.done, table.schedule.totals.done) << "seed " << seed;
    for (std::size_t k = 0; k < table.schedule.entries.size(); ++k) {
      const ScheduleEntry& a = table.schedule.entries[k];
      const ScheduleEntry& b = optimal.schedule.entries[k];
      if (a.category != "emergency") continue;
      ++emergencies;
      if (b.finish <= a.finish + kEps) continue;
      ++later;
      EXPECT_NE(state_at(table, a.arrival), state_at(optimal, a.arrival))
          << "seed " << seed << ": " << lang::term_text(*m.model.terms, a.task) << " finishes at " << b.finish << " under optimal, "
          << a.finish << " under table, from the same state";
    }
    table_total += table.schedule.totals.total_response;
    optimal_total += optimal.schedule.totals.total_response;
    table_emergency += category_response(table, "emergency");
    optimal_emergency += category_response(optimal, "emergency");
  }
  EXPECT_GT(emergencies, 300u);
  EXPECT_LT(later, emergencies / 50) << later << " of " << emergencies << " emergencies later";  // rare, and each explained above
  EXPECT_LE(optimal_emergency, table_emergency + kEps);
  // And people wait less on the whole.
  EXPECT_LT(optimal_total, table_total);
}

// Same events, same decisions: the ordering's limits are counts, never a clock.
TEST(OptimalOrder, SameEventsGiveTheSameSchedule) {
  chop_bench::LoadedMorning m(morning(6, 10));
  SimOptions so = m.options(Policy::PRIORITY, Order::OPTIMAL);
  so.optimal_exact_max = 0;  // the heuristic, whose work grows fastest
  SimResult a = simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
  SimResult b = simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].action, b.actions[i].action);
    EXPECT_EQ(a.actions[i].start, b.actions[i].start);
  }
}

// Remembering plans between replans changes no decision, only the work.
TEST(OptimalOrder, RememberedPlansGiveTheSameSchedule) {
  for (uint64_t seed : {3u, 9u, 13u}) {
    chop_bench::LoadedMorning m(morning(seed, 10));
    auto run = [&](bool remember) {
      Executive ex(m.model, m.functions, &m.table, m.part().atoms, [&] {
        ExecutiveOptions o;
        o.order = Order::OPTIMAL;
        o.remember_plans = remember;
        o.replan_every_action = true;  // each boundary a replan, from where the last one projected
        o.log = false;
        return o;
      }());
      for (lang::TermId t : m.tasks) ex.submit(t, 0);
      for (const Event& e : m.events.events)
        if (e.kind == EventKind::REQUEST) ex.submit(e.task, 0);
      std::vector<lang::TermId> actions;
      double t = 0;
      while (auto a = ex.next_action(t)) {
        actions.push_back(a->action);
        t += a->cost;
        ex.action_done(t);
      }
      return std::make_pair(actions, ex.stats().planner_calls);
    };
    auto [fresh, fresh_calls] = run(false);
    auto [kept, kept_calls] = run(true);
    EXPECT_EQ(fresh, kept) << "seed " << seed;
    EXPECT_LT(kept_calls, fresh_calls) << "seed " << seed;
  }
}

TEST(OptimalOrder, LogSaysHowTheOrderWasFound) {
  chop_bench::LoadedMorning m(morning(3, 9));
  SimOptions so = m.options(Policy::PRIORITY, Order::OPTIMAL);
  so.log = true;
  SimResult r = simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
  EXPECT_EQ(r.label, "priority (optimal)");
  bool said = false;
  for (const auto& e : r.log)
    if (e.kind == LogKind::REPLAN && e.text.find("[optimal order by branch and bound, proven]") != std::string::npos) said = true;
  EXPECT_TRUE(said);
  // With every category left to the heuristic, the log says it is not proven.
  so.optimal_exact_max = 0;
  r = simulate(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so);
  said = false;
  for (const auto& e : r.log)
    if (e.kind == LogKind::REPLAN &&
        e.text.find("[optimal order by best insertion + pairwise swaps (a category has more than 0 open requests): not proven]") != std::string::npos)
      said = true;
  EXPECT_TRUE(said);
}

TEST(Clairvoyant, NoPolicyThatKeepsTheRulesDoesBetter) {
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    chop_bench::LoadedMorning m(morning(seed, 4 + static_cast<int>(seed % 4)));
    Clairvoyant y = m.clairvoyant();
    ASSERT_TRUE(y.exact) << "seed " << seed << ": " << y.method;
    const ScheduleTotals& best = y.run.schedule.totals;
    EXPECT_EQ(y.figures.at(0).response, best.total_response);
    EXPECT_TRUE(no_worse(best, m.run(Policy::PRIORITY).schedule.totals)) << "seed " << seed;
    EXPECT_TRUE(no_worse(best, run_optimal(m).schedule.totals)) << "seed " << seed;
  }
}

TEST(Clairvoyant, ScheduleIsAValidExecution) {
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    chop_bench::LoadedMorning m(morning(seed, 4 + static_cast<int>(seed % 5)));
    Clairvoyant y = m.clairvoyant();
    SimOptions so = m.options(Policy::PRIORITY);
    so.record_worlds = true;
    SimResult again = replay_choices(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, so, y.choices);
    // The replay is the schedule reported.
    ASSERT_EQ(again.actions.size(), y.run.actions.size()) << "seed " << seed;
    for (std::size_t i = 0; i < again.actions.size(); ++i) {
      EXPECT_EQ(again.actions[i].action, y.run.actions[i].action);
      EXPECT_EQ(again.actions[i].start, y.run.actions[i].start);
    }
    EXPECT_EQ(again.schedule.totals.total_response, y.run.schedule.totals.total_response);
    for (const ExecutedAction& a : again.actions) {
      const Request& q = again.requests.at(a.request);
      std::string label = "seed " + std::to_string(seed) + ": " + lang::term_text(*m.model.terms, a.action);
      // Every action applies in the world it started in, and none starts before its request arrived.
      std::string why;
      EXPECT_TRUE(action_effects(m.model, m.functions, a.world_before, a.action, &why).has_value()) << label << ": " << why;
      EXPECT_GE(a.start, q.arrival) << label;
      // An emergency that has arrived and is not done leaves the robot to emergencies.
      for (const Request& e : again.requests) {
        if (e.category == "emergency" && e.arrival <= a.start && e.finish > a.start && e.status == RequestStatus::DONE) {
          EXPECT_EQ(q.category, "emergency") << label << " while " << lang::term_text(*m.model.terms, e.task) << " waits";
        }
      }
    }
  }
}

TEST(Clairvoyant, LowerBoundBeyondTheExactLimit) {
  chop_bench::LoadedMorning m(morning(5, 12));
  ClairvoyantOptions co;
  co.sim = m.options(Policy::PRIORITY);
  co.exact_max_requests = 6;
  co.bound_runs = 5;
  Clairvoyant y = clairvoyant(m.model, m.functions, &m.table, m.part().atoms, m.tasks, m.events.events, co);
  EXPECT_FALSE(y.exact);
  EXPECT_EQ(y.method.rfind("lower bound: more than 6 requests", 0), 0u) << y.method;
  // A lower bound: below every schedule, the best one tried included.
  EXPECT_LE(y.figures.at(0).response, y.run.schedule.totals.total_response + kEps);
  EXPECT_LE(y.figures.at(0).response, m.run(Policy::PRIORITY).schedule.totals.total_response + kEps);
  EXPECT_GT(y.figures.at(0).response, 0);
}

TEST(Clairvoyant, PreemptiveBoundIsShortestRemainingTimeFirst) {
  // Job A (0, 10) runs; B (2, 1) arrives and takes over; A finishes at 11.
  EXPECT_DOUBLE_EQ(preemptive_response_bound({{0, 10}, {2, 1}}), 11 + 1);
  // An idle gap before a late arrival.
  EXPECT_DOUBLE_EQ(preemptive_response_bound({{0, 1}, {5, 2}}), 1 + 2);
}

// Two real-time requests at 0 on the home-dynamic example: the TV (3 minutes from the
// dock) and water (9 minutes). Least waiting does the TV first; a deadline of 9 on the
// water makes it go first.
struct TwoRequests : ::testing::Test {
  test::Home home;
  logic::FunctionTable functions;
  EventsFile events;
  void SetUp() override {
    events = read_events_text("two.events",
                              "(defevents two home-dynamic (at 0 (send_water person1) :deadline 9) (at 0 (open_tv tv)))", *home.model.terms);
  }
  SimResult run(Order order) {
    SimOptions so;
    so.order = order;
      return simulate(home.model, functions, &home.table, home.model.problems.at(0).parts.at(0).atoms, {}, events.events, so);
  }
};

TEST_F(TwoRequests, OptimalMeetsTheDeadlineTheTableMisses) {
  SimResult table = run(Order::TABLE);
  const ScheduleEntry& late = table.schedule.entries.at(0);
  EXPECT_EQ(late.finish, 10);
  EXPECT_EQ(late.lateness, 1);
  EXPECT_EQ(io::deadline_note(late), "by 9: missed by 1");
  EXPECT_EQ(table.schedule.totals.missed, 1u);
  EXPECT_EQ(table.schedule.totals.total_lateness, 1);
  EXPECT_EQ(io::deadline_note(table.schedule.entries.at(1)), "-");

  SimResult optimal = run(Order::OPTIMAL);
  const ScheduleEntry& met = optimal.schedule.entries.at(0);
  EXPECT_EQ(met.finish, 9);
  EXPECT_EQ(io::deadline_note(met), "by 9: met");
  EXPECT_EQ(optimal.schedule.totals.met, 1u);
  EXPECT_EQ(optimal.schedule.totals.missed, 0u);
  EXPECT_EQ(optimal.schedule.entries.at(1).finish, 10);
}

TEST_F(TwoRequests, WithoutTheDeadlineOptimalWaitsLeast) {
  events = read_events_text("two.events", "(defevents two home-dynamic (at 0 (send_water person1)) (at 0 (open_tv tv)))", *home.model.terms);
  SimResult optimal = run(Order::OPTIMAL);
  EXPECT_EQ(optimal.schedule.entries.at(1).finish, 3);   // the TV first
  EXPECT_EQ(optimal.schedule.entries.at(0).finish, 10);
  EXPECT_EQ(optimal.schedule.totals.total_response, 13);
}

TEST(RunReport, YardstickTableNamesTheRatios) {
  chop_bench::LoadedMorning m(morning(2, 6));
  std::vector<SimResult> runs{m.run(Policy::PRIORITY), m.run(Policy::ARRIVAL)};
  Clairvoyant y = m.clairvoyant();
  std::string text = io::yardstick_text(runs, y);
  EXPECT_NE(text.find("  clairvoyant "), std::string::npos) << text;
  EXPECT_NE(text.find("price of not knowing the future (policy / clairvoyant):"), std::string::npos) << text;
  nlohmann::json j = io::yardstick_json(runs, y);
  ASSERT_EQ(j["ratios"].size(), 2u);
  EXPECT_EQ(j["ratios"][0]["policy"], "priority");
  EXPECT_NEAR(j["ratios"][0]["total"].get<double>(),
              runs[0].schedule.totals.total_response / y.figures[0].response, 1e-9);
  EXPECT_EQ(j["exact"], true);
}

TEST(RunReport, HtmlPageDrawsTheClairvoyantScheduleLast) {
  chop_bench::LoadedMorning m(morning(2, 6));
  std::vector<SimResult> runs{m.run(Policy::PRIORITY), m.run(Policy::PRIORITY, Order::OPTIMAL), m.run(Policy::ARRIVAL)};
  Clairvoyant y = m.clairvoyant();
  std::string page = io::run_html(*m.model.terms, "t", runs, &y);
  std::size_t table = page.find("<section class=\"yardstick\"><h2>Against the clairvoyant schedule</h2>");
  std::size_t optimal = page.find("<section class=\"policy\" id=\"policy-priority-optimal\"><h2>priority (optimal)</h2>");
  std::size_t last = page.find("<section class=\"policy\" id=\"policy-clairvoyant\"><h2>clairvoyant (every event known in advance)</h2>");
  ASSERT_NE(table, std::string::npos);
  ASSERT_NE(optimal, std::string::npos);
  ASSERT_NE(last, std::string::npos);
  EXPECT_LT(table, optimal);
  EXPECT_LT(optimal, last);
  EXPECT_EQ(page.find("<section class=\"policy\"", last + 1), std::string::npos);  // nothing after it
}

std::string tool_output(const std::string& args) {
  std::string cmd = std::string(CHOP_TOOL) + " run " + test::example("domain.jshop") + " " + test::example("problem.jshop") + " --priorities " +
                    test::example("home.priorities") + " --events " + test::example("morning.events") + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "popen failed";
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  int rc = pclose(p);
  return out + "exit " + std::to_string(WEXITSTATUS(rc));
}

// The example with action costs as durations: the priority executive serves the fall at 3
// but everyone else waits longer than under JSHOP2-style interleaving, which breaks the
// categories and so comes out below the clairvoyant schedule in total.
TEST(RunTool, PrintsTheYardstickUnderThePolicies) {
  std::string out = tool_output("--order optimal");
  EXPECT_NE(out.find("  priority (optimal)             60          3         29         28\n"
                     "  arrival                        68         21         33         14\n"
                     "  jshop2                         50          7         27         16\n"
                     "  clairvoyant                    60          3         29         28\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("  jshop2                       0.83       2.33       0.93       0.57\n"), std::string::npos) << out;
  EXPECT_NE(out.find("exit 0"), std::string::npos) << out;
  std::string json = tool_output("--order optimal --format json");
  EXPECT_NE(json.find("\"clairvoyant\": {"), std::string::npos) << json;
  EXPECT_NE(json.find("\"label\": \"priority (optimal)\""), std::string::npos) << json;
}

}  // namespace
}  // namespace chop::exec
