// Conditions an HDDL method can check before its subtasks run: literals of the
// preconditions below it that must hold, in the state the method is applied in, for
// any decomposition of its subtasks to succeed. Added to the method's precondition,
// they bind from the state parameters that only the subtasks name, and cut a
// decomposition as soon as one of them fails instead of deep below (the role of
// HyperTensioN's pullup extension; the analysis here is chop's own).
//
// The entry conditions of a task: an action's are the literals of its precondition;
// a compound task's, those every one of its methods needs that name only the task's
// parameters. A method needs its own precondition, and the entry conditions of each
// subtask on predicates that nothing before that subtask can change. Which subtasks
// run "before" depends on where the method is applied:
//
// - in order (every task list above it ordered, up to the problem's): its subtasks run
//   one after another, nothing else between them; a subtask's conditions on predicates
//   its earlier siblings never change hold when the method starts exactly when they
//   hold at the subtask;
// - anywhere (some list above is not ordered): after the first action, other tasks may
//   come between its subtasks, so only conditions on predicates no action changes, and
//   the first subtask's (the search goes straight from a decomposition to its first
//   subtask, down to an action).
//
// Both are computed as greatest fixpoints over the tasks: every finite decomposition
// satisfies them (by induction on its height), and a task no decomposition completes
// gets none.
#pragma once

#include <vector>

#include "lang/model.h"

namespace chop::lang {

struct PulledConditions {
  std::vector<Expr> anywhere;  // sound wherever the method is applied
  std::vector<Expr> in_order;  // sound when every task list above it is ordered
};

// For each method of `domain` (by index), the literals to add to its precondition,
// given `own[m]`, the conjuncts of method m's own precondition (its precondition and
// constraints as written). Literals already among them are left out; positive ones
// come first, so that they bind variables before a negative one reads them.
std::vector<PulledConditions> pull_up_conditions(const Domain& domain, TermStore& terms, const std::vector<std::vector<Expr>>& own);

// The conjuncts of a precondition in an order that is cheap to evaluate, the variables
// `bound` bound before it: each conjunct whose variables are all bound as soon as they
// are (a test, which cuts early), else the atom that leaves the fewest variables
// unbound (a join on what is bound already), ties in the given order. A conjunction's
// order changes no satisfier, only the order they come in.
std::vector<Expr> cheapest_order(std::vector<Expr> conjuncts, std::vector<uint32_t> bound, const TermStore& terms);

}  // namespace chop::lang
