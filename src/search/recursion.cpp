#include "search/recursion.h"

#include <algorithm>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace chop::search {

namespace {

void term_vars(const lang::TermStore& terms, lang::TermId t, std::vector<uint32_t>& out) {
  switch (terms.kind(t)) {
    case lang::TermKind::VAR: out.push_back(terms.node(t).a); return;
    case lang::TermKind::CONS:
      term_vars(terms, terms.head(t), out);
      term_vars(terms, terms.tail(t), out);
      return;
    default: return;
  }
}

void sort_unique(std::vector<uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// The variables in order of first appearance.
std::vector<uint32_t> first_appearance(const std::vector<uint32_t>& v) {
  std::vector<uint32_t> out;
  for (uint32_t x : v)
    if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
  return out;
}

}  // namespace

std::vector<RecursiveCall> find_recursive_calls(const lang::Domain& d, const lang::TermStore& terms) {
  // The task names each compound task's methods can lead to (transitively).
  std::unordered_map<lang::SymbolId, std::unordered_set<lang::SymbolId>> reach;
  for (const auto& m : d.methods)
    for (const auto& b : m.branches)
      for (const auto& t : b.tasks.children)
        if (t.is_atom) reach[m.name].insert(t.name);
  for (bool grew = true; grew;) {
    grew = false;
    for (auto& [task, names] : reach) {
      std::vector<lang::SymbolId> more;
      for (lang::SymbolId n : names) {
        auto it = reach.find(n);
        if (it == reach.end()) continue;
        for (lang::SymbolId x : it->second)
          if (!names.count(x)) more.push_back(x);
      }
      for (lang::SymbolId x : more) grew |= names.insert(x).second;
    }
  }
  std::vector<RecursiveCall> out(d.methods.size());
  for (uint32_t mi = 0; mi < d.methods.size(); ++mi) {
    const lang::Method& m = d.methods[mi];
    if (m.branches.size() != 1) continue;
    const lang::TaskTree& list = m.branches.front().tasks;
    std::vector<uint32_t> vars;
    for (uint32_t k = 0; k < list.children.size(); ++k) {
      const lang::TaskTree& t = list.children[k];
      if (!t.is_atom) break;
      term_vars(terms, t.task, vars);
      auto r = reach.find(t.name);
      const bool recursive = t.name == m.name || (r != reach.end() && r->second.count(m.name));
      if (!recursive) continue;
      const std::vector<uint32_t> in_order = first_appearance(vars);
      sort_unique(vars);
      std::vector<uint32_t> head, call;
      term_vars(terms, m.head, head);
      term_vars(terms, t.task, call);
      sort_unique(head);
      sort_unique(call);
      const bool free_vars = std::any_of(vars.begin(), vars.end(), [&](uint32_t v) { return !std::binary_search(head.begin(), head.end(), v); }) ||
                             m.vars.count() > head.size();
      const bool marked = (t.name == m.name && list.children.size() > 1) || !free_vars || call.empty() || call != vars;
      if (marked) out[mi] = RecursiveCall{k, in_order, false};
      break;
    }
  }
  // Of the marked methods of a task whose marks name the same variables (by name, in
  // order), the last is remembered.
  auto names = [&](uint32_t mi) {
    std::vector<std::string> n;
    for (uint32_t v : out[mi].vars) n.push_back(d.methods[mi].vars.names[v]);
    return n;
  };
  for (const auto& [task, methods] : d.methods_by_name)
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const uint32_t mi = methods[i];
      if (out[mi].subtask == UINT32_MAX) continue;
      bool later = false;
      for (std::size_t j = i + 1; j < methods.size() && !later; ++j)
        later = out[methods[j]].subtask != UINT32_MAX && names(methods[j]) == names(mi);
      out[mi].remembered = !later;
    }
  return out;
}

}  // namespace chop::search
