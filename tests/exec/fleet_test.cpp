// Several robots, one executive (exec/fleet.h, docs/fleet.md): the concurrency rule (two
// robots, one cup: never both; a replan when another robot took it; deletions at the
// start, additions at the end, a failure restoring), the allocation (an emergency to the
// robot that finishes it first, preempting; a robot that cannot do a task never gets
// it), every run checked by the independent replay of fleet_replay.h, the public
// executive making the same decisions as `chop run` and its calls replayed to the same
// log, single-robot output unchanged, and bad input as positioned errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <sstream>

#include "chop/executive.h"
#include "exec/events.h"
#include "exec/fleet_simulation.h"
#include "fleet_replay.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "priority/table.h"

namespace chop {
namespace {

std::string carehome(const std::string& file) { return std::string(CHOP_SOURCE_DIR) + "/examples/carehome/" + file; }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The care-home domain with a problem and events of the test's own.
struct Case {
  lang::Model model;
  logic::FunctionTable functions;
  priority::PriorityTable table;
  exec::Roster roster;
  exec::EventsFile events;
  std::vector<lang::TermId> world, tasks;

  Case(const std::string& problem, const std::string& events_text = "(defevents e carehome)") {
    diag::DiagnosticSink sink;
    lang::load_domain_file(model, carehome("domain.jshop"), sink);
    lang::load_problem_text(model, "p.jshop", problem, sink);
    table = priority::read_priorities_file(carehome("carehome.priorities"));
    const lang::ProblemPart& part = model.problems.front().parts.front();
    roster = exec::read_roster(*model.terms, model.problems.front(), part);
    events = exec::read_events_text("e.events", events_text, *model.terms);
    world = part.atoms;
    tasks = exec::task_atoms(part.tasks);
  }

  exec::SimResult run(exec::FleetPolicy policy = exec::FleetPolicy::PRIORITY) {
    exec::FleetSimOptions o;
    o.policy = policy;
    o.record_worlds = true;
    exec::Durations d = exec::read_durations_file(carehome("carehome.durations"));
    o.durations = &d;
    exec::SimResult r = exec::simulate_fleet(model, functions, &table, roster, world, tasks, events.events, o);
    test::ReplayReport rep = test::replay_concurrency(model, functions, roster, world, events.events, r);
    EXPECT_TRUE(rep.ok()) << (rep.problems.empty() ? "" : rep.problems.front());
    EXPECT_EQ(rep.actions, r.actions.size());
    return r;
  }

