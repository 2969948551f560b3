// The clairvoyant yardstick: the best schedule an executive that knew every event in
// advance (arrivals, failures, world changes) could have achieved under the same rules
// as the priority executive: categories strict, no request started before it arrived,
// the running request kept until it is done except that an emergency takes the robot at
// the next action boundary. The only freedom those rules leave is which request of the
// best category present the robot takes each time it is free; the yardstick searches
// over those choices, driving the real executive through ExecutiveOptions::choose, so
// every schedule it reports is one the simulation actually ran (replay `choices` to see
// it again).
//
// The objective, lexicographic: fewest requests not done, then least total lateness
// past the deadlines, then least total response. Branch and bound, depth first: each
// simulation runs one complete schedule (the table's preference wherever the prefix of
// choices ends), then every other choice at each later moment is tried unless a bound
// on that moment (responses so far, and every open request waiting at least until then)
// shows it cannot beat the best. For up to `exact_max_requests` requests the search runs
// to the end (or to `max_runs` or `node_budget`, then it is not exact); beyond, only `bound_runs`
// schedules are tried and the yardstick is a lower bound: the preemptive relaxation
// (shortest remaining time first, from the arrivals) with each request taking the least
// robot time it took in any schedule tried.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "exec/simulation.h"

namespace chop::exec {

struct ClairvoyantOptions {
  SimOptions sim;                       // policy and order are set by the yardstick
  std::size_t exact_max_requests = 10;  // search to the end up to this many requests
  uint64_t max_runs = 20'000;           // schedules simulated before the search gives up its proof
  // Planner search nodes, summed over every schedule simulated, before the search gives
  // up its proof (0: none). A count, not a clock: the same events give the same yardstick.
  uint64_t node_budget = 500'000;
  uint64_t bound_runs = 50;             // beyond exact_max_requests: schedules tried
};

// The yardstick's figures for one category (or the total).
struct YardstickFigure {
  std::string category;  // empty: the total
  int rank = 0;
  double response = 0.0;  // total response (exact) or a lower bound on it
};

struct Clairvoyant {
  bool exact = false;          // `run` is the best schedule under the rules
  std::string method;          // how it was found, for people
  SimResult run;               // the best schedule found, replayed with the log on
  std::vector<uint32_t> choices;  // the request taken at each moment of choice, in order
  std::vector<YardstickFigure> figures;  // the total first, then each category by rank
  uint64_t runs = 0, pruned = 0;
  uint64_t nodes = 0;  // planner search nodes over every schedule simulated
  double seconds = 0.0;
};

Clairvoyant clairvoyant(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                        const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                        const std::vector<Event>& events, const ClairvoyantOptions& options = {});

// The schedule the choices make: the executive (priority policy) takes `choices[k]` at
// its k-th moment of choice, and its table preference after the last one.
SimResult replay_choices(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                         const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                         const std::vector<Event>& events, const SimOptions& options, const std::vector<uint32_t>& choices);

// A lower bound on the total response of `jobs` (arrival, robot time) on one robot that
// may interrupt any job at any moment: shortest remaining time first.
double preemptive_response_bound(std::vector<std::pair<double, double>> jobs);

// A policy's figure against the yardstick's: policy / yardstick (1 when both are 0,
// -1 when only the yardstick's is 0).
double yardstick_ratio(double policy, double yardstick);

// The figures of a run in the yardstick's shape: the total, then each category by rank.
std::vector<YardstickFigure> run_figures(const SimResult& run);

}  // namespace chop::exec
