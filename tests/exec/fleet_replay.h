// An independent replay of a fleet run against the concurrency rule (docs/fleet.md):
// written here, in the tests, not in the executive, with the plan validator (which shares
// no code with the planner or the executive) to decide whether an action applies and
// what it changes. It rebuilds the world from the initial state, the events and the
// actions the run reports, moment by moment: the actions that end (done: their additions
// apply; failed: their deletions come back, then the failure event's change), then the
// events' world changes, then the actions that start, each of which must apply in the
// world as it is then (holding (self ROBOT)), its deletions applied at once. It also
// checks that no robot runs two actions at once and that the world it ends with is the
// world the run reports. Actions are assumed to last more than zero time.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "exec/events.h"
#include "exec/robots.h"
#include "exec/simulation.h"
#include "lang/printer.h"
#include "search/validator.h"

namespace chop::test {

struct ReplayReport {
  std::size_t actions = 0;            // actions replayed
  std::vector<std::string> problems;  // empty: the run keeps the rule
  bool ok() const { return problems.empty(); }
};

inline ReplayReport replay_concurrency(const lang::Model& model, const logic::FunctionTable& functions, const exec::Roster& roster,
                                       const std::vector<lang::TermId>& initial_world, const std::vector<exec::Event>& events,
                                       const exec::SimResult& run) {
  using lang::TermId;
  const lang::TermStore& ts = *model.terms;
  search::Validator validator(model, functions);
  ReplayReport report;
  std::vector<TermId> world = initial_world;
  auto holds = [&](TermId a) { return std::find(world.begin(), world.end(), a) != world.end(); };
  auto add = [&](TermId a) {
    if (!holds(a)) world.push_back(a);
  };
  auto remove = [&](TermId a) { world.erase(std::remove(world.begin(), world.end(), a), world.end()); };
  auto say = [&](double t, const std::string& what) { report.problems.push_back("at " + lang::format_number(t) + ": " + what); };

  struct Pending {
    bool active = false;
    std::size_t action = 0;
    std::vector<TermId> deleted, added;
  };
  std::vector<Pending> pending(roster.robots.size());
  std::vector<bool> fail_used(events.size(), false);

  // The moments, in order: every action's start and end, every event's time.
  std::vector<double> moments;
  for (const auto& a : run.actions) {
    moments.push_back(a.start);
    moments.push_back(a.finish);
  }
  for (const auto& e : events) moments.push_back(e.time);
  std::sort(moments.begin(), moments.end());
  moments.erase(std::unique(moments.begin(), moments.end()), moments.end());

  for (double t : moments) {
    // 1. Ends, robot by robot.
    for (std::size_t r = 0; r < pending.size(); ++r) {
      Pending& p = pending[r];
      if (!p.active || run.actions[p.action].finish != t) continue;
      const exec::ExecutedAction& a = run.actions[p.action];
      if (!a.failed) {
        for (TermId x : p.added) add(x);
      } else {
        for (TermId x : p.deleted) add(x);
        // The failure's change: the first failure event of that operator (and robot, when
        // it names one) not yet used, at or before the end.
        lang::SymbolId op = ts.symbol_of(ts.head(a.action));
        bool found = false;
        for (std::size_t k = 0; k < events.size() && !found; ++k) {
          const exec::Event& e = events[k];
          if (fail_used[k] || e.kind != exec::EventKind::FAIL || e.op != op || e.time > t) continue;
          if (e.robot && e.robot != roster.robots[r].name) continue;
          fail_used[k] = true;
          found = true;
          for (TermId x : e.change.del) remove(x);
          for (TermId x : e.change.add) add(x);
        }
        if (!found) say(t, lang::term_text(ts, a.action) + " failed with no failure event for it");
      }
      p.active = false;
    }
    // 2. The world changes of this moment.
    for (const auto& e : events) {
      if (e.time != t || e.kind != exec::EventKind::CHANGE) continue;
      for (TermId x : e.change.del) remove(x);
      for (TermId x : e.change.add) add(x);
    }
    // 3. Starts, in the order the run gave them out.
    for (std::size_t i = 0; i < run.actions.size(); ++i) {
      const exec::ExecutedAction& a = run.actions[i];
      if (a.start != t) continue;
      ++report.actions;
      if (a.robot < 0 || static_cast<std::size_t>(a.robot) >= pending.size()) {
        say(t, lang::term_text(ts, a.action) + " names no robot of the roster");
        continue;
      }
      Pending& p = pending[static_cast<std::size_t>(a.robot)];
      const exec::Robot& robot = roster.robots[static_cast<std::size_t>(a.robot)];
      if (p.active) say(t, robot.text + " starts " + lang::term_text(ts, a.action) + " while it runs " + lang::term_text(ts, run.actions[p.action].action));
      std::vector<TermId> view = exec::with_self(ts, world, &robot);
      search::ActionReplay fx = validator.replay_action(view, a.action);
      if (!fx.applies) {
        say(t, robot.text + " starts " + lang::term_text(ts, a.action) + ", which does not apply in the world then: " + fx.message);
        continue;
      }
      p = Pending{true, i, {}, fx.added};
      for (TermId x : fx.deleted) {
        if (x == robot.self_atom) continue;
        remove(x);
        p.deleted.push_back(x);
      }
    }
  }
  for (const Pending& p : pending)
    if (p.active) say(run.actions[p.action].start, lang::term_text(ts, run.actions[p.action].action) + " never ends");
  std::vector<TermId> mine = world, theirs = run.final_world;
  std::sort(mine.begin(), mine.end());
  std::sort(theirs.begin(), theirs.end());
  if (mine != theirs) report.problems.push_back("the replayed final world differs from the run's");
  return report;
}

}  // namespace chop::test
