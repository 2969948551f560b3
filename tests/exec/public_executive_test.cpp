// The public executive (chop/executive.h): the same decisions as `chop run` for the same
// calls at the same times, positioned errors that change nothing, cancellation, action
// ids, the event subscription, the plan's decomposition (plan_json) and the retiring of
// finished requests (keep_finished).
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <nlohmann/json.hpp>
#include <tuple>

#include "chop/executive.h"
#include "exec/events.h"
#include "exec_support.h"
#include "lang/printer.h"

namespace chop {
namespace {

using exec::test::example;

void load_home(Executive& ex, bool durations = false) {
  ex.load_domain_file(example("domain.jshop"));
  ex.load_problem_file(example("problem.jshop"));
  ex.load_priorities_file(example("home.priorities"));
  if (durations) ex.load_durations_file(example("home.durations"));
}

std::vector<std::string> texts(const lang::TermStore& ts, const std::vector<lang::TermId>& atoms) {
  std::vector<std::string> out;
  for (lang::TermId a : atoms) out.push_back(lang::term_text(ts, a));
  return out;
}

// Drives the public executive over the events of `morning.events` exactly as the
// simulation of `chop run` does: an action lasts its duration, events during it take
// effect at once, a failure event fails the next action of its operator.
std::vector<Event> drive_morning(Executive& ex) {
  lang::Model scratch;  // only to read the events file into text
  diag::DiagnosticSink sink;
  lang::load_domain_file(scratch, example("domain.jshop"), sink);
  exec::EventsFile events = exec::read_events_file(example("morning.events"), *scratch.terms);
  const lang::TermStore& ts = *scratch.terms;
  struct Armed {
    std::string op;
    WorldChange change;
  };
  std::deque<Armed> armed;
  std::size_t next = 0;
  double t = 0;
  std::optional<Action> running;
  double finish_at = 0;
  std::optional<WorldChange> fail_with;
  auto end_running = [&](double when, const std::optional<WorldChange>& failure) {
    if (failure) ex.failed(running->id, *failure, when);
    else ex.done(running->id, when);
    running.reset();
    fail_with.reset();
  };
  auto apply = [&](const exec::Event& e) {
    WorldChange c{texts(ts, e.change.add), texts(ts, e.change.del)};
    switch (e.kind) {
      case exec::EventKind::REQUEST: ex.submit(lang::term_text(ts, e.task), e.time); break;
      case exec::EventKind::CHANGE: ex.update_world(c, e.time); break;
      case exec::EventKind::FAIL: {
        std::string op = scratch.name(e.op);
        if (running && running->name == op) end_running(e.time, c);
        else {
          armed.push_back({op, c});
          ex.note("the next " + op + " will fail", e.time);
        }
        break;
      }
    }
  };
  while (true) {
    if (!running) {
      while (next < events.events.size() && events.events[next].time <= t) apply(events.events[next++]);
      running = ex.next_action(t);
      if (!running) {
        if (next == events.events.size()) break;
        t = events.events[next].time;
        continue;
      }
      finish_at = t + running->duration;
      for (auto it = armed.begin(); it != armed.end(); ++it)
        if (it->op == running->name) {
          fail_with = it->change;
          armed.erase(it);
          break;
        }
    } else if (next < events.events.size() && events.events[next].time < finish_at) {
      t = events.events[next].time;
      apply(events.events[next++]);
    } else {
      t = finish_at;
      end_running(t, fail_with);
    }
  }
  return ex.log();
}

void expect_same_log(const std::vector<Event>& live, const std::vector<Event>& simulated) {
  ASSERT_EQ(live.size(), simulated.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    EXPECT_EQ(live[i].time, simulated[i].time) << i;
    EXPECT_EQ(live[i].kind, simulated[i].kind) << i;
    EXPECT_EQ(live[i].request, simulated[i].request) << i;
    EXPECT_EQ(live[i].text, simulated[i].text) << i;
    EXPECT_EQ(live[i].seq, i + 1);
  }
}

std::vector<Simulation::Result> simulate_morning(bool durations) {
  Simulation sim;
  sim.load_domain_file(example("domain.jshop"));
  sim.load_problem_file(example("problem.jshop"));
  sim.load_priorities_file(example("home.priorities"));
  if (durations) sim.load_durations_file(example("home.durations"));
  sim.load_events_file(example("morning.events"));
  return sim.run({}, {ExecPolicy::PRIORITY});
}

TEST(PublicExecutive, SameDecisionsAsChopRun) {
  for (bool durations : {false, true}) {
    Executive ex;
    load_home(ex, durations);
    ex.start();
    std::vector<Event> live = drive_morning(ex);
    std::vector<Simulation::Result> sim = simulate_morning(durations);
    SCOPED_TRACE(durations ? "with durations" : "actions last their cost");
    expect_same_log(live, sim[0].log);
    Schedule a = ex.schedule(), b = sim[0].schedule;
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      EXPECT_EQ(a.rows[i].task, b.rows[i].task);
      EXPECT_EQ(a.rows[i].start, b.rows[i].start);
      EXPECT_EQ(a.rows[i].finish, b.rows[i].finish);
      EXPECT_EQ(a.rows[i].state, b.rows[i].state);
    }
    EXPECT_EQ(a.total_response, b.total_response);
    EXPECT_TRUE(ex.idle());
  }
}

TEST(PublicExecutive, EmergencyPreemptsAtTheNextActionBoundary) {
  Executive ex;
  load_home(ex);
  ex.start();
  std::optional<Action> first = ex.next_action(0.0);
  ASSERT_TRUE(first);
  EXPECT_EQ(ex.request(first->request).task, "(cleanhouse house)");
  uint32_t help = ex.submit("(emergency_fall person2)", 1.0);
  ex.update_world({{"(on-floor person2)"}, {}}, 1.0);
  // The running action is not interrupted...
  EXPECT_EQ(ex.next_action(1.5)->id, first->id);
  ex.done(first->id, 2.0);
  // ...but the next one serves the emergency.
  std::optional<Action> second = ex.next_action(2.0);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->request, help);
  EXPECT_EQ(ex.request(0).preemptions, 1u);
  bool preempt_logged = false;
  for (const Event& e : ex.log()) preempt_logged |= e.kind == "preempt" && e.request == static_cast<int>(help);
  EXPECT_TRUE(preempt_logged);
}

