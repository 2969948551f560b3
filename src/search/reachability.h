// What can never complete, from the domain and one initial state, for
// SearchLimits::prune_unreachable: an operator whose precondition names a predicate no
// atom can ever have, a method branch whose precondition never holds, or whose subtasks
// include a task that can never complete (a recursion without a base case). Computed once
// per problem part, before the search; a search that prunes by it stays complete (a pruned
// node could never have completed).
#pragma once

#include <cstdint>
#include <vector>

#include "lang/model.h"

namespace chop::search {

enum BranchFate : uint8_t { LIVE = 0, PRECONDITION_NEVER_HOLDS = 1, SUBTASK_NEVER_COMPLETES = 2 };

struct Reachability {
  std::vector<char> operator_dead;               // per operator: its precondition never holds
  std::vector<std::vector<uint8_t>> branch_fate;  // per method, per branch
};

Reachability analyse_reachability(const lang::Domain& domain, const lang::TermStore& terms, const std::vector<lang::TermId>& atoms);

}  // namespace chop::search