  std::string text(lang::TermId t) const { return lang::term_text(*model.terms, t); }
  std::vector<std::string> actions_of(const exec::SimResult& r, const std::string& robot) const {
    std::vector<std::string> out;
    int i = roster.find(robot);
    for (const auto& a : r.actions)
      if (a.robot == i) out.push_back(text(a.action));
    return out;
  }
};

// Rooms on a line, one apart: dock - hall - kitchen - room1 - room2.
const char* kRooms =
    "(dist dock hall 1) (dist hall dock 1) (dist hall kitchen 1) (dist kitchen hall 1) (dist kitchen room1 1) (dist room1 kitchen 1)"
    " (dist room1 room2 1) (dist room2 room1 1) (dist dock kitchen 2) (dist kitchen dock 2) (dist hall room1 2) (dist room1 hall 2)"
    " (dist kitchen room2 2) (dist room2 kitchen 2) (dist dock room1 3) (dist room1 dock 3) (dist hall room2 3) (dist room2 hall 3)"
    " (dist dock room2 4) (dist room2 dock 4)";

std::string problem(const std::string& atoms, const std::string& tasks) {
  return std::string("(defproblem p carehome (") + atoms + " " + kRooms + ") (" + tasks + "))";
}

TEST(FleetConcurrency, TwoRobotsOneCupNeverBoth) {
  // Both robots can carry, both stand at the dock; two residents want the one cup.
  Case c(problem("(robot r1) (robot r2) (at r1 dock) (at r2 dock) (can-carry r1) (can-carry r2) (hand-free r1) (hand-free r2)"
                 " (obj-at cup kitchen) (resident-at anna room1) (resident-at ben room2)",
                 "(bring cup anna) (bring cup ben)"));
  exec::SimResult r = c.run();
  int picks = 0;
  for (const auto& a : r.actions)
    if (c.text(a.action).rfind("(!pick", 0) == 0) ++picks;
  EXPECT_EQ(picks, 1);
  // Both set out for the cup (each planned from a world where it lay in the kitchen);
  // the one that came second found it gone and replanned instead of picking blindly.
  bool replanned = false;
  for (const auto& e : r.log)
    if (e.kind == exec::LogKind::NOTE && e.text.find("no longer applies") != std::string::npos) replanned = true;
  EXPECT_TRUE(replanned);
  EXPECT_EQ(r.schedule.totals.done, 1u);
  EXPECT_EQ(r.schedule.totals.impossible, 1u);
}

TEST(FleetConcurrency, DeletionsAtTheStartAdditionsAtTheEndAFailureRestores) {
  Executive ex;
  ex.load_domain_file(carehome("domain.jshop"));
  ex.load_problem_text("p.jshop", problem("(robot r1) (robot r2) (at r1 kitchen) (at r2 dock) (can-carry r1) (hand-free r1) (obj-at cup kitchen)"
                                          " (resident-at anna room1)",
                                          "(bring cup anna)"));
  ex.load_priorities_file(carehome("carehome.priorities"));
  ex.start();
  EXPECT_EQ(ex.robots(), (std::vector<std::string>{"r1", "r2"}));
  auto has = [&](const std::string& atom) {
    auto w = ex.world();
    return std::find(w.begin(), w.end(), atom) != w.end();
  };
  std::optional<Action> pick = ex.next_action("r1", 0);
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->text, "(!pick r1 cup kitchen)");
  EXPECT_EQ(pick->robot, "r1");
  // While r1 picks: the cup is on the table for nobody, and not yet in r1's hand.
  EXPECT_FALSE(has("(obj-at cup kitchen)"));
  EXPECT_FALSE(has("(hand-free r1)"));
  EXPECT_FALSE(has("(holding r1 cup)"));
  EXPECT_FALSE(ex.next_action("r2", 0.5));  // r2 cannot carry: nothing for it
  // The pick fails: the cup is back on the table, r1's hand free again.
  ex.failed(pick->id, {}, 1);
  EXPECT_TRUE(has("(obj-at cup kitchen)"));
  EXPECT_TRUE(has("(hand-free r1)"));
  pick = ex.next_action("r1", 1);
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->text, "(!pick r1 cup kitchen)");
  ex.done(pick->id, 2);
  EXPECT_TRUE(has("(holding r1 cup)"));
  EXPECT_FALSE(has("(obj-at cup kitchen)"));
}

TEST(FleetConcurrency, NextWorkIsPlannedFromWhereTheRunningActionLeavesTheRobot) {
  // r1 is on its way to the kitchen to switch the radio on when water is asked for. While
  // it drives, the world says it is nowhere ((at r1 dock) went at the start, (at r1
  // kitchen) comes at the end); its next work is planned from where the drive leaves it:
  // it picks the water up in the kitchen without driving first. r2 cannot carry.
  Executive ex;
  ex.load_domain_file(carehome("domain.jshop"));
  ex.load_problem_text("p.jshop", problem("(robot r1) (robot r2) (at r1 dock) (at r2 room2) (can-carry r1) (hand-free r1) (device radio kitchen)"
                                          " (obj-at water kitchen) (resident-at anna room1)",
                                          "(switch_on radio)"));
  ex.load_priorities_file(carehome("carehome.priorities"));
  ex.start();
  std::optional<Action> go = ex.next_action("r1", 0);
  ASSERT_TRUE(go);
  EXPECT_EQ(go->text, "(!go r1 dock kitchen)");
  uint32_t water = ex.submit("(bring water anna)", 0.5);
  EXPECT_FALSE(ex.next_action("r2", 0.5));  // the replan; nothing r2 can do
  EXPECT_EQ(ex.request(water).robot, "r1");
  std::vector<std::string> steps;
  for (const auto& s : ex.plan())
    if (s.robot == "r1") steps.push_back(s.action);
  EXPECT_EQ(steps, (std::vector<std::string>{"(!go r1 dock kitchen)", "(!open r1 radio)", "(!pick r1 water kitchen)", "(!go r1 kitchen room1)",
                                             "(!hand r1 water anna)"}));
}