// Water (9 minutes from the dock) with a deadline of 9, and the TV (3 minutes), both at 0.
Schedule water_and_tv(RequestOrder order) {
  Executive ex;
  load_home(ex);
  ExecutiveOptions o;
  o.order = order;
  o.submit_problem_tasks = false;
  ex.start(o);
  EXPECT_EQ(ex.submit("(send_water person1)", 0.0, "request", 9.0), 0u);
  ex.submit("(open_tv tv)", 0.0);
  EXPECT_EQ(ex.request(0).deadline, 9);
  EXPECT_EQ(ex.request(1).deadline, -1);
  double t = 0;
  while (std::optional<Action> a = ex.next_action(t)) {
    t += a->duration;
    ex.done(a->id, t);
  }
  return ex.schedule();
}

TEST(PublicExecutive, DeadlinesAreMetOrMissedInTheSchedule) {
  Schedule table = water_and_tv(RequestOrder::TABLE);
  const ScheduleRow& late = table.rows.at(0);
  EXPECT_EQ(late.deadline, 9);
  EXPECT_EQ(late.finish, 10);
  EXPECT_TRUE(late.missed);
  EXPECT_FALSE(late.met);
  EXPECT_EQ(late.lateness, 1);
  EXPECT_FALSE(table.rows.at(1).missed || table.rows.at(1).met);  // no deadline
  EXPECT_EQ(table.deadlines, 1u);
  EXPECT_EQ(table.missed, 1u);
  EXPECT_EQ(table.total_lateness, 1);
  // The optimal order puts the water first and meets it, 1 minute early.
  Schedule optimal = water_and_tv(RequestOrder::OPTIMAL);
  const ScheduleRow& met = optimal.rows.at(0);
  EXPECT_EQ(met.finish, 9);
  EXPECT_TRUE(met.met);
  EXPECT_FALSE(met.missed);
  EXPECT_EQ(met.lateness, 0);
  EXPECT_EQ(optimal.met, 1u);
  EXPECT_EQ(optimal.missed, 0u);
}

TEST(PublicExecutive, BadDeadlineIsAnErrorAndChangesNothing) {
  Executive ex;
  load_home(ex);
  ex.start();
  std::size_t before = ex.requests().size();
  try {
    ex.submit("(open_tv tv)", 0.0, "request", -3.0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "request: error: expected a deadline: a time of the executive's clock, 0 or more, found -3");
  }
  EXPECT_EQ(ex.requests().size(), before);
}

struct BadTask {
  const char* text;
  const char* rendered_start;  // the message's first line
};

