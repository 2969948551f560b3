// Runs the executive over a list of events in simulated time: an action lasts its
// duration (from a durations table, else its cost); events that come while an action
// runs take effect at once (a failure of the running action ends it there), and the
// executive sees them at the next action boundary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "exec/events.h"
#include "exec/executive.h"

namespace chop::exec {

struct SimOptions {
  Policy policy = Policy::PRIORITY;
  Order order = Order::TABLE;             // PRIORITY: the order inside each category
  std::size_t optimal_exact_max = 8;      // see ExecutiveOptions
  uint64_t optimal_node_limit = 20'000;
  decltype(ExecutiveOptions::choose) choose;  // see ExecutiveOptions; the clairvoyant's hook
  int preempt_rank = 1;
  const Durations* durations = nullptr;  // may be null: every action lasts its cost
  bool log = true;
  bool record_worlds = false;            // keep the world each action started in
  uint64_t max_actions = 1'000'000;      // a safety stop
  search::SearchLimits limits{1, 0.0, 200'000, 1'000'000};  // for each planner call
};

struct ExecutedAction {
  double start = 0.0, finish = 0.0;
  lang::TermId action = 0;
  uint32_t request = 0;
  bool failed = false;
  std::vector<lang::TermId> world_before;  // with record_worlds
  int robot = -1;                          // with several robots: the one that ran it (roster index)
};

struct SimResult {
  Policy policy = Policy::PRIORITY;
  std::string label;  // "priority", "priority (optimal)", "arrival", "jshop2", "clairvoyant"...
  std::vector<LogEntry> log;
  ExecSchedule schedule;
  std::vector<Request> requests;
  std::vector<ExecutedAction> actions;
  std::vector<lang::TermId> final_world;
  Executive::Stats stats;
  bool stopped = false;  // hit max_actions
  // With several robots (exec/fleet_simulation.h): their names, the roster's order; and
  // the world each request arrived in (with record_worlds), by request id. Empty for
  // the one-robot executive.
  std::vector<std::string> robots;
  std::vector<std::vector<lang::TermId>> arrival_worlds;
};

// The task atoms of a problem's task list, in textual order: its requests at time 0.
std::vector<lang::TermId> task_atoms(const lang::TaskTree& tasks);

// How long an action lasts under `durations` (null: its cost); never negative.
double action_duration(const lang::TermStore& terms, const Durations* durations, lang::TermId action, double cost);

// The name a run goes by: the policy, with the order when it is not the table's.
std::string run_label(Policy policy, Order order);

SimResult simulate(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                   const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                   const std::vector<Event>& events, const SimOptions& options);

}  // namespace chop::exec
