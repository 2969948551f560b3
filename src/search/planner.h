// The SHOP2 decomposition search, in JSHOP2's choice order, on an explicit stack.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lang/model.h"
#include "logic/engine.h"
#include "logic/functions.h"
#include "search/compat.h"
#include "search/plan.h"
#include "search/task_network.h"
#include "state/reusable_state.h"
#include "state/state.h"

namespace chop::search {

// How the search walks the choice tree.
enum class SearchStrategy : uint8_t {
  DEPTH_FIRST,          // JSHOP2's order, one pass
  ITERATIVE_DEEPENING,  // depth-first passes under a depth bound that doubles until a plan is
                        // found or a pass is cut nowhere: complete where recursion is unbounded
};

struct SearchLimits {
  uint64_t max_plans = 1;            // 0: all plans
  double time_limit_seconds = 0.0;   // 0: none
  uint64_t node_limit = 0;           // 0: none
  uint64_t max_depth = 1'000'000;    // nested search decisions; 0: none
  // The search stops (MEMORY_LIMIT) once the process's resident memory passes this;
  // 0: none. Read every few milliseconds (search/memory_use.h).
  uint64_t memory_limit_bytes = 0;
  // When a search ends without a plan after a rule that can lose plans cut nodes (the
  // task-repeat rule), and a time or node limit bounds a second search, search again
  // without that rule in what is left of the limits (search/completeness.h).
  bool research_if_incomplete = true;
  // Branch and bound for the cheapest plans: the search goes on past the first plan,
  // cuts every branch whose cost so far reaches the max_plans-th cheapest plan found,
  // and returns the max_plans cheapest distinct plans, cheapest first (max_plans 0:
  // every plan, sorted by cost). Operator costs must be non-negative.
  bool optimize_cost = false;
  bool keep_final_states = false;    // fill SearchResult::final_states
  // false: each plan (steps only, no tree) goes to Planner::on_plan and is not kept, so
  // enumerating every plan takes memory for one plan only. Not with optimize_cost.
  bool keep_plans = true;
  Compat compat = Compat::CHOP;      // JSHOP2: plan as JSHOP2 1.0.3 where chop differs
  // The additions for recursive domains (docs/search.md). Unset: chosen by the model's
  // source language (resolve_search_defaults): all off for JSHOP2 input, so that its plans
  // and their order are JSHOP2's; for HDDL input the combination that solves the most.
  // Prune a node whose state and remaining task network repeat a node on its own path.
  std::optional<bool> loop_detection{};
  // With loop_detection, when one plan is asked for (max_plans 1, no optimize_cost): prune
  // a node that repeats any node seen before, on its path or not (graph search). Whether
  // a plan lies below a node depends on the node alone, so the first plan is still found
  // if one exists, and no subtree is searched twice; memory grows by a key a node.
  std::optional<bool> prune_visited{};
  // With loop_detection: a compound task met, in the same state, inside the decomposition
  // of the same task (still under way) is not decomposed again: left recursion such as
  // (goto ?r) -> (goto ?neighbour) (!move ?neighbour ?r) then ends, though no node repeats.
  // HyperTensioN's rule; not complete in general (a plan may need the inner decomposition
  // followed by what the outer one left), so off unless asked for.
  std::optional<bool> prune_task_repeats{};
  // Skip, without trying them, operators and method branches that can never complete: a
  // precondition atom of a predicate no operator or axiom adds and the initial state
  // lacks, or a subtask with no completable method or operator (computed per problem).
  std::optional<bool> prune_unreachable{};
  std::optional<SearchStrategy> strategy{};
  uint64_t initial_depth_bound = 64;  // ITERATIVE_DEEPENING: the first pass's depth bound
};

// The limits with every unset search addition filled in from the model's source language.
SearchLimits resolve_search_defaults(const SearchLimits& limits, const lang::Model& model);

enum class SearchStatus {
  COMPLETE,     // every alternative explored, or the plans asked for were found
  TIME_LIMIT,
  NODE_LIMIT,
  DEPTH_LIMIT,  // some branch was cut at the depth limit and fewer plans than asked were found
  // Every alternative left was explored and no plan found, but a rule that can lose
  // plans cut some (SearchStats::task_repeats_pruned, scope_limited): not a proof that
  // no plan exists.
  INCOMPLETE,
  MEMORY_LIMIT,  // the process's resident memory passed SearchLimits::memory_limit_bytes
};

struct SearchStats {
  uint64_t nodes = 0;        // search decisions taken (task chosen and method or operator tried)
  uint64_t backtracks = 0;
  uint64_t satisfier_checks = 0;
  uint64_t max_depth = 0;
  uint64_t goal_rejections = 0;     // task networks finished in a state that fails the problem's :goal
  uint64_t pruned = 0;              // optimize_cost: branches cut by the cost bound
  uint64_t bound_improvements = 0;  // optimize_cost: plans that entered the kept set
  uint64_t loops_pruned = 0;        // loop_detection: nodes that repeated one on their path (or seen before)
  uint64_t unreachable_pruned = 0;  // prune_unreachable: operators and branches skipped
  uint64_t iterations = 0;          // depth-first passes (ITERATIVE_DEEPENING: one per bound)
  // Of loops_pruned, the decompositions cut by the task-repeat rule (prune_task_repeats),
  // which can lose plans.
  uint64_t task_repeats_pruned = 0;
  // HDDL, partially ordered networks: decisions limited to the subtasks of the task just
  // decomposed while tasks outside it may have been ready (SHOP2's order). HDDL lets
  // other tasks come between a decomposition and its first action, so this can lose
  // plans.
  uint64_t scope_limited = 0;
  uint64_t researches = 0;          // searches run again without the task-repeat rule
  double seconds = 0.0;
};

struct SearchResult {
  SearchStatus status = SearchStatus::COMPLETE;
  std::vector<Plan> plans;
  SearchStats stats;
  uint64_t plans_found = 0;  // counts streamed plans too (keep_plans = false)
  // optimize_cost: the plans are proven the cheapest (the search ran to the end, and no
  // branch was cut at the depth limit).
  bool optimal = false;
  // keep_final_states: the state each plan leaves, parallel to `plans`.
  std::vector<std::vector<lang::TermId>> final_states;
};

// Raised for errors met while planning: a call that cannot be evaluated, an effect
// that is not an atom, a cost that is not a number.
class PlanningError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
  // At a place in the domain (a user function that failed): what() is
  // "file:line:col: message, in ..." on one line; diagnostic() has the parts.
  PlanningError(const std::string& message, diag::SourcePos pos, std::vector<std::string> context);
  const diag::Diagnostic& diagnostic() const { return diagnostic_; }

private:
  diag::Diagnostic diagnostic_;  // pos unknown for the plain errors
};

