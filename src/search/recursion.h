// The recursive calls of an HDDL domain's methods, for the repeat rule of loop
// detection (--loop-detection tasks): while the recursive subtask of a method applied
// with some values is being decomposed, the same method with the same values on the
// variables of its subtasks up to that call is not applied again inside it, whatever
// the state. Paths that come back to where they were (Entertainment's cables through a
// multi-socket and back, Transport's roads round a cycle) end there, as in
// HyperTensioN's "dejavu" extension, which adds invisible marking actions around each
// such call; chop keeps the marks beside the search instead. It can lose plans (one
// that must take the same step again once the state has changed), so a search it cut
// that ends without a plan is no proof (search/completeness.h).
#pragma once

#include <cstdint>
#include <vector>

#include "lang/model.h"

namespace chop::search {

struct RecursiveCall {
  uint32_t subtask = UINT32_MAX;  // index of the recursive subtask in the method's list; UINT32_MAX: none
  std::vector<uint32_t> vars;     // the method's variables the mark is made of, in order of appearance
  // Also remembered once tried, across backtracking, until some recursive call of the
  // search completes: a call tried since then is not tried again. HyperTensioN's
  // compiled domains do this for the last method of a task among those whose marks
  // name the same variables (its "visit"; the earlier ones only "mark"). A left
  // recursion, which descends without acting, then tries each intermediate step once
  // instead of in every order.
  bool remembered = false;
};

// For each method (by index): its first recursive call, found as HyperTensioN's dejavu
// finds them (walking the method graph from the problem's root tasks along every path,
// a subtask whose task is already on the path), the variables of the subtasks up to
// it, and which of them are remembered. A method is left unmarked (as HyperTensioN
// leaves it) when the mark would say
// no more than the recursive task's own arguments: its call is not the method's own
// task among several subtasks, it has free variables, and the call's arguments are
// exactly the variables of the subtasks up to it.
std::vector<RecursiveCall> find_recursive_calls(const lang::Domain& domain, const lang::TermStore& terms, const std::vector<lang::SymbolId>& roots);

}  // namespace chop::search
