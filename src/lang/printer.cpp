#include "lang/printer.h"

#include <cmath>

namespace chop::lang {

void append_term(std::string& out, const TermStore& ts, TermId t) {
  const TermNode& n = ts.node(t);
  switch (n.kind) {
    case TermKind::NIL: out += "NIL"; return;
    case TermKind::SYMBOL: out += ts.symbols().name(n.a); return;
    case TermKind::NUMBER: out += format_number(ts.number_of(t)); return;
    case TermKind::VAR: out += "VAR" + std::to_string(n.a); return;
    case TermKind::CALL:
      out += "(call ";
      out += ts.symbols().name(n.a);
      for (TermId l = n.b; ts.kind(l) == TermKind::CONS; l = ts.tail(l)) {
        out += ' ';
        append_term(out, ts, ts.head(l));
      }
      out += ')';
      return;
    case TermKind::CONS: {
      out += '(';
      bool first = true;
      TermId l = t;
      while (ts.kind(l) == TermKind::CONS) {
        if (!first) out += ' ';
        first = false;
        append_term(out, ts, ts.head(l));
        l = ts.tail(l);
      }
      if (l != TermStore::kNil) {
        out += " . ";
        append_term(out, ts, l);
      }
      out += ')';
      return;
    }
  }
}

std::string term_text(const TermStore& terms, TermId t) {
  std::string out;
  append_term(out, terms, t);
  return out;
}

}  // namespace chop::lang

// ---- the model as JSHOP2 source ---------------------------------------------------------

namespace chop::lang {

namespace {

// Prints one clause (operator, method, axiom or problem) with its variable names.
class SourcePrinter {
public:
  SourcePrinter(const TermStore& ts, const VarTable* vars) : ts_(ts), vars_(vars) {}

  void term(std::string& out, TermId t) const {
    const TermNode& n = ts_.node(t);
    switch (n.kind) {
      case TermKind::NIL: out += "nil"; return;
      case TermKind::SYMBOL: out += ts_.symbols().name(n.a); return;
      case TermKind::NUMBER: number(out, ts_.number_of(t)); return;
      case TermKind::VAR: var(out, n.a); return;
      case TermKind::CALL:
        out += "(call ";
        out += ts_.symbols().name(n.a);
        for (TermId l = n.b; ts_.kind(l) == TermKind::CONS; l = ts_.tail(l)) {
          out += ' ';
          term(out, ts_.head(l));
        }
        out += ')';
        return;
      case TermKind::CONS: {
        out += '(';
        TermId l = t;
        for (bool first = true; ts_.kind(l) == TermKind::CONS; l = ts_.tail(l), first = false) {
          if (!first) out += ' ';
          term(out, ts_.head(l));
        }
        // A plain list that starts with the symbol 'call' must not read back as a call term.
        bool call_head = ts_.kind(ts_.head(t)) == TermKind::SYMBOL && ts_.symbols().name(ts_.symbol_of(ts_.head(t))) == "call";
        if (l != TermStore::kNil || call_head) {
          out += " . ";
          term(out, l);
        }
        out += ')';
        return;
      }
    }
  }

  // Java's form where it reads back exactly; infinities as an overflowing literal.
  static void number(std::string& out, double v) {
    if (std::isinf(v)) out += v > 0 ? "1.0E999" : "-1.0E999";
    else out += format_number(v);
  }

  void var(std::string& out, uint32_t index) const {
    out += '?';
    out += vars_ && index < vars_->names.size() ? vars_->names[index] : "var" + std::to_string(index);
  }

  // An atom, task or head (name args...): its elements, whatever the name.
  void atom(std::string& out, TermId t) const {
    if (ts_.kind(t) != TermKind::CONS) {
      term(out, t);
      return;
    }
    out += '(';
    for (TermId l = t; ts_.kind(l) == TermKind::CONS; l = ts_.tail(l)) {
      if (l != t) out += ' ';
      term(out, ts_.head(l));
    }
    out += ')';
  }

  void expr(std::string& out, const Expr& e) const {
    auto children = [&](const char* head) {
      out += '(';
      out += head;
      for (const auto& c : e.children) {
        out += ' ';
        expr(out, c);
      }
      out += ')';
    };
    switch (e.kind) {
      case ExprKind::AND:
        if (e.children.empty()) out += "()";
        else children("and");
        return;
      case ExprKind::OR: children("or"); return;
      case ExprKind::NOT: children("not"); return;
      case ExprKind::IMPLY: children("imply"); return;
      case ExprKind::FORALL:
        out += "(forall ";
        var_list(out, e.bound);
        for (const auto& c : e.children) {
          out += ' ';
          expr(out, c);
        }
        out += ')';
        return;
      case ExprKind::ASSIGN:
        out += "(assign ";
        var(out, e.var);
        out += ' ';
        term(out, e.term);
        out += ')';
        return;
      case ExprKind::ATOM: atom(out, e.term); return;
      case ExprKind::CALL:
      case ExprKind::VAR_ATOM: term(out, e.term); return;
    }
  }

