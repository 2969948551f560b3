// Plans and their decomposition trees, as the search returns them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lang/terms.h"

namespace chop::search {

struct PlanStep {
  lang::TermId action = 0;  // the operator instance (!name args...)
  double cost = 0.0;
};

// One node of a decomposition tree: a requested or intermediate compound task with
// the method (and branch) that decomposed it, or a primitive task with its step.
struct TreeNode {
  lang::TermId task = 0;
  bool primitive = false;
  uint32_t method = UINT32_MAX;  // index into Domain::methods
  uint32_t branch = UINT32_MAX;  // index into Method::branches
  uint32_t step = UINT32_MAX;    // primitive: index into Plan::steps
  std::vector<uint32_t> children;
};

struct PlanTree {
  std::vector<TreeNode> nodes;
  std::vector<uint32_t> roots;  // the requested tasks, in the order of the problem's task list
};

struct Plan {
  std::vector<PlanStep> steps;
  double cost = 0.0;
  PlanTree tree;
  uint32_t part = 0;  // which (state, task list) pair of the problem it solves
};

}  // namespace chop::search
