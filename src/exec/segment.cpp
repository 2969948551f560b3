#include "exec/segment.h"

namespace chop::exec {

using lang::TermId;

lang::TaskTree atom_tree(const lang::TermStore& ts, TermId task, bool immediate) {
  lang::TaskTree t;
  t.is_atom = true;
  t.immediate = immediate;
  t.task = task;
  t.name = ts.symbol_of(ts.head(task));
  t.arity = static_cast<uint32_t>(ts.elements(task).size() - 1);
  return t;
}

lang::TaskTree list_tree(bool ordered) {
  lang::TaskTree t;
  t.is_atom = false;
  t.ordered = ordered;
  return t;
}

lang::TaskTree work_tree(const lang::TermStore& ts, const std::vector<TermId>& work) {
  lang::TaskTree t = list_tree(true);
  for (TermId w : work) t.children.push_back(atom_tree(ts, w, false));
  return t;
}

std::vector<TermId> remaining_work(const Segment& s, std::size_t index, uint32_t executed) {
  const auto& nodes = s.plan.tree.nodes;
  // Children are created after their parents, so one backward pass classifies every subtree.
  std::vector<uint8_t> flags(nodes.size(), 0);  // 1: has a step done, 2: has a step not done
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const search::TreeNode& n = nodes[i];
    if (n.primitive && n.step != UINT32_MAX) flags[i] = n.step < executed ? 1 : 2;
    for (uint32_t c : n.children) flags[i] |= flags[c];
  }
  // Walk the unfinished part: in a list of siblings, a subtree without steps that comes
  // before a sibling with steps done was done too (a `goto` that found the robot there).
  std::vector<TermId> out;
  auto walk = [&](auto&& self, const std::vector<uint32_t>& list) -> void {
    std::size_t last_done = 0;
    for (std::size_t k = 0; k < list.size(); ++k)
      if (flags[list[k]] & 1) last_done = k + 1;
    for (std::size_t k = 0; k < list.size(); ++k) {
      uint32_t i = list[k];
      if (flags[i] == 1 || (flags[i] == 0 && k < last_done)) continue;
      if (flags[i] == 3) self(self, nodes[i].children);
      else out.push_back(nodes[i].task);
    }
  };
  walk(walk, s.roots[index]);
  return out;
}

}  // namespace chop::exec
