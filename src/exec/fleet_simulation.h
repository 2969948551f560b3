// `chop run` with several robots: the fleet over a list of events in simulated time.
// Every robot runs its actions at the same time as the others; an action lasts its
// duration. At each moment, the actions that end then end first (in robot order), then
// the events of that moment happen, then every robot that is free asks for its next
// action, until none gets one. A failure event `(fails !op ...)` fails the next action
// of that operator (of the robot it names, with `:robot`), at once when one is running.
#pragma once

#include <vector>

#include "exec/fleet.h"
#include "exec/simulation.h"

namespace chop::exec {

struct FleetSimOptions {
  FleetPolicy policy = FleetPolicy::PRIORITY;
  int preempt_rank = 1;
  const Durations* durations = nullptr;  // may be null: every action lasts its cost
  bool log = true;
  bool record_worlds = false;            // each action's world before it, each request's at arrival
  uint64_t max_actions = 1'000'000;      // a safety stop
  search::SearchLimits limits{1, 0.0, 200'000, 1'000'000};
};

// `roster` names at least one robot. The result's label is the policy's name, with the
// number of robots when `label` is empty.
SimResult simulate_fleet(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                         const Roster& roster, const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                         const std::vector<Event>& events, const FleetSimOptions& options);

}  // namespace chop::exec