TEST(PublicExecutive, BadTasksAreRejectedWithTheirPositionAndChangeNothing) {
  const BadTask cases[] = {
      {"(emergency_fall)", "request:1:1: error: expected 1 argument for task 'emergency_fall', found 0"},
      {"(emergency_fall grandma grandpa)", "request:1:1: error: expected 1 argument for task 'emergency_fall', found 2"},
      {"(fly_away me)", "request:1:1: error: unknown task 'fly_away': no method has this name"},
      {"(emergency_fall ?who)", "request:1:17: error: expected a constant (a request holds no variables or keywords), found symbol '?who'"},
      {"(emergency_fall person2", "request:1:1: error: expected ')' to close this list, found end of file"},
      {"emergency_fall", "request:1:1: error: expected a task '(name args...)', found symbol 'emergency_fall'"},
      {"", "request:1:1: error: expected a task '(name args...)', found the end of the text"},
      {"(open_tv tv) (open_tv tv)", "request:1:14: error: expected the end of the text after a task '(name args...)', found a list"},
  };
  Executive ex;
  load_home(ex);
  ex.start();
  std::size_t before = ex.requests().size();
  for (const BadTask& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      ex.submit(c.text, 0.0);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      std::string first_line = e.diagnostic().rendered.substr(0, e.diagnostic().rendered.find('\n'));
      EXPECT_EQ(first_line, c.rendered_start);
    }
  }
  EXPECT_EQ(ex.requests().size(), before);
  try {
    ex.update_world({{"(blocked kitchen)", "(?x)"}, {}}, 0.0);
    ADD_FAILURE() << "accepted a variable in the world";
  } catch (const Error& e) {
    EXPECT_EQ(e.diagnostic().file, "world.add[1]");
    EXPECT_EQ(e.diagnostic().column, 2u);
  }
  for (const std::string& atom : ex.world()) EXPECT_NE(atom, "(blocked kitchen)") << "a rejected change was half applied";
}

TEST(PublicExecutive, ActionIdsAreCheckedAndNextActionRepeatsTheRunningOne) {
  Executive ex;
  load_home(ex);
  ex.start();
  std::optional<Action> a = ex.next_action(0.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->id, 1u);
  EXPECT_EQ(a->text, "(" + a->name + [&] {
    std::string s;
    for (const auto& x : a->args) s += " " + x;
    return s;
  }() + ")");
  EXPECT_EQ(ex.next_action(0.5)->id, a->id);
  try {
    ex.done(7, 1.0);
    ADD_FAILURE();
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::UNKNOWN_ACTION);
  }
  ex.done(a->id, 1.0);
  try {
    ex.failed(a->id, {}, 1.0);
    ADD_FAILURE();
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::NOT_RUNNING);
  }
  EXPECT_EQ(ex.next_action(1.0)->id, 2u);
}

TEST(PublicExecutive, CancelWaitingAndRunningRequests) {
  Executive ex;
  load_home(ex);
  ExecutiveOptions o;
  o.submit_problem_tasks = false;
  ex.start(o);
  uint32_t water = ex.submit("(send_water person1)", 0.0);
  uint32_t tv = ex.submit("(open_tv tv)", 0.0);
  // The TV comes first (shorter table time); cancel the water while it waits.
  std::optional<Action> a = ex.next_action(0.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->request, tv);
  EXPECT_TRUE(ex.cancel(water, 0.5));
  EXPECT_FALSE(ex.cancel(water, 0.6));
  EXPECT_EQ(ex.request(water).state, RequestState::CANCELLED);
  // Cancel the TV while its action runs: the action is still reported, nothing follows.
  EXPECT_TRUE(ex.cancel(tv, 0.7));
  ex.done(a->id, 1.0);
  EXPECT_FALSE(ex.next_action(1.0));
  EXPECT_TRUE(ex.idle());
  for (const PlannedStep& s : ex.plan()) ADD_FAILURE() << "left in the plan: " << s.action;
  Schedule s = ex.schedule();
  EXPECT_EQ(s.cancelled, 2u);
  EXPECT_EQ(s.done, 0u);
  try {
    ex.cancel(9, 1.0);
    ADD_FAILURE();
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::UNKNOWN_REQUEST);
  }
}

TEST(PublicExecutive, SubscribersSeeEveryEventInOrder) {
  Executive ex;
  load_home(ex);
  ExecutiveOptions o;
  o.keep_log = false;
  o.submit_problem_tasks = false;
  ex.start(o);
  std::vector<Event> seen;
  uint64_t sub = ex.subscribe([&](const Event& e) { seen.push_back(e); });
  ex.submit("(open_tv tv)", 0.0);
  std::optional<Action> a = ex.next_action(0.0);
  ASSERT_TRUE(a);
  ex.done(a->id, 1.0);
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen[0].kind, "arrive");
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].seq, i + 1);
  EXPECT_TRUE(ex.log().empty()) << "keep_log = false keeps nothing";
  std::size_t n = seen.size();
  ex.unsubscribe(sub);
  ex.submit("(open_tv tv)", 2.0);
  EXPECT_EQ(seen.size(), n);
}

