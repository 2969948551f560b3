// The order of the requested tasks that keeps people waiting least. Categories stay
// strict (immediate tasks first, then by rank; unlisted tasks last, in request order);
// inside each category the tasks are ordered to minimise the total waiting time of that
// category's requests, where a request waits from time 0 until its task is done and a
// task lasts what its own actions cost (or `OrderOptions::duration` says) when it is
// planned alone from the state the previous tasks leave (travel included). The objective
// is lexicographic over the categories, highest first: a lower category never buys time
// at a higher one's cost. A task with a deadline (`RequestedTask::due`) is late by how
// far it finishes past it; inside a category the total lateness comes before waiting.
//
// Small categories are solved exactly by branch and bound over the orders, started from
// the heuristic's order: children tried shortest first, a dominance table over (state,
// tasks left) that makes it a dynamic programme over the states reached, and a lower
// bound: every request still waiting is done no earlier than the quickest next task.
// Larger categories get a heuristic: best insertion, then pairwise swaps until none
// improves; the result then says it is not proven optimal, and `lower_bound` holds the
// SPT bound (each task at the cheapest duration seen, shortest first) to measure the gap.
//
// `seen_minimum_bound` adds that SPT bound to the exact search. It prunes far more, but
// it is a lower bound only if no state the search has not reached makes some task
// cheaper than every state it has: true for many domains, not for all (the brute-force
// test finds requests where it loses the optimum), so it is off by default.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "lang/model.h"
#include "priority/ordering.h"
#include "search/planner.h"

namespace chop::priority {

struct OrderOptions {
  search::SearchLimits task_search;  // for each task planned alone; max_plans is forced to 1
  std::size_t exact_max_tasks = 12;  // every category at most this large: exact branch and bound
  uint64_t node_limit = 0;           // exact search nodes; 0: none (hit: best found so far)
  double time_limit_seconds = 0.0;   // the whole ordering; 0: none
  bool seen_minimum_bound = false;   // see the header comment
  // How long an action lasts; null: its cost.
  std::function<double(lang::TermId action, double cost)> duration;
  // An order of all the tasks (indices), timed first; a task with `keep_reference_finish`
  // may then finish no later than it does there, so the reference itself stays feasible.
  std::vector<uint32_t> reference;
  // Where the plans are remembered; null: for this call only. See TimerMemo.
  struct TimerMemo* memo = nullptr;
};

struct OrderStats {
  uint64_t nodes = 0;               // exact search: orders prefixes expanded
  uint64_t pruned = 0;              // prefixes cut by the lower bound
  uint64_t dominated = 0;           // prefixes cut because a prefix reaching the same state did no worse
  uint64_t bound_improvements = 0;  // complete orders better than the best so far (heuristic included)
  uint64_t heuristic_moves = 0;     // insertions and swaps evaluated
  uint64_t task_plans = 0;          // tasks planned alone (each (task, state) once)
  search::SearchStats search;       // summed over those plans
  double seconds = 0.0;
};

// The tasks done one after another in some order, timed by planning each alone.
struct TimedOrder {
  std::vector<uint32_t> order;         // indices into the requested tasks
  bool feasible = false;               // every task has a plan where it stands
  std::vector<double> durations;       // per position
  std::vector<double> finish;          // per position; the waiting time of that request
  std::vector<double> group_waiting;   // per category group, highest first
  std::vector<double> group_lateness;  // per category group: time past the deadlines
  double total_waiting = 0.0;
  double total_lateness = 0.0;
  double makespan = 0.0;
  std::string message;                 // not feasible: which task has no plan after which
};

struct OptimalOrder {
  TimedOrder best;
  bool proven_optimal = false;
  std::vector<double> lower_bound;  // per group: a lower bound on its waiting (= best when proven)
  OrderStats stats;
  std::string method;               // "branch and bound" or "best insertion + pairwise swaps"
  TimedOrder reference;             // OrderOptions::reference timed (empty without one)
};

// The requested tasks in category groups, in priority order: the immediate tasks, then
// one group per rank, then each unlisted task alone. Indices into `tasks`.
std::vector<std::vector<uint32_t>> category_groups(const std::vector<RequestedTask>& tasks);

// What a TaskTimer learns: every task list planned alone from a state, keyed by the
// list's content (not its index), so that a caller who times the same requests again
// from the same states (the executive, replan after replan: the state a request leaves
// is where the next one starts once it has run as planned) plans each pair once. The
// plans, durations and search limits must be the same on every use.
struct TimerMemo {
  struct Run {
    bool ok = false;
    bool fell_back = false;  // the plan is of RequestedTask::fallback
    bool cut = false;        // no plan, and a search limit cut the search short
    double duration = 0.0;
    uint32_t next = 0;       // the state the task leaves
    search::Plan plan;       // the plan found (ok)
  };
  struct VecHash {
    std::size_t operator()(const std::vector<uint32_t>& v) const;
  };
  std::vector<std::vector<lang::TermId>> states;                  // state id -> atoms, first seen order
  std::unordered_map<std::vector<lang::TermId>, uint32_t, VecHash> ids;  // sorted atoms -> state id
  std::unordered_map<std::vector<uint32_t>, uint32_t, VecHash> works;    // task list content -> work id
  std::unordered_map<uint64_t, Run> runs;                         // (state id << 24 | work id) -> run
  uint64_t hits = 0, plans = 0;                                    // runs found here / planned

