// What the plan writers show: the plans a search found, with the model that names
// their tasks and methods, the search statistics and, when given, a schedule.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lang/model.h"
#include "priority/schedule.h"
#include "search/planner.h"

namespace chop::io {

struct PlanReport {
  const lang::Model& model;
  const search::SearchResult& result;
  std::string problem;                           // the problem's name
  const priority::Schedule* schedule = nullptr;  // of the first plan; null when none was asked for
};

// Helpers the writers share, so every format names things the same way.
namespace detail {

// "(send_water person1)", "(!move dock kitchen)". A primitive node shows its plan step's
// action, whose variables are bound; a compound node the task as it was decomposed.
std::string task_text(const PlanReport& r, const search::Plan& p, const search::TreeNode& n);
// The method's task name; empty for a primitive node.
std::string method_name(const PlanReport& r, const search::TreeNode& n);
// The branch label, or "branch N" (1-based) when the branch is unnamed; empty for a primitive node.
std::string branch_name(const PlanReport& r, const search::TreeNode& n);
// The branch label, or empty when the branch is unnamed.
std::string branch_label(const PlanReport& r, const search::TreeNode& n);
// Text made safe inside HTML elements and attribute values (< > & ").
std::string html_escape(const std::string& s);
// Compound task nodes of the tree (requested and intermediate tasks).
std::size_t task_count(const search::Plan& p);
// Step numbers (1-based, ascending) of the actions below each node, itself included.
std::vector<std::vector<uint32_t>> steps_below(const search::Plan& p);
// "complete", "time_limit", "node_limit", "depth_limit".
const char* status_name(search::SearchStatus s);
// A cost as JSHOP2 prints numbers, without a trailing ".0" for integers: "7", "2.5".
std::string cost_text(double c);

}  // namespace detail
}  // namespace chop::io
