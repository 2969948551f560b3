// Whether a search that found no plan proves that none exists, and, when it does not,
// a second search that can. Which search modes are complete is in docs/search.md.
#pragma once

#include <functional>

#include "search/planner.h"

namespace chop::search {

// A finished search (status COMPLETE) that found no plan is a proof that no plan exists
// unless a rule that can lose plans cut something: the task-repeat rule of loop
// detection, or, in a partially ordered HDDL network, SHOP2's order after a
// decomposition. (A branch cut at the depth limit is DEPTH_LIMIT already.)
bool proves_no_plan(const SearchResult& r);

// Runs `pass` under `limits`. If it ends without a plan after the task-repeat rule cut
// decompositions, and a time or node limit bounds another search, runs `pass` again
// without that rule in what is left of the limits; the statistics add up. A finished
// search without a plan that proves nothing ends INCOMPLETE.
SearchResult search_completing(const SearchLimits& limits, const std::function<SearchResult(const SearchLimits&)>& pass);

}  // namespace chop::search
