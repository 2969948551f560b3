#include "io/dot_writer.h"

#include <fmt/format.h>

namespace chop::io {

namespace {

// A DOT double-quoted string; "\n" in `s` becomes a centred line break.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  out += '"';
  return out;
}

std::string node_id(std::size_t plan, uint32_t node) { return fmt::format("p{}_n{}", plan + 1, node); }

}  // namespace

std::string dot_text(const PlanReport& r) {
  const auto& plans = r.result.plans;
  std::string out = "digraph plan {\n";
  out += "  graph [rankdir=TB, ordering=out, fontname=\"Helvetica\", nodesep=0.25, ranksep=0.45];\n";
  out += "  node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\", fontsize=11, color=\"#555555\"];\n";
  out += "  edge [color=\"#666666\", arrowsize=0.6];\n";
  if (plans.empty()) {
    out += "  none [label=\"no plan found\", fillcolor=\"#eeeeee\"];\n}\n";
    return out;
  }
  const bool clusters = plans.size() > 1;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const search::Plan& p = plans[k];
    std::string ind = clusters ? "    " : "  ";
    std::string plan_label = "Plan " + std::to_string(k + 1) + "\ncost " + detail::cost_text(p.cost) + ", " + std::to_string(p.steps.size()) +
                             " actions, " + std::to_string(detail::task_count(p)) + " tasks";
    if (clusters) {
      out += "  subgraph cluster_p" + std::to_string(k + 1) + " {\n";
      out += ind + "label=" + quoted("Plan " + std::to_string(k + 1)) + "; style=\"rounded\"; color=\"#999999\";\n";
    }
    std::string root = fmt::format("p{}", k + 1);
    out += ind + root + " [label=" + quoted(plan_label) + ", shape=box, style=\"filled\", fillcolor=\"#dddddd\"];\n";
    for (uint32_t i = 0; i < p.tree.nodes.size(); ++i) {
      const search::TreeNode& n = p.tree.nodes[i];
      std::string label;
      if (n.primitive) {
        label = n.step < p.steps.size() ? std::to_string(n.step + 1) + ". " + detail::task_text(r, p, n) + "\ncost " +
                                               detail::cost_text(p.steps[n.step].cost)
                                         : detail::task_text(r, p, n);
        out += ind + node_id(k, i) + " [label=" + quoted(label) + ", fillcolor=\"#fff176\", color=\"#b59f00\"];\n";
      } else {
        label = detail::task_text(r, p, n) + "\n" + detail::method_name(r, n) + " / " + detail::branch_name(r, n);
        out += ind + node_id(k, i) + " [label=" + quoted(label) + ", fillcolor=\"#d1b3ff\", color=\"#6a3fb5\"];\n";
      }
    }
    for (uint32_t rt : p.tree.roots) out += ind + root + " -> " + node_id(k, rt) + ";\n";
    for (uint32_t i = 0; i < p.tree.nodes.size(); ++i)
      for (uint32_t c : p.tree.nodes[i].children) out += ind + node_id(k, i) + " -> " + node_id(k, c) + ";\n";
    if (clusters) out += "  }\n";
  }
  out += "}\n";
  return out;
}

}  // namespace chop::io