TEST(PublicExecutive, PlanShowsTheRemainingStepsAndTaskKindsTheirCategories) {
  Executive ex;
  load_home(ex);
  ex.start();
  std::optional<Action> a = ex.next_action(0.0);
  ASSERT_TRUE(a);
  std::vector<PlannedStep> plan = ex.plan();
  ASSERT_FALSE(plan.empty());
  EXPECT_TRUE(plan[0].running);
  EXPECT_EQ(plan[0].action, a->text);
  bool emergency = false;
  for (const TaskKind& k : ex.task_kinds())
    if (k.name == "emergency_fall") {
      emergency = true;
      EXPECT_EQ(k.category, "emergency");
      EXPECT_EQ(k.arity, 1u);
    }
  EXPECT_TRUE(emergency);
}

// A busy day: every round a TV and a glass of water are asked for; every fifth glass is
// cancelled while it waits, and every seventh round's first action fails once (the
// executive replans). Run to idle at explicit times. Records the actions given and the
// most finished requests held at once.
struct BusyDay {
  std::vector<std::string> actions;
  std::size_t most_finished_held = 0;
};

BusyDay run_busy_day(Executive& ex, std::size_t keep_finished, int rounds, ExecPolicy policy = ExecPolicy::PRIORITY) {
  load_home(ex, true);
  ExecutiveOptions o;
  o.policy = policy;
  o.keep_finished = keep_finished;
  ex.start(o);
  BusyDay day;
  auto count_held = [&] {
    std::size_t finished = 0;
    for (const RequestInfo& r : ex.requests()) finished += r.state == RequestState::DONE || r.state == RequestState::IMPOSSIBLE || r.state == RequestState::CANCELLED;
    day.most_finished_held = std::max(day.most_finished_held, finished);
  };
  double t = 0;
  for (int i = 0; i < rounds; ++i) {
    ex.submit("(open_tv tv)", t);
    uint32_t water = ex.submit("(send_water person1)", t);
    if (i % 5 == 4) ex.cancel(water, t);
    bool fail = i % 7 == 3;
    while (std::optional<Action> a = ex.next_action(t)) {
      day.actions.push_back(a->text);
      t += a->duration;
      if (fail) ex.failed(a->id, {}, t, "dropped it");
      else ex.done(a->id, t);
      fail = false;
      count_held();
    }
    t += 1;
  }
  return day;
}

TEST(PublicExecutive, FinishedRequestsBeyondTheBoundAreRetiredWithTheSameDecisions) {
  const int rounds = 30;
  Executive all, bounded;
  BusyDay full = run_busy_day(all, 0, rounds);
  BusyDay kept = run_busy_day(bounded, 3, rounds);
  // Retiring changes no decision: the same actions, the same log, the same totals.
  EXPECT_EQ(kept.actions, full.actions);
  expect_same_log(bounded.log(), all.log());
  Schedule a = all.schedule(), b = bounded.schedule();
  const std::size_t issued = all.requests().size();
  EXPECT_EQ(a.retired, 0u);
  EXPECT_EQ(b.retired, issued - 3);
  EXPECT_EQ(b.requests, a.requests);
  EXPECT_EQ(b.requests, issued);
  EXPECT_EQ(std::make_tuple(b.done, b.impossible, b.cancelled, b.unfinished), std::make_tuple(a.done, a.impossible, a.cancelled, a.unfinished));
  EXPECT_EQ(b.cancelled, static_cast<std::size_t>(rounds / 5));
  EXPECT_DOUBLE_EQ(b.total_response, a.total_response);
  EXPECT_DOUBLE_EQ(b.mean_response, a.mean_response);
  EXPECT_EQ(b.max_response, a.max_response);
  EXPECT_EQ(b.makespan, a.makespan);
  ASSERT_EQ(b.categories.size(), a.categories.size());
  for (std::size_t i = 0; i < a.categories.size(); ++i) {
    EXPECT_EQ(b.categories[i].done, a.categories[i].done) << a.categories[i].name;
    EXPECT_DOUBLE_EQ(b.categories[i].total_response, a.categories[i].total_response) << a.categories[i].name;
  }
  // The working set stays at the bound: never more than 3 finished requests held.
  EXPECT_EQ(kept.most_finished_held, 3u);
  EXPECT_GT(full.most_finished_held, 3u);
  ASSERT_EQ(bounded.requests().size(), 3u);
  ASSERT_EQ(b.rows.size(), 3u);
  for (const ScheduleRow& row : b.rows) {
    const ScheduleRow& same = a.rows[row.request];
    EXPECT_EQ(std::make_tuple(row.task, row.state, row.arrival, row.start, row.finish), std::make_tuple(same.task, same.state, same.arrival, same.start, same.finish));
  }
  // A retired id says so; an id never given is unknown; cancelling a retired one is a no.
  try {
    bounded.request(0);
    ADD_FAILURE() << "request 0 was not retired";
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::RETIRED);
  }
  EXPECT_FALSE(bounded.cancel(0, 1e6));
  try {
    bounded.request(static_cast<uint32_t>(issued));
    ADD_FAILURE() << "an id never given was found";
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::UNKNOWN_REQUEST);
  }
}

