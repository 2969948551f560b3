#include "exec/fleet_simulation.h"

#include <algorithm>
#include <deque>
#include <limits>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;

namespace {

// A failure waiting for the next action of its operator (of its robot, when it names one).
struct Armed {
  lang::SymbolId op;
  TermId robot;  // 0: any robot
  const WorldChange* change;
};

struct RobotState {
  bool running = false;
  double finish_at = 0.0;
  const WorldChange* fail_with = nullptr;  // its action fails at its end
  std::size_t record = 0;                  // its action's index in SimResult::actions
};

}  // namespace

SimResult simulate_fleet(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                         const Roster& roster, const std::vector<TermId>& initial_world, const std::vector<TermId>& initial_tasks,
                         const std::vector<Event>& events, const FleetSimOptions& options) {
  const lang::TermStore& ts = *model.terms;
  FleetOptions fo;
  fo.policy = options.policy;
  fo.base.preempt_rank = options.preempt_rank;
  fo.base.log = options.log;
  fo.base.limits = options.limits;
  const Durations* durations = options.durations;
  fo.base.duration = [&ts, durations](TermId a, double cost) { return action_duration(ts, durations, a, cost); };
  Fleet fleet(model, functions, table, roster, initial_world, std::move(fo));
  SimResult out;
  out.label = fleet_policy_name(options.policy);
  for (const Robot& r : roster.robots) out.robots.push_back(r.text);
  for (TermId t : initial_tasks) {
    fleet.submit(t, 0.0);
    if (options.record_worlds) out.arrival_worlds.push_back(initial_world);
  }

  std::vector<RobotState> robots(roster.robots.size());
  std::deque<Armed> armed;
  std::size_t ei = 0;
  double t = 0.0;
  auto op_of = [&](TermId action) { return ts.symbol_of(ts.head(action)); };
  auto end_running = [&](std::size_t i, double when, const WorldChange* failure) {
    ExecutedAction& a = out.actions[robots[i].record];
    a.finish = when;
    a.failed = failure != nullptr;
    if (failure) fleet.action_failed(i, *failure, when);
    else fleet.action_done(i, when);
    robots[i].running = false;
    robots[i].fail_with = nullptr;
  };
  auto matches = [&](const Armed& f, std::size_t i, TermId action) {
    return f.op == op_of(action) && (f.robot == 0 || f.robot == roster.robots[i].name);
  };
  auto apply_event = [&](const Event& e) {
    switch (e.kind) {
      case EventKind::REQUEST:
        fleet.submit(e.task, e.time, e.deadline, roster.find(e.robot));
        if (options.record_worlds) out.arrival_worlds.push_back(fleet.world());
        break;
      case EventKind::CHANGE: fleet.change_world(e.change, e.time, roster.find(e.robot)); break;
      case EventKind::FAIL: {
        Armed f{e.op, e.robot, &e.change};
        for (std::size_t i = 0; i < robots.size(); ++i)
          if (robots[i].running && matches(f, i, fleet.queue(i).running->action)) {
            end_running(i, e.time, &e.change);
            return;
          }
        armed.push_back(f);
        fleet.note(e.time, "the next " + model.name(e.op) + (e.robot ? " of " + lang::term_text(ts, e.robot) : std::string()) + " will fail");
        break;
      }
    }
  };
  // Every free robot asks until a whole round starts nothing and shares nothing out anew
  // (a replan in one robot's call may give work to a robot that asked before it).
  auto dispatch = [&]() {
    for (;;) {
      bool started = false;
      uint64_t replans = fleet.stats().replans;
      for (std::size_t i = 0; i < robots.size(); ++i) {
        if (robots[i].running) continue;
        if (out.actions.size() >= options.max_actions) {
          out.stopped = true;
          return;
        }
        std::optional<NextAction> a = fleet.next_action(i, t);
        if (!a) continue;
        started = true;
        ExecutedAction rec;
        rec.start = t;
        rec.action = a->action;
        rec.request = a->request;
        rec.robot = static_cast<int>(i);
        if (options.record_worlds) rec.world_before = fleet.world();
        robots[i].record = out.actions.size();
        out.actions.push_back(std::move(rec));
        robots[i].running = true;
        robots[i].finish_at = t + action_duration(ts, durations, a->action, a->cost);
        auto it = std::find_if(armed.begin(), armed.end(), [&](const Armed& f) { return matches(f, i, a->action); });
        if (it != armed.end()) {
          robots[i].fail_with = it->change;
          armed.erase(it);
        }
      }
      if (!started && fleet.stats().replans == replans) return;
    }
  };
  while (!out.stopped) {
    while (ei < events.size() && events[ei].time <= t) apply_event(events[ei++]);
    dispatch();
    if (out.stopped) break;
    double next_finish = std::numeric_limits<double>::infinity();
    for (const RobotState& r : robots)
      if (r.running) next_finish = std::min(next_finish, r.finish_at);
    bool more_events = ei < events.size();
    if (!more_events && next_finish == std::numeric_limits<double>::infinity()) break;
    if (more_events && events[ei].time < next_finish) {
      t = events[ei].time;
      continue;
    }
    t = next_finish;
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (robots[i].running && robots[i].finish_at <= t) end_running(i, t, robots[i].fail_with);
  }
  out.log = fleet.log();
  out.schedule = fleet.schedule();
  out.requests.assign(fleet.requests().begin(), fleet.requests().end());
  out.final_world = fleet.world();
  out.stats = fleet.stats();
  return out;
}

}  // namespace chop::exec
