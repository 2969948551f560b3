#include "lang/hddl_pullup.h"

#include <algorithm>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace chop::lang {

namespace {

// A literal of a precondition: an atom (which may hold variables), positive or negated.
struct Literal {
  bool positive = true;
  TermId atom = 0;
  SymbolId pred = 0;
  bool operator<(const Literal& o) const { return positive != o.positive ? positive > o.positive : atom < o.atom; }
  bool operator==(const Literal& o) const { return positive == o.positive && atom == o.atom; }
};
// A task's entry conditions over its parameters (variable k stands for parameter k);
// unset: any condition at all (no decomposition of the task is known to complete).
using Entry = std::optional<std::vector<Literal>>;

std::optional<Literal> literal_of(const Expr& e) {
  if (e.kind == ExprKind::ATOM) return Literal{true, e.term, e.pred};
  if (e.kind == ExprKind::NOT && e.children.size() == 1 && e.children[0].kind == ExprKind::ATOM)
    return Literal{false, e.children[0].term, e.children[0].pred};
  return std::nullopt;
}

std::vector<Literal> literals_of(const Expr& e) {
  std::vector<Literal> out;
  if (e.kind == ExprKind::AND) {
    for (const auto& c : e.children)
      if (auto l = literal_of(c)) out.push_back(*l);
  } else if (auto l = literal_of(e)) {
    out.push_back(*l);
  }
  return out;
}

class Analysis {
public:
  Analysis(const Domain& d, TermStore& terms, const std::vector<std::vector<Expr>>& own) : d_(d), terms_(terms) {
    for (const auto& conjuncts : own) {
      std::vector<Literal> lits;
      for (const auto& c : conjuncts)
        if (auto l = literal_of(c)) lits.push_back(*l);
      own_.push_back(std::move(lits));
    }
    own_.resize(d.methods.size());
    find_changes();
    for (const auto& [name, ops] : d.operators_by_name) action_entries_[name] = action_entry(d.operators[ops.front()]);
  }