  uint32_t state_id(const std::vector<lang::TermId>& atoms);
  uint32_t work_id(const lang::TaskTree& tree, const lang::TaskTree* fallback);
  const Run* find(uint32_t state, uint32_t work) const;
  void clear();
};

// Times tasks planned alone from states, remembering every (task, state) it has planned.
class TaskTimer {
public:
  using Run = TimerMemo::Run;

  using Duration = std::function<double(lang::TermId action, double cost)>;
  // `duration` (may be null: an action lasts its cost) times each plan.
  // `memo` (may be null: one of its own) keeps what it plans beyond its life.
  TaskTimer(search::Planner& planner, const std::vector<RequestedTask>& tasks, const search::SearchLimits& limits,
            Duration duration = nullptr, TimerMemo* memo = nullptr);

  // The id of a state given by its atoms (in the order the planner should see them).
  uint32_t state_id(const std::vector<lang::TermId>& atoms);
  const Run& run(uint32_t task, uint32_t state);
  // The cheapest duration the task has had from any state timed so far (0 if none).
  double cheapest(uint32_t task) const { return cheapest_[task] < 0 ? 0.0 : cheapest_[task]; }
  bool limited() const { return limited_; }  // some task search hit a limit
  const RequestedTask& task(uint32_t t) const { return tasks_[t]; }
  const OrderStats& stats() const { return stats_; }

  // Times `order` from `state`.
  TimedOrder time_order(const std::vector<uint32_t>& order, uint32_t state, const std::vector<std::vector<uint32_t>>& groups);

private:
  search::Planner& planner_;
  const std::vector<RequestedTask>& tasks_;
  search::SearchLimits limits_;
  Duration duration_;
  TimerMemo own_memo_;
  TimerMemo& memo_;
  std::vector<lang::TaskTree> alone_;                 // task -> a task list holding only it
  std::vector<lang::TaskTree> fallback_;              // task -> one holding its fallback (empty: none)
  std::vector<uint32_t> work_;                        // task -> its work id in the memo
  std::vector<double> cheapest_;                      // task -> cheapest duration seen, -1 none
  bool limited_ = false;
  OrderStats stats_;
};

// The order minimising each category's total waiting, categories highest first.
OptimalOrder optimal_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                           const OrderOptions& options = {});

// Shortest task first: inside each category, the task that is quickest from the current
// state goes next (ties in priority order).
TimedOrder spt_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                     const search::SearchLimits& task_search = {});

// Times a given order, each task planned alone after the previous ones.
TimedOrder time_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                      const std::vector<uint32_t>& order, const search::SearchLimits& task_search = {});

}  // namespace chop::priority