TEST(FleetAllocation, AnEmergencyGoesToTheRobotThatFinishesItFirst) {
  // r1 and r3 can lift; anna falls in room2. r3 stands next door, r1 at the dock.
  for (const char* near : {"r1", "r3"}) {
    std::string far = std::string(near) == "r1" ? "r3" : "r1";
    Case c(problem(std::string("(robot r1) (robot r2) (robot r3) (at ") + near + " room1) (at " + far + " dock) (at r2 room2)"
                       " (can-lift r1) (can-lift r3) (can-carry r2) (resident-at anna room2) (on-floor anna)",
                   "(emergency_fall anna)"));
    exec::SimResult r = c.run();
    ASSERT_EQ(r.schedule.totals.done, 1u);
    EXPECT_EQ(r.requests.front().robots, (std::vector<uint32_t>{static_cast<uint32_t>(c.roster.find(std::string(near)))})) << near;
    EXPECT_TRUE(c.actions_of(r, far).empty());
    EXPECT_TRUE(c.actions_of(r, "r2").empty()) << "r2 cannot lift";
  }
}

TEST(FleetAllocation, AnEmergencyPreemptsALowerRequestAtTheRobotsNextBoundary) {
  // r3 cleans room2 next to where ben falls; r1, the other lifter, is far away. r3 drops
  // the cleaning at its next boundary, helps ben, and the cleaning goes back to the pool:
  // r2, which cleans too, may carry it on.
  Case c(problem("(robot r1) (robot r2) (robot r3) (at r1 dock) (at r2 hall) (at r3 room1) (can-lift r1) (can-lift r3) (can-clean r2)"
                 " (can-clean r3) (resident-at ben room1) (dirty room2)",
                 "(clean room2)"),
         "(defevents e carehome (at 0.5 (change (add (on-floor ben)))) (at 0.5 (emergency_fall ben)))");
  exec::SimResult r = c.run();
  bool preempted = false;
  for (const auto& e : r.log)
    if (e.kind == exec::LogKind::PREEMPT && e.text == "(emergency_fall ben) preempts (clean room2) on r3") preempted = true;
  EXPECT_TRUE(preempted);
  ASSERT_GE(c.actions_of(r, "r3").size(), 2u);
  EXPECT_EQ(c.actions_of(r, "r3")[0], "(!go r3 room1 room2)");
  EXPECT_EQ(c.actions_of(r, "r3")[1], "(!go r3 room2 room1)") << "the first action after the preemption serves ben";
  EXPECT_EQ(r.schedule.totals.done, 2u);
  const exec::Request& clean = r.requests[0];
  EXPECT_EQ(clean.preemptions, 1u);
  EXPECT_TRUE(c.actions_of(r, "r1").empty());
}

TEST(FleetAllocation, APinnedRequestGoesToItsRobotOnly) {
  // r1 stands beside the lamp, r2 far away; the request says r2.
  Case c(problem("(robot r1) (robot r2) (at r1 room1) (at r2 dock) (device lamp room1)", ""),
         "(defevents e carehome (at 1 (switch_on lamp) :robot r2) (at 2 (switch_on lamp)))");
  exec::SimResult r = c.run();
  ASSERT_EQ(r.requests.size(), 2u);
  EXPECT_EQ(r.requests[0].robots, (std::vector<uint32_t>{1}));
  EXPECT_EQ(r.requests[1].robots, (std::vector<uint32_t>{0}));
  EXPECT_EQ(c.actions_of(r, "r2"), (std::vector<std::string>{"(!go r2 dock room1)", "(!open r2 lamp)"}));
}

TEST(FleetAllocation, ARobotThatCannotDoATaskNeverGetsIt) {
  Case c(read_file(carehome("problem.jshop")), read_file(carehome("morning.events")));
  for (exec::FleetPolicy p : {exec::FleetPolicy::PRIORITY, exec::FleetPolicy::QUICKEST_FINISH}) {
    exec::SimResult r = c.run(p);
    EXPECT_EQ(r.schedule.totals.done, r.requests.size()) << exec::fleet_policy_name(p);
    const lang::TermStore& ts = *c.model.terms;
    for (const auto& a : r.actions) {
      std::string task = c.model.name(ts.symbol_of(ts.head(r.requests[a.request].task)));
      std::string robot = c.roster.robots[static_cast<std::size_t>(a.robot)].text;
      // r1 lifts and carries, r2 carries and cleans, r3 lifts and cleans.
      if (task == "clean") {
        EXPECT_NE(robot, "r1");
      } else if (task == "bring") {
        EXPECT_NE(robot, "r3");
      } else if (task == "emergency_fall") {
        EXPECT_NE(robot, "r2");
      }
    }
  }
}

