#include "io/plan_report.h"

#include <algorithm>
#include <cmath>

#include "lang/printer.h"

namespace chop::io::detail {

std::string task_text(const PlanReport& r, const search::Plan& p, const search::TreeNode& n) {
  if (n.primitive && n.step < p.steps.size()) return lang::term_text(*r.model.terms, p.steps[n.step].action);
  return lang::term_text(*r.model.terms, n.task);
}

std::string method_name(const PlanReport& r, const search::TreeNode& n) {
  if (n.primitive || n.method >= r.model.domain.methods.size()) return {};
  return r.model.name(r.model.domain.methods[n.method].name);
}

std::string branch_label(const PlanReport& r, const search::TreeNode& n) {
  if (n.primitive || n.method >= r.model.domain.methods.size()) return {};
  const auto& m = r.model.domain.methods[n.method];
  if (n.branch >= m.branches.size() || m.branches[n.branch].label == lang::kNoLabel) return {};
  return r.model.name(m.branches[n.branch].label);
}

std::string branch_name(const PlanReport& r, const search::TreeNode& n) {
  if (n.primitive || n.method >= r.model.domain.methods.size()) return {};
  std::string label = branch_label(r, n);
  return label.empty() ? "branch " + std::to_string(n.branch + 1) : label;
}

std::size_t task_count(const search::Plan& p) {
  return static_cast<std::size_t>(std::count_if(p.tree.nodes.begin(), p.tree.nodes.end(), [](const auto& n) { return !n.primitive; }));
}

std::vector<std::vector<uint32_t>> steps_below(const search::Plan& p) {
  const auto& nodes = p.tree.nodes;
  std::vector<uint32_t> parent(nodes.size(), UINT32_MAX);
  for (uint32_t i = 0; i < nodes.size(); ++i)
    for (uint32_t c : nodes[i].children)
      if (c < nodes.size()) parent[c] = i;
  std::vector<std::vector<uint32_t>> below(nodes.size());
  for (uint32_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].primitive || nodes[i].step == UINT32_MAX) continue;
    for (uint32_t a = i, hops = 0; a != UINT32_MAX && hops <= nodes.size(); a = parent[a], ++hops) below[a].push_back(nodes[i].step + 1);
  }
  for (auto& b : below) std::sort(b.begin(), b.end());
  return below;
}

const char* status_name(search::SearchStatus s) {
  switch (s) {
    case search::SearchStatus::COMPLETE: return "complete";
    case search::SearchStatus::TIME_LIMIT: return "time_limit";
    case search::SearchStatus::NODE_LIMIT: return "node_limit";
    case search::SearchStatus::DEPTH_LIMIT: return "depth_limit";
    case search::SearchStatus::INCOMPLETE: return "incomplete";
    case search::SearchStatus::MEMORY_LIMIT: return "memory_limit";
  }
  return "complete";
}

std::string cost_text(double c) {
  std::string s = lang::format_number(c);
  if (s.size() > 2 && s.ends_with(".0")) s.resize(s.size() - 2);
  return s;
}

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace chop::io::detail