  std::vector<PulledConditions> run() {
    solve(false);
    solve(true);
    std::vector<PulledConditions> out(d_.methods.size());
    for (uint32_t m = 0; m < d_.methods.size(); ++m) {
      out[m].anywhere = pulled(m, need(m, false));
      out[m].in_order = pulled(m, need(m, true));
    }
    return out;
  }

private:
  // ---- what each task can change -------------------------------------------------------------
  void note_effects(const Effect& e, std::unordered_set<SymbolId>& out) const {
    if ((e.kind == Effect::Kind::ATOM || e.kind == Effect::Kind::PROTECTION) && terms_.kind(e.atom) == TermKind::CONS)
      out.insert(terms_.symbol_of(terms_.head(e.atom)));
    for (const auto& inner : e.effects) note_effects(inner, out);
  }
  void find_changes() {
    for (const auto& op : d_.operators) {
      auto& c = changes_[op.name];
      for (const EffectList* list : {&op.add, &op.del})
        for (const auto& e : list->items) note_effects(e, c);
      changed_anywhere_.insert(c.begin(), c.end());
    }
    // Compound tasks: what any of their decompositions' actions change (least fixpoint).
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto& m : d_.methods) {
        auto& c = changes_[m.name];
        for (const auto& b : m.branches)
          for (const auto& t : b.tasks.children) {
            if (!t.is_atom) continue;
            for (SymbolId p : changes_[t.name]) grew |= c.insert(p).second;
          }
      }
    }
  }

  // ---- substitution ----------------------------------------------------------------------------
  // `t` with variable k replaced by values[k]; false if it holds another variable.
  bool substitute(TermId t, const std::vector<TermId>& values, TermId& out) const {
    switch (terms_.kind(t)) {
      case TermKind::VAR: {
        const uint32_t k = terms_.node(t).a;
        if (k >= values.size() || values[k] == kUnmapped) return false;
        out = values[k];
        return true;
      }
      case TermKind::CONS: {
        TermId head = 0, tail = 0;
        if (!substitute(terms_.head(t), values, head) || !substitute(terms_.tail(t), values, tail)) return false;
        out = terms_.cons(head, tail);
        return true;
      }
      case TermKind::CALL: return false;
      default: out = t; return true;
    }
  }
  static constexpr TermId kUnmapped = UINT32_MAX;

  // An action's precondition literals, over its parameters.
  std::vector<Literal> action_entry(const Operator& op) const {
    const std::vector<TermId> head = terms_.elements(op.head);
    std::vector<TermId> to_param(op.vars.count(), kUnmapped);
    for (std::size_t k = 1; k < head.size(); ++k)
      if (terms_.kind(head[k]) == TermKind::VAR && to_param[terms_.node(head[k]).a] == kUnmapped)
        to_param[terms_.node(head[k]).a] = terms_.var(static_cast<uint32_t>(k - 1));
    std::vector<Literal> out;
    for (Literal l : literals_of(op.pre.expr))
      if (substitute(l.atom, to_param, l.atom)) out.push_back(l);
    return out;
  }

  const Entry& entry(SymbolId task, bool in_order) {
    auto a = action_entries_.find(task);
    if (a != action_entries_.end()) return a->second;
    return (in_order ? in_order_ : anywhere_)[task];  // unset when first asked: any condition
  }

  // The entry conditions of subtask `t` in method m's variables; unset: any.
  std::optional<std::vector<Literal>> subtask_entry(const TaskTree& t, bool in_order) {
    const Entry& e = entry(t.name, in_order);
    if (!e) return std::nullopt;
    const std::vector<TermId> items = terms_.elements(t.task);
    const std::vector<TermId> args(items.begin() + 1, items.end());
    std::vector<Literal> out;
    for (Literal l : *e)
      if (substitute(l.atom, args, l.atom)) out.push_back(l);
    return out;
  }

  // What method m needs when it is applied (in its own variables); unset: any.
  std::optional<std::vector<Literal>> need(uint32_t m, bool in_order) {
    const Method& method = d_.methods[m];
    std::vector<Literal> out = own_[m];
    std::set<Literal> seen(out.begin(), out.end());
    auto add = [&](const Literal& l) {
      if (seen.insert(l).second) out.push_back(l);
    };
    if (method.branches.size() != 1) return out;  // HDDL methods have one branch
    for (const auto& b : method.branches) {
      const TaskTree& list = b.tasks;
      const bool sequence = list.ordered || list.children.size() <= 1;
      for (const auto& t : list.children)
        if (!t.is_atom) return out;  // JSHOP2's nested lists: nothing is pulled up
      std::unordered_set<SymbolId> changed_before;
      for (std::size_t i = 0; i < list.children.size(); ++i) {
        const TaskTree& t = list.children[i];
        // In order, a subtask of a sequence reads what its earlier siblings left; of a
        // partial order, what any sibling may have left, its own decomposition perhaps
        // interleaved with theirs.
        const bool subtask_in_order = in_order && sequence;
        auto e = subtask_entry(t, subtask_in_order);
        if (!e) return std::nullopt;
        std::unordered_set<SymbolId> changed = changed_before;
        if (!sequence)
          for (std::size_t j = 0; j < list.children.size(); ++j)
            if (j != i) changed.insert(changes_[list.children[j].name].begin(), changes_[list.children[j].name].end());
        for (const Literal& l : *e) {
          const bool keep = in_order ? !changed.count(l.pred) : (!changed_anywhere_.count(l.pred) || (sequence && i == 0));
          if (keep) add(l);
        }
        changed_before.insert(changes_[t.name].begin(), changes_[t.name].end());
      }
    }
    return out;
  }

  // need(m) over the task's parameters: the literals that name no other variable.
  std::vector<Literal> lifted(uint32_t m, const std::vector<Literal>& needed) const {
    const Method& method = d_.methods[m];
    const std::vector<TermId> head = terms_.elements(method.head);
    std::vector<TermId> to_param(method.vars.count(), kUnmapped);
    for (std::size_t k = 1; k < head.size(); ++k)
      if (terms_.kind(head[k]) == TermKind::VAR && to_param[terms_.node(head[k]).a] == kUnmapped)
        to_param[terms_.node(head[k]).a] = terms_.var(static_cast<uint32_t>(k - 1));
    std::vector<Literal> out;
    for (Literal l : needed)
      if (substitute(l.atom, to_param, l.atom)) out.push_back(l);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Entries as the greatest fixpoint: each task's, the intersection over its methods.
  void solve(bool in_order) {
    auto& entries = in_order ? in_order_ : anywhere_;
    for (int round = 0; round < 1000; ++round) {
      bool changed = false;
      for (const auto& [task, methods] : d_.methods_by_name) {
        Entry now;
        for (uint32_t m : methods) {
          auto needed = need(m, in_order);
          if (!needed) continue;
          std::vector<Literal> l = lifted(m, *needed);
          if (!now) {
            now = std::move(l);
            continue;
          }
          std::vector<Literal> both;
          std::set_intersection(now->begin(), now->end(), l.begin(), l.end(), std::back_inserter(both));
          now = std::move(both);
        }
        Entry& old = entries[task];
        if (now != old) {
          old = std::move(now);
          changed = true;
        }
      }
      if (!changed) return;
    }
  }

  // The literals to add to method m's precondition: what it needs beyond its own.
  std::vector<Expr> pulled(uint32_t m, const std::optional<std::vector<Literal>>& needed) const {
    std::vector<Expr> out;
    if (!needed) return out;
    const std::set<Literal> own(own_[m].begin(), own_[m].end());
    const diag::SourcePos pos = d_.methods[m].pos;
    for (bool positive : {true, false})
      for (const Literal& l : *needed) {
        if (l.positive != positive || own.count(l)) continue;
        Expr atom;
        atom.kind = ExprKind::ATOM;
        atom.pos = pos;
        atom.pred = l.pred;
        atom.term = l.atom;
        if (positive) {
          out.push_back(std::move(atom));
          continue;
        }
        Expr negated;
        negated.kind = ExprKind::NOT;
        negated.pos = pos;
        negated.children.push_back(std::move(atom));
        out.push_back(std::move(negated));
      }
    return out;
  }

  const Domain& d_;
  TermStore& terms_;
  std::vector<std::vector<Literal>> own_;
  std::unordered_map<SymbolId, std::unordered_set<SymbolId>> changes_;
  std::unordered_set<SymbolId> changed_anywhere_;  // predicates some action changes
  std::unordered_map<SymbolId, Entry> action_entries_, anywhere_, in_order_;
};