TEST(FleetAllocation, QuickestFinishKeepsEachRequestOnItsRobotAndNeverPreempts) {
  Case c(read_file(carehome("problem.jshop")), read_file(carehome("morning.events")));
  exec::SimResult r = c.run(exec::FleetPolicy::QUICKEST_FINISH);
  for (const auto& e : r.log) EXPECT_NE(e.kind, exec::LogKind::PREEMPT);
  for (const auto& q : r.requests) EXPECT_LE(q.robots.size(), 1u) << c.text(q.task);
}

// Drives the public executive over the care home's morning as the fleet simulation does:
// ends first, then the events of the moment, then every free robot asks until a round
// gives nothing out and shares nothing anew.
struct Driven {
  std::vector<Event> log;
  Schedule schedule;
  std::vector<std::string> world;
};

Driven drive_carehome(Executive& ex, std::vector<std::function<void(Executive&)>>* calls = nullptr) {
  lang::Model scratch;
  diag::DiagnosticSink sink;
  lang::load_domain_file(scratch, carehome("domain.jshop"), sink);
  exec::EventsFile events = exec::read_events_file(carehome("morning.events"), *scratch.terms);
  const lang::TermStore& ts = *scratch.terms;
  auto record = [&](std::function<void(Executive&)> f) {
    f(ex);
    if (calls) calls->push_back(std::move(f));
  };
  struct Armed {
    std::string op, robot;
    WorldChange change;
  };
  auto change_of = [&](const exec::WorldChange& c) {
    WorldChange w;
    for (auto a : c.add) w.add.push_back(lang::term_text(ts, a));
    for (auto a : c.del) w.del.push_back(lang::term_text(ts, a));
    return w;
  };
  std::vector<std::string> robots = ex.robots();
  struct Busy {
    std::optional<Action> action;
    double finish = 0;
    std::optional<WorldChange> fail_with;
  };
  std::vector<Busy> busy(robots.size());
  std::deque<Armed> armed;
  std::size_t next = 0;
  double t = 0;
  auto end = [&](std::size_t i, double when, const std::optional<WorldChange>& failure) {
    uint64_t id = busy[i].action->id;
    if (failure) record([id, when, f = *failure](Executive& e) { e.failed(id, f, when); });
    else record([id, when](Executive& e) { e.done(id, when); });
    busy[i] = Busy{};
  };
  for (;;) {
    while (next < events.events.size() && events.events[next].time <= t) {
      const exec::Event& e = events.events[next++];
      if (e.kind == exec::EventKind::REQUEST) {
        std::string task = lang::term_text(ts, e.task);
        double when = e.time;
        record([task, when](Executive& x) { x.submit(task, when); });
      } else if (e.kind == exec::EventKind::CHANGE) {
        WorldChange w = change_of(e.change);
        double when = e.time;
        record([w, when](Executive& x) { x.update_world(w, when); });
      } else {
        Armed f{scratch.name(e.op), e.robot ? lang::term_text(ts, e.robot) : "", change_of(e.change)};
        bool now = false;
        for (std::size_t i = 0; i < robots.size() && !now; ++i)
          if (busy[i].action && busy[i].action->name == f.op && (f.robot.empty() || f.robot == robots[i])) {
            end(i, e.time, f.change);
            now = true;
          }
        if (!now) {
          armed.push_back(f);
          std::string note = "the next " + f.op + (f.robot.empty() ? "" : " of " + f.robot) + " will fail";
          double when = e.time;
          record([note, when](Executive& x) { x.note(note, when); });
        }
      }
    }
    for (;;) {
      bool started = false;
      std::size_t replans = 0;
      for (const auto& e : ex.log()) replans += e.kind == "replan";
      for (std::size_t i = 0; i < robots.size(); ++i) {
        if (busy[i].action) continue;
        auto given = std::make_shared<std::optional<Action>>();
        std::string robot = robots[i];
        double when = t;
        record([given, robot, when](Executive& x) { *given = x.next_action(robot, when); });
        std::optional<Action> a = *given;
        if (!a) continue;
        started = true;
        busy[i].action = a;
        busy[i].finish = t + a->duration;
        auto it = std::find_if(armed.begin(), armed.end(), [&](const Armed& f) { return f.op == a->name && (f.robot.empty() || f.robot == robots[i]); });
        if (it != armed.end()) {
          busy[i].fail_with = it->change;
          armed.erase(it);
        }
      }
      std::size_t after = 0;
      for (const auto& e : ex.log()) after += e.kind == "replan";
      if (!started && after == replans) break;
    }
    double next_finish = 1e300;
    for (const Busy& b : busy)
      if (b.action) next_finish = std::min(next_finish, b.finish);
    bool more = next < events.events.size();
    if (!more && next_finish == 1e300) break;
    if (more && events.events[next].time < next_finish) {
      t = events.events[next].time;
      continue;
    }
    t = next_finish;
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (busy[i].action && busy[i].finish <= t) end(i, t, busy[i].fail_with);
  }
  return {ex.log(), ex.schedule(), ex.world()};
}

