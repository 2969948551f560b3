// A segment: a plan for one or more requests, executed front to back, with which request
// each step serves and how far it has run. An executive's current plan is a list of them
// (the one-robot executive's agenda; each robot's queue in a fleet).
#pragma once

#include <cstdint>
#include <vector>

#include "lang/model.h"
#include "search/plan.h"

namespace chop::exec {

struct Segment {
  search::Plan plan;
  std::vector<uint32_t> step_request;   // request of each step
  std::vector<uint32_t> requests;       // requests it serves, in task-list order
  std::vector<std::vector<uint32_t>> roots;  // for each of `requests`, its tree roots
  std::vector<int> last_step;           // for each of `requests`, its last step (-1: none)
  uint32_t executed = 0;                // steps done
};

// What the request at `index` of `s.requests` has not done yet, as task terms in order: the
// subtrees of its decomposition with no step among the first `executed` (a subtree without
// steps that comes before a sibling with steps done counts as done: a `goto` that found the
// robot already there).
std::vector<lang::TermId> remaining_work(const Segment& s, std::size_t index, uint32_t executed);

// Task trees the planner takes: one task atom, and an ordered or unordered list.
lang::TaskTree atom_tree(const lang::TermStore& terms, lang::TermId task, bool immediate);
lang::TaskTree list_tree(bool ordered);
// The ordered list of `work`'s task atoms.
lang::TaskTree work_tree(const lang::TermStore& terms, const std::vector<lang::TermId>& work);

}  // namespace chop::exec