void term_vars(const TermStore& terms, TermId t, std::vector<uint32_t>& out) {
  switch (terms.kind(t)) {
    case TermKind::VAR: out.push_back(terms.node(t).a); return;
    case TermKind::CONS:
      term_vars(terms, terms.head(t), out);
      term_vars(terms, terms.tail(t), out);
      return;
    case TermKind::CALL: term_vars(terms, terms.node(t).b, out); return;
    default: return;
  }
}
void expr_vars(const TermStore& terms, const Expr& e, std::vector<uint32_t>& out) {
  if (e.kind == ExprKind::ATOM || e.kind == ExprKind::CALL || e.kind == ExprKind::VAR_ATOM || e.kind == ExprKind::ASSIGN) term_vars(terms, e.term, out);
  if (e.kind == ExprKind::ASSIGN) out.push_back(e.var);
  for (const auto& c : e.children) expr_vars(terms, c, out);
}

}  // namespace

std::vector<Expr> cheapest_order(std::vector<Expr> conjuncts, std::vector<uint32_t> bound, const TermStore& terms) {
  std::vector<Expr> out;
  std::vector<std::vector<uint32_t>> vars(conjuncts.size());
  for (std::size_t i = 0; i < conjuncts.size(); ++i) expr_vars(terms, conjuncts[i], vars[i]);
  std::vector<bool> taken(conjuncts.size(), false);
  auto unbound = [&](std::size_t i) {
    std::size_t n = 0;
    for (uint32_t v : vars[i])
      if (std::find(bound.begin(), bound.end(), v) == bound.end()) ++n;
    return n;
  };
  auto take = [&](std::size_t i) {
    taken[i] = true;
    bound.insert(bound.end(), vars[i].begin(), vars[i].end());
    out.push_back(std::move(conjuncts[i]));
  };
  for (std::size_t left = conjuncts.size(); left > 0; --left) {
    std::size_t pick = conjuncts.size(), best = SIZE_MAX;
    for (std::size_t i = 0; i < conjuncts.size() && best != 0; ++i) {
      if (taken[i]) continue;
      const std::size_t u = unbound(i);
      if (u == 0) {
        pick = i;
        best = 0;
      } else if (conjuncts[i].kind == ExprKind::ATOM && u < best) {
        pick = i;
        best = u;
      }
    }
    if (pick == conjuncts.size())  // only tests of unbound variables are left: as given
      for (std::size_t i = 0; i < conjuncts.size() && pick == conjuncts.size(); ++i)
        if (!taken[i]) pick = i;
    take(pick);
  }
  return out;
}

std::vector<PulledConditions> pull_up_conditions(const Domain& domain, TermStore& terms, const std::vector<std::vector<Expr>>& own) {
  return Analysis(domain, terms, own).run();
}

}  // namespace chop::lang