void load_carehome(Executive& ex) {
  ex.load_domain_file(carehome("domain.jshop"));
  ex.load_problem_file(carehome("problem.jshop"));
  ex.load_priorities_file(carehome("carehome.priorities"));
  ex.load_durations_file(carehome("carehome.durations"));
}

TEST(FleetPublic, TheLiveExecutiveMakesTheSameDecisionsAsChopRun) {
  Executive ex;
  load_carehome(ex);
  ex.start();
  Driven live = drive_carehome(ex);
  Simulation sim;
  sim.load_domain_file(carehome("domain.jshop"));
  sim.load_problem_file(carehome("problem.jshop"));
  sim.load_priorities_file(carehome("carehome.priorities"));
  sim.load_durations_file(carehome("carehome.durations"));
  sim.load_events_file(carehome("morning.events"));
  std::vector<Simulation::Result> runs = sim.run({});
  ASSERT_EQ(runs.size(), 3u);
  const Simulation::Result& first = runs.front();
  ASSERT_EQ(live.log.size(), first.log.size());
  for (std::size_t i = 0; i < live.log.size(); ++i) {
    EXPECT_EQ(live.log[i].time, first.log[i].time) << i;
    EXPECT_EQ(live.log[i].text, first.log[i].text) << i;
    EXPECT_EQ(live.log[i].robot, first.log[i].robot) << i;
  }
  ASSERT_EQ(live.schedule.rows.size(), first.schedule.rows.size());
  for (std::size_t i = 0; i < live.schedule.rows.size(); ++i) {
    EXPECT_EQ(live.schedule.rows[i].finish, first.schedule.rows[i].finish);
    EXPECT_EQ(live.schedule.rows[i].robots, first.schedule.rows[i].robots);
  }
  EXPECT_EQ(live.schedule.done, 10u);
}

TEST(FleetPublic, TheSameCallsReplayedGiveTheSameLogScheduleAndWorld) {
  Executive ex;
  load_carehome(ex);
  ex.start();
  std::vector<std::function<void(Executive&)>> calls;
  Driven first = drive_carehome(ex, &calls);
  Executive again;
  load_carehome(again);
  again.start();
  for (auto& call : calls) call(again);
  ASSERT_EQ(again.log().size(), first.log.size());
  for (std::size_t i = 0; i < first.log.size(); ++i) {
    EXPECT_EQ(again.log()[i].text, first.log[i].text);
    EXPECT_EQ(again.log()[i].robot, first.log[i].robot);
  }
  EXPECT_EQ(again.world(), first.world);
  EXPECT_EQ(again.schedule().total_response, first.schedule.total_response);
}

TEST(FleetPublic, CallsThatNameNoRobotOrTheWrongOne) {
  Executive ex;
  load_carehome(ex);
  ex.start();
  try {
    ex.next_action(0.0);
    FAIL() << "no robot named";
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::ROBOT_NEEDED);
    EXPECT_STREQ(e.what(), "next_action: the problem has 3 robots (r1, r2, r3): say which");
  }
  try {
    ex.next_action("r9", 0.0);
    FAIL() << "unknown robot";
  } catch (const StateError& e) {
    EXPECT_EQ(e.kind(), StateError::Kind::UNKNOWN_ROBOT);
    EXPECT_STREQ(e.what(), "next_action: no robot is called 'r9' (the robots: r1, r2, r3)");
  }
  // Names are case-insensitive, as every name of a domain is.
  std::optional<Action> a = ex.next_action("R2", 0.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->robot, "r2");
  Executive single;
  single.load_domain_file(std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/domain.jshop");
  single.load_problem_file(std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/problem.jshop");
  single.start();
  EXPECT_TRUE(single.robots().empty());
  EXPECT_THROW(single.next_action("r1", 0.0), StateError);
  std::optional<Action> b = single.next_action(0.0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->robot, "");
}

TEST(FleetPublic, OneRobotPoliciesAreRefusedWithSeveralRobots) {
  Simulation sim;
  sim.load_domain_file(carehome("domain.jshop"));
  sim.load_problem_file(carehome("problem.jshop"));
  sim.load_priorities_file(carehome("carehome.priorities"));
  try {
    sim.run({}, {ExecPolicy::ARRIVAL});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.diagnostic().message, "the policy 'arrival' is for one robot, and the problem names 3 robots (use priority, one-robot or quickest-finish)");
  }
}

