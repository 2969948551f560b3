// An independent plan validator: replays a plan's actions from an initial state with
// the satisfier engine and the state alone, never with the planner's search. Each
// action must match an operator head, some satisfier of that operator's precondition
// must hold in the current state, no protected atom may be deleted, and the effects
// are applied as JSHOP2 applies them. When a precondition has several satisfiers that
// lead to different states, the replay backtracks over them, so a plan is valid when
// any choice of satisfiers replays it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lang/model.h"
#include "logic/functions.h"
#include "search/compat.h"

namespace chop::search {

// A plan as a list of ground actions, with the cost its listing claims (if any).
struct PlanListing {
  std::vector<lang::TermId> actions;  // (!name args...); VAR terms match anything
  std::optional<double> cost;
};

enum class StepProblem : uint8_t {
  NONE,
  NOT_AN_ACTION,   // not a list (!name args...)
  NO_OPERATOR,     // no operator of that name
  NO_HEAD_MATCH,   // operators of that name exist, but none has a matching head
  PRECONDITION,    // a head matched, but no satisfier of its precondition holds
  PROTECTED,       // every satisfier's effects would delete a protected atom
  BAD_EFFECT,      // an effect could not be evaluated or is not a ground atom
  COST,            // every step replays, but the listed cost differs from the sum
  GOAL,            // every step replays, but the final state fails the problem's :goal (HDDL)
};

struct ValidationResult {
  bool valid = false;
  uint32_t part = 0;        // the (state, task list) pair it replays from, or was checked against
  uint32_t step = 0;        // invalid: 0-based index of the first step that cannot be replayed
  StepProblem problem = StepProblem::NONE;
  double cost = 0.0;        // valid: the summed cost of the steps
  std::string message;      // invalid: "step 7 (!vacuum kitchen): precondition does not hold"
};

// One action replayed from a state: whether it applies there, and what its deletions
// removed and its additions added (each atom that changed, in order).
struct ActionReplay {
  bool applies = false;
  std::string message;  // does not apply: why
  std::vector<lang::TermId> deleted, added;
};

class Validator {
public:
  // compat JSHOP2: forall effects are applied as JSHOP2 1.0.3 applies them (the plans
  // of a search under the same compat replay).
  Validator(const lang::Model& model, const logic::FunctionTable& functions, Compat compat = Compat::CHOP);

  // Valid when the plan replays from the initial state of some pair of the problem
  // (the first that works); otherwise reports the pair on which it got furthest.
  ValidationResult validate(const lang::Problem& problem, const PlanListing& plan) const;
  // Replays from an explicit initial state.
  // `goal`, when given, must hold in the final state.
  ValidationResult validate_part(const std::vector<lang::TermId>& atoms, const PlanListing& plan, uint32_t part = 0, const lang::Expr* goal = nullptr,
                                 uint32_t goal_vars = 0) const;

  // `action` replayed from `atoms` (a concurrent run's checker applies the deletions and
  // the additions at different times).
  ActionReplay replay_action(const std::vector<lang::TermId>& atoms, lang::TermId action) const;

private:
  const lang::Model& model_;
  const logic::FunctionTable& functions_;
  Compat compat_;
};

// Short text of a problem kind, as used in messages ("precondition does not hold").
const char* step_problem_text(StepProblem p);

}  // namespace chop::search
