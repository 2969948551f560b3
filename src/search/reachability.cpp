// The static reachability analysis (search/reachability.h).
#include "search/reachability.h"

#include <algorithm>
#include <unordered_set>

namespace chop::search {

using lang::TermId;
using lang::TermKind;
using lang::TermStore;

namespace {

// Whether `e` can never hold when only the predicates in `possible` can have atoms. Only
// positive atoms under conjunctions and disjunctions are judged; anything else may hold.
bool never_holds(const lang::Expr& e, const std::vector<char>& possible) {
  using lang::ExprKind;
  switch (e.kind) {
    case ExprKind::ATOM: return e.pred >= possible.size() || !possible[e.pred];
    case ExprKind::AND:
      return std::any_of(e.children.begin(), e.children.end(), [&](const lang::Expr& c) { return never_holds(c, possible); });
    case ExprKind::OR:
      return !e.children.empty() && std::all_of(e.children.begin(), e.children.end(), [&](const lang::Expr& c) { return never_holds(c, possible); });
    default: return false;
  }
}

void mark_added(const lang::EffectList& list, const TermStore& terms, std::vector<char>& possible, bool& anything) {
  if (list.is_var) {
    anything = true;  // a variable bound at run time to a list of atoms: any predicate
    return;
  }
  auto mark_atom = [&](TermId atom) {
    if (terms.kind(atom) != TermKind::CONS || terms.kind(terms.head(atom)) != TermKind::SYMBOL) {
      anything = true;
      return;
    }
    lang::SymbolId p = lang::atom_pred(terms, atom);
    if (p >= possible.size()) possible.resize(p + 1, 0);
    possible[p] = 1;
  };
  for (const auto& e : list.items) {
    if (e.kind == lang::Effect::Kind::VAR) anything = true;
    else if (e.kind == lang::Effect::Kind::ATOM) mark_atom(e.atom);
    else if (e.kind == lang::Effect::Kind::FORALL)
      for (const auto& inner : e.effects)
        if (inner.kind == lang::Effect::Kind::ATOM) mark_atom(inner.atom);
  }
}

void task_names(const lang::TaskTree& t, std::vector<lang::SymbolId>& out) {
  if (t.is_atom) out.push_back(t.name);
  for (const auto& c : t.children) task_names(c, out);
}

}  // namespace

Reachability analyse_reachability(const lang::Domain& domain, const TermStore& terms, const std::vector<TermId>& atoms) {
  // Predicates that can have atoms: the initial state's, those some operator adds, and
  // those axioms derive.
  std::vector<char> possible;
  bool anything = false;
  auto mark = [&](lang::SymbolId p) {
    if (p >= possible.size()) possible.resize(p + 1, 0);
    possible[p] = 1;
  };
  for (TermId a : atoms) mark(lang::atom_pred(terms, a));
  for (const auto& op : domain.operators) mark_added(op.add, terms, possible, anything);
  for (const auto& ax : domain.axioms) mark(ax.pred);
  Reachability r;
  r.operator_dead.assign(domain.operators.size(), 0);
  r.branch_fate.resize(domain.methods.size());
  for (std::size_t m = 0; m < domain.methods.size(); ++m) r.branch_fate[m].assign(domain.methods[m].branches.size(), LIVE);
  if (anything) return r;
  for (std::size_t i = 0; i < domain.operators.size(); ++i) r.operator_dead[i] = never_holds(domain.operators[i].pre.expr, possible);
  // Completable task names, the least fixpoint: a primitive name with a live operator, a
  // compound name with a branch whose precondition may hold and whose subtasks are all
  // completable. A method that only recurses, with no base case, never becomes so.
  std::vector<std::vector<std::vector<lang::SymbolId>>> subtasks(domain.methods.size());
  for (std::size_t m = 0; m < domain.methods.size(); ++m) {
    const auto& method = domain.methods[m];
    subtasks[m].resize(method.branches.size());
    for (std::size_t b = 0; b < method.branches.size(); ++b) {
      task_names(method.branches[b].tasks, subtasks[m][b]);
      if (never_holds(method.branches[b].pre.expr, possible)) r.branch_fate[m][b] = PRECONDITION_NEVER_HOLDS;
    }
  }
  std::unordered_set<lang::SymbolId> completable;
  for (std::size_t i = 0; i < domain.operators.size(); ++i)
    if (!r.operator_dead[i]) completable.insert(domain.operators[i].name);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t m = 0; m < domain.methods.size(); ++m) {
      if (completable.count(domain.methods[m].name)) continue;
      for (std::size_t b = 0; b < subtasks[m].size(); ++b) {
        if (r.branch_fate[m][b] == PRECONDITION_NEVER_HOLDS) continue;
        const auto& names = subtasks[m][b];
        if (std::all_of(names.begin(), names.end(), [&](lang::SymbolId n) { return completable.count(n) > 0; })) {
          completable.insert(domain.methods[m].name);
          changed = true;
          break;
        }
      }
    }
  }
  for (std::size_t m = 0; m < domain.methods.size(); ++m)
    for (std::size_t b = 0; b < subtasks[m].size(); ++b) {
      if (r.branch_fate[m][b] != LIVE) continue;
      const auto& names = subtasks[m][b];
      if (!std::all_of(names.begin(), names.end(), [&](lang::SymbolId n) { return completable.count(n) > 0; })) r.branch_fate[m][b] = SUBTASK_NEVER_COMPLETES;
    }
  return r;
}

}  // namespace chop::search