class Planner {
public:
  Planner(const lang::Model& model, const logic::FunctionTable& functions);

  // Solves every (state, task list) pair of the problem in turn; plans are listed in
  // that order. `max_plans` counts over each pair, like JSHOP2.
  SearchResult plan(const lang::Problem& problem, const SearchLimits& limits);
  // Solves one pair from an explicit state and task list (used by priorities and the executive).
  // `goal` (HDDL's :goal, with `goal_vars` variables), when given, must hold in the
  // state a plan leaves; a plan whose final state fails it is not a plan, and the
  // search goes on.
  // The planner keeps the state of its last plan_part() call and brings it to the next
  // call's atoms by what differs (state/reusable_state.h): the executive and the
  // priority orders plan many times from states a few atoms apart. Same plans as a
  // state built afresh. A call made while another is under way (from on_plan) builds
  // its own state; plan() never keeps one.
  SearchResult plan_part(const std::vector<lang::TermId>& atoms, const lang::TaskTree& tasks, const SearchLimits& limits, uint32_t part = 0,
                         const lang::Expr* goal = nullptr, uint32_t goal_vars = 0);
  // Off: every plan_part() builds its state from its atoms (to compare, and for tests).
  void reuse_state(bool on) { reuse_state_ = on; }

  // Called for each plan as it is found; returning false stops the search.
  std::function<bool(const Plan&)> on_plan;

private:
  SearchResult plan_part_on(const std::vector<lang::TermId>& atoms, const lang::TaskTree& tasks, const SearchLimits& limits, uint32_t part,
                            const lang::Expr* goal, uint32_t goal_vars, state::ReusableState* kept);

  // The kept state, made at the first call; a copy of the planner starts without one.
  class KeptState {
  public:
    KeptState() = default;
    KeptState(const KeptState&) {}
    KeptState& operator=(const KeptState&) { return *this; }
    state::ReusableState& get(const lang::TermStore& terms) {
      if (!state_) state_ = std::make_unique<state::ReusableState>(terms);
      return *state_;
    }

  private:
    std::unique_ptr<state::ReusableState> state_;
  };

  const lang::Model& model_;
  const logic::FunctionTable& functions_;
  bool reuse_state_ = true;
  KeptState kept_;
};

}  // namespace chop::search