// The primitive leaves of each part of plan_json() not yet done, in step order, part
// after part; each leaf checked against its plan's step.
std::vector<std::string> leaves_to_run(const nlohmann::json& parts) {
  std::vector<std::string> out;
  for (const auto& part : parts) {
    const auto& plan = part["plan"];
    std::vector<std::pair<int, std::string>> leaves;
    for (const auto& n : plan["tree"]["nodes"])
      if (n["primitive"].get<bool>() && !n["step"].is_null()) {
        int step = n["step"].get<int>();
        EXPECT_EQ(n["task"], plan["steps"][static_cast<std::size_t>(step - 1)]["action"]);
        leaves.emplace_back(step, n["task"].get<std::string>());
      }
    std::sort(leaves.begin(), leaves.end());
    for (const auto& [step, task] : leaves)
      if (step > part["executed"].get<int>()) out.push_back(task);
  }
  return out;
}

// The baselines too: JSHOP2's one task list serves many requests in one part of the plan.
TEST(PublicExecutive, RetiringChangesNoDecisionOfTheBaselines) {
  for (ExecPolicy policy : {ExecPolicy::ARRIVAL, ExecPolicy::JSHOP2}) {
    SCOPED_TRACE(to_string(policy));
    Executive all, bounded;
    BusyDay full = run_busy_day(all, 0, 20, policy);
    BusyDay kept = run_busy_day(bounded, 2, 20, policy);
    EXPECT_EQ(kept.actions, full.actions);
    expect_same_log(bounded.log(), all.log());
    Schedule a = all.schedule(), b = bounded.schedule();
    EXPECT_EQ(std::make_tuple(b.requests, b.done, b.impossible, b.cancelled), std::make_tuple(a.requests, a.done, a.impossible, a.cancelled));
    EXPECT_DOUBLE_EQ(b.total_response, a.total_response);
    EXPECT_EQ(b.retired + b.rows.size(), a.rows.size());
    EXPECT_LE(kept.most_finished_held, 2u + 1u) << "one more while the plan still names it";
  }
}

TEST(PublicExecutive, PlanJsonHasTheDecompositionWhoseLeavesAreThePlannedSteps) {
  Executive ex;
  load_home(ex, true);
  ex.start();
  uint32_t water = ex.submit("(send_water person1)", 0.0);
  double t = 0;
  int actions = 0;
  while (std::optional<Action> a = ex.next_action(t)) {
    nlohmann::json parts = nlohmann::json::parse(ex.plan_json());
    std::vector<std::string> steps;
    for (const PlannedStep& s : ex.plan()) steps.push_back(s.action);
    EXPECT_EQ(leaves_to_run(parts), steps) << "after " << actions << " actions";
    ASSERT_FALSE(parts.empty());
    EXPECT_EQ(parts[0]["requests"][0].get<uint32_t>(), a->request) << "the running action's part comes first";
    if (actions == 0) {
      // Before anything ran, the water (real-time) comes first, rooted at its task.
      EXPECT_EQ(parts[0]["requests"], nlohmann::json::array({water}));
      const auto& root = parts[0]["plan"]["tree"]["nodes"][parts[0]["roots"][0][0].get<std::size_t>()];
      EXPECT_EQ(root["task"], "(send_water person1)");
      EXPECT_EQ(root["method"], "send_water");
    }
    t += a->duration;
    ex.done(a->id, t);
    ++actions;
  }
  EXPECT_GT(actions, 3);
  EXPECT_EQ(ex.plan_json(), "[]");
}

TEST(PublicExecutive, MisuseIsAStateError) {
  Executive ex;
  EXPECT_THROW(ex.submit("(open_tv tv)"), StateError);
  EXPECT_THROW(ex.start(), Error);  // nothing loaded
  load_home(ex);
  ex.start();
  EXPECT_THROW(ex.load_domain_file(example("domain.jshop")), StateError);
}

}  // namespace
}  // namespace chop
