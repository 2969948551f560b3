#include "io/tree_writer.h"

#include "lang/printer.h"

namespace chop::io {

namespace {

void append_node(std::string& out, const PlanReport& r, const search::Plan& p, uint32_t id, const std::string& indent, bool last,
                 bool top) {
  const search::TreeNode& n = p.tree.nodes[id];
  std::string child_indent = indent;
  if (!top) {
    out += indent;
    out += last ? "└─ " : "├─ ";
    child_indent += last ? "   " : "│  ";
  }
  if (n.primitive) {
    if (n.step < p.steps.size()) {
      out += std::to_string(n.step + 1) + ". " + detail::task_text(r, p, n) + "  cost " + detail::cost_text(p.steps[n.step].cost);
    } else {
      out += detail::task_text(r, p, n);
    }
  } else {
    out += detail::task_text(r, p, n) + "  [" + detail::method_name(r, n) + " / " + detail::branch_name(r, n) + "]";
  }
  out += '\n';
  for (std::size_t i = 0; i < n.children.size(); ++i) append_node(out, r, p, n.children[i], child_indent, i + 1 == n.children.size(), false);
}

}  // namespace

std::string tree_text(const PlanReport& r) {
  const auto& plans = r.result.plans;
  std::string out;
  if (plans.empty()) return "No plan found.\n";
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const search::Plan& p = plans[k];
    if (k > 0) out += '\n';
    out += "Plan " + std::to_string(k + 1) + " of " + std::to_string(plans.size()) + ": cost " + detail::cost_text(p.cost) + ", " +
           std::to_string(p.steps.size()) + " actions, " + std::to_string(detail::task_count(p)) + " tasks\n";
    if (p.tree.roots.empty()) {
      // No tree recorded: the actions alone.
      for (std::size_t i = 0; i < p.steps.size(); ++i)
        out += std::to_string(i + 1) + ". " + lang::term_text(*r.model.terms, p.steps[i].action) + "  cost " +
               detail::cost_text(p.steps[i].cost) + "\n";
      continue;
    }
    for (uint32_t root : p.tree.roots) append_node(out, r, p, root, "", true, true);
  }
  return out;
}

}  // namespace chop::io
