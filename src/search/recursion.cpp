#include "search/recursion.h"

#include <algorithm>
#include <set>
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

namespace {

// The recursive calls, as HyperTensioN's dejavu finds them: walking the method graph
// from the root tasks along every path, a subtask whose task is already on the path
// closes a cycle there. At most `budget` steps of the walk (the paths of a large domain
// can be many); what is found by then is kept.
class CallFinder {
public:
  CallFinder(const lang::Domain& d) : d_(d) {}
  std::set<std::pair<uint32_t, uint32_t>> run(const std::vector<lang::SymbolId>& roots) {
    for (lang::SymbolId r : roots) {
      std::vector<lang::SymbolId> path;
      visit(r, path);
    }
    return calls_;
  }

private:
  void visit(lang::SymbolId task, std::vector<lang::SymbolId>& path) {
    auto it = d_.methods_by_name.find(task);
    if (it == d_.methods_by_name.end() || budget_ == 0) return;
    --budget_;
    path.push_back(task);
    for (uint32_t mi : it->second)
      for (const auto& b : d_.methods[mi].branches)
        for (uint32_t k = 0; k < b.tasks.children.size(); ++k) {
          const lang::TaskTree& t = b.tasks.children[k];
          if (!t.is_atom) continue;
          if (std::find(path.begin(), path.end(), t.name) != path.end()) calls_.emplace(mi, k);
          else visit(t.name, path);
        }
    path.pop_back();
  }
  const lang::Domain& d_;
  std::set<std::pair<uint32_t, uint32_t>> calls_;  // (method, subtask)
  uint64_t budget_ = 1'000'000;
};

}  // namespace

std::vector<RecursiveCall> find_recursive_calls(const lang::Domain& d, const lang::TermStore& terms, const std::vector<lang::SymbolId>& roots) {
  // A method's first recursive call is marked.
  std::unordered_map<uint32_t, uint32_t> first_call;
  for (auto [mi, k] : CallFinder(d).run(roots))
    if (!first_call.count(mi)) first_call[mi] = k;
  std::vector<RecursiveCall> out(d.methods.size());
  for (uint32_t mi = 0; mi < d.methods.size(); ++mi) {
    const lang::Method& m = d.methods[mi];
    if (m.branches.size() != 1) continue;
    const lang::TaskTree& list = m.branches.front().tasks;
    auto call_at = first_call.find(mi);
    if (call_at == first_call.end()) continue;
    std::vector<uint32_t> vars;
    for (uint32_t k = 0; k < list.children.size(); ++k) {
      const lang::TaskTree& t = list.children[k];
      if (!t.is_atom) break;
      term_vars(terms, t.task, vars);
      if (k != call_at->second) continue;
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