  void var_list(std::string& out, const std::vector<uint32_t>& vars) const {
    out += '(';
    for (std::size_t i = 0; i < vars.size(); ++i) {
      if (i) out += ' ';
      var(out, vars[i]);
    }
    out += ')';
  }

  void precondition(std::string& out, const Precondition& p) const {
    switch (p.mode) {
      case Precondition::Mode::ALL: expr(out, p.expr); return;
      case Precondition::Mode::FIRST:
        out += "(:first ";
        expr(out, p.expr);
        out += ')';
        return;
      case Precondition::Mode::SORT_BY:
        out += "(:sort-by ";
        var(out, p.sort_var);
        if (p.order == SortOrder::GREATER) out += " >";
        else if (p.order == SortOrder::USER) out += " " + p.comparator;
        out += ' ';
        expr(out, p.expr);
        out += ')';
        return;
    }
  }

  void effect(std::string& out, const Effect& e) const {
    switch (e.kind) {
      case Effect::Kind::ATOM:
      case Effect::Kind::VAR: atom(out, e.atom); return;
      case Effect::Kind::PROTECTION:
        out += "(:protection ";
        atom(out, e.atom);
        out += ')';
        return;
      case Effect::Kind::FORALL:
        out += "(forall ";
        var_list(out, e.bound);
        out += ' ';
        expr(out, e.condition);
        out += " (";
        for (std::size_t i = 0; i < e.effects.size(); ++i) {
          if (i) out += ' ';
          effect(out, e.effects[i]);
        }
        out += "))";
        return;
    }
  }

  void effect_list(std::string& out, const EffectList& l) const {
    if (l.is_var) {
      term(out, l.var);
      return;
    }
    if (l.items.empty()) {
      out += "nil";
      return;
    }
    out += '(';
    for (std::size_t i = 0; i < l.items.size(); ++i) {
      if (i) out += ' ';
      effect(out, l.items[i]);
    }
    out += ')';
  }

  void tasks(std::string& out, const TaskTree& t) const {
    if (t.is_atom) {
      if (t.immediate) {
        out += "(:immediate";
        for (TermId l = t.task; ts_.kind(l) == TermKind::CONS; l = ts_.tail(l)) {
          out += ' ';
          term(out, ts_.head(l));
        }
        out += ')';
      } else {
        atom(out, t.task);
      }
      return;
    }
    if (t.children.empty() && t.ordered) {
      out += "nil";
      return;
    }
    out += t.ordered ? "(" : "(:unordered";
    for (std::size_t i = 0; i < t.children.size(); ++i) {
      if (i || !t.ordered) out += ' ';
      tasks(out, t.children[i]);
    }
    out += ')';
  }

  void label(std::string& out, SymbolId l) const {
    if (l == kNoLabel) return;
    out += ts_.symbols().name(l);
    out += "\n      ";
  }

private:
  const TermStore& ts_;
  const VarTable* vars_;
};

}  // namespace

std::string domain_text(const Model& model) {
  const TermStore& ts = *model.terms;
  const Domain& d = model.domain;
  std::string out = "(defdomain " + d.name + "\n  (\n";
  for (const auto& op : d.operators) {
    SourcePrinter p(ts, &op.vars);
    out += "    (:operator ";
    p.atom(out, op.head);
    out += "\n      ";
    p.precondition(out, op.pre);
    out += "\n      ";
    p.effect_list(out, op.del);
    out += "\n      ";
    p.effect_list(out, op.add);
    if (!(ts.kind(op.cost) == TermKind::NUMBER && ts.number_of(op.cost) == 1.0)) {
      out += "\n      ";
      p.term(out, op.cost);
    }
    out += ")\n";
  }
  for (const auto& m : d.methods) {
    SourcePrinter p(ts, &m.vars);
    out += "    (:method ";
    p.atom(out, m.head);
    for (const auto& b : m.branches) {
      out += "\n      ";
      p.label(out, b.label);
      p.precondition(out, b.pre);
      out += "\n      ";
      p.tasks(out, b.tasks);
    }
    out += ")\n";
  }
  for (const auto& a : d.axioms) {
    SourcePrinter p(ts, &a.vars);
    out += "    (:- ";
    p.atom(out, a.head);
    for (const auto& b : a.branches) {
      out += "\n      ";
      p.label(out, b.label);
      p.expr(out, b.expr);
    }
    out += ")\n";
  }
  out += "  )\n)\n";
  return out;
}

std::string problem_text(const Model& model, const Problem& problem) {
  SourcePrinter p(*model.terms, nullptr);
  std::string out = "(defproblem " + problem.name + " " + problem.domain_name;
  for (const auto& part : problem.parts) {
    out += "\n  (";
    for (std::size_t i = 0; i < part.atoms.size(); ++i) {
      out += i == 0 ? "" : "\n   ";
      p.atom(out, part.atoms[i]);
    }
    out += ")\n  ";
    p.tasks(out, part.tasks);
  }
  out += ")\n";
  return out;
}

}  // namespace chop::lang