// ---------------------------------------------------------------------------------
// Bad input.

std::string run_tool(const std::string& args, int& status) {
  std::string cmd = std::string(CHOP_TOOL) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  status = WEXITSTATUS(pclose(p));
  return out;
}

struct TempFile {
  std::string path;
  TempFile(const std::string& name, const std::string& text) : path(std::string(CHOP_BINARY_DIR) + "/" + name) {
    std::ofstream(path, std::ios::binary) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
};

TEST(FleetInput, ARobotAtomOfTheWrongArityIsAPositionedError) {
  TempFile p("fleet_bad_robot.jshop", "(defproblem p carehome\n  ((robot r1) (robot r2 r3)\n   (at r1 dock))\n  ())\n");
  int status = 0;
  std::string out = run_tool("run " + carehome("domain.jshop") + " " + p.path + " --priorities " + carehome("carehome.priorities") + " --events " +
                                 carehome("morning.events"),
                             status);
  EXPECT_EQ(status, 20);
  EXPECT_EQ(out, p.path + ":2:15: error: expected 1 argument for the robot atom '(robot r2 r3)', found 2\n    ((robot r1) (robot r2 r3)\n"
                 "                ^\n");
  Executive ex;
  ex.load_domain_file(carehome("domain.jshop"));
  ex.load_problem_file(p.path);
  try {
    ex.start();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.diagnostic().line, 2u);
    EXPECT_EQ(e.diagnostic().column, 15u);
  }
}

TEST(FleetInput, AnUnknownRobotInAnEventIsAPositionedError) {
  TempFile ev("fleet_bad_robot.events", "(defevents m carehome\n  (at 4 (fails !mop) :robot r9))\n");
  int status = 0;
  std::string out = run_tool("run " + carehome("domain.jshop") + " " + carehome("problem.jshop") + " --priorities " +
                                 carehome("carehome.priorities") + " --events " + ev.path,
                             status);
  EXPECT_EQ(status, 20);
  EXPECT_EQ(out, ev.path + ":2:29: error: expected one of the problem's robots (r1, r2, r3), found 'r9'\n    (at 4 (fails !mop) :robot r9))\n"
                  "                              ^\n");
  // A problem without robots has none to name.
  out = run_tool("run " + std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/domain.jshop " + std::string(CHOP_SOURCE_DIR) +
                     "/examples/home-dynamic/problem.jshop --priorities " + std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/home.priorities --events " + ev.path,
                 status);
  EXPECT_EQ(status, 20);
  EXPECT_NE(out.find(":2:29: error: expected no ':robot' (the problem names no robots: it has one implicit robot), found 'r9'"), std::string::npos) << out;
}

// ---------------------------------------------------------------------------------
// One implicit robot: byte for byte what chop printed before robots existed (the golden
// files were written by the chop of the commit before; the clairvoyant's time varies).

TEST(FleetSingleRobot, ChopRunPrintsWhatItPrintedBeforeRobots) {
  std::string dir = std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/";
  std::string args = "run " + dir + "domain.jshop " + dir + "problem.jshop --priorities " + dir + "home.priorities --events " + dir +
                     "morning.events --durations " + dir + "home.durations";
  // The clairvoyant's "seconds" (how long its search took) is the one figure that varies.
  auto without_seconds = [](const std::string& text) {
    const std::string key = "\"seconds\": ";
    std::string out;
    std::size_t from = 0;
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, from)) {
      out.append(text, from, at + key.size() - from);
      out += '0';
      from = std::min(text.find_first_not_of("0123456789.e-", at + key.size()), text.size());
    }
    out.append(text, from, std::string::npos);
    return out;
  };
  for (const char* format : {"text", "json", "html"}) {
    int status = 0;
    std::string out = run_tool(args + " --format " + format, status);
    EXPECT_EQ(status, 0);
    std::string golden = read_file(std::string(CHOP_SOURCE_DIR) + "/tests/exec/golden/home-dynamic." + format);
    EXPECT_EQ(without_seconds(out), without_seconds(golden)) << format;
  }
  int status = 0;
  std::string out = run_tool(args + " --order optimal", status);
  EXPECT_EQ(out, read_file(std::string(CHOP_SOURCE_DIR) + "/tests/exec/golden/home-dynamic-optimal.text"));
}

}  // namespace
}  // namespace chop
