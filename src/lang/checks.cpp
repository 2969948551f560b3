#include "lang/checks.h"

#include "lang/jshop2_differences.h"
#include "lang/task_uses.h"

#include <algorithm>
#include <map>
#include <set>
#include <vector>

namespace chop::lang {

namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::SourcePos;

// A task as used: its name and number of arguments.
struct TaskKey {
  SymbolId name;
  uint32_t arity;
  bool operator<(const TaskKey& o) const { return name != o.name ? name < o.name : arity < o.arity; }
};

void collect_vars(const TermStore& ts, TermId t, std::vector<uint32_t>& out) {
  const TermNode& n = ts.node(t);
  if (n.ground) return;
  switch (n.kind) {
    case TermKind::VAR: out.push_back(n.a); return;
    case TermKind::CALL: collect_vars(ts, n.b, out); return;
    case TermKind::CONS:
      collect_vars(ts, n.a, out);
      collect_vars(ts, n.b, out);
      return;
    default: return;
  }
}

// Every variable occurrence in an expression (for counting uses).
struct Occurrence {
  uint32_t var;
  SourcePos pos;
  bool in_atom;  // inside a state atom, where a lone variable means "any value"
};

void expr_occurrences(const TermStore& ts, const Expr& e, std::vector<Occurrence>& out) {
  std::vector<uint32_t> vs;
  switch (e.kind) {
    case ExprKind::ATOM:
    case ExprKind::CALL:
    case ExprKind::VAR_ATOM: collect_vars(ts, e.term, vs); break;
    case ExprKind::ASSIGN:
      vs.push_back(e.var);
      collect_vars(ts, e.term, vs);
      break;
    case ExprKind::FORALL: vs = e.bound; break;
    default: break;
  }
  for (uint32_t v : vs) out.push_back({v, e.pos, e.kind == ExprKind::ATOM});
  for (const auto& c : e.children) expr_occurrences(ts, c, out);
}

// Variables a satisfier of the expression always binds.
void expr_binds(const TermStore& ts, const Expr& e, std::set<uint32_t>& out) {
  switch (e.kind) {
    case ExprKind::ATOM: {
      std::vector<uint32_t> vs;
      collect_vars(ts, e.term, vs);
      out.insert(vs.begin(), vs.end());
      return;
    }
    case ExprKind::ASSIGN: out.insert(e.var); return;
    case ExprKind::AND:
      for (const auto& c : e.children) expr_binds(ts, c, out);
      return;
    case ExprKind::OR: {  // what every alternative binds
      std::set<uint32_t> common;
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        std::set<uint32_t> b;
        expr_binds(ts, e.children[i], b);
        if (i == 0) common = std::move(b);
        else {
          std::set<uint32_t> both;
          for (uint32_t v : common)
            if (b.count(v)) both.insert(v);
          common = std::move(both);
        }
      }
      out.insert(common.begin(), common.end());
      return;
    }
    default: return;  // not, imply, forall, call and variable atoms bind nothing
  }
}

class Checker {
public:
  Checker(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options)
      : m_(model), ts_(*model.terms), d_(model.domain), sink_(sink), options_(options) {}

  void run() {
    for (const auto& op : d_.operators) mentioned_.insert(op.name);
    for (const auto& me : d_.methods) {
      mentioned_.insert(me.name);
      for (const auto& b : me.branches) {
        std::vector<const TaskTree*> atoms;
        task_atoms(b.tasks, atoms);
        for (const TaskTree* t : atoms) mentioned_.insert(t->name);
      }
    }
    compute_viable();
    compute_reachable();
    for (std::size_t i = 0; i < d_.operators.size(); ++i) check_operator(i);
    for (std::size_t i = 0; i < d_.methods.size(); ++i) check_method(i);
    for (const auto& ax : d_.axioms) check_axiom(ax);
    for (const auto& p : m_.problems)
      for (std::size_t i = 0; i < p.parts.size(); ++i) {
        std::vector<std::string> ctx{p.parts.size() > 1 ? "in part " + std::to_string(i + 1) + " of problem '" + p.name + "'" : "in problem '" + p.name + "'"};
        check_tasks(p.parts[i].tasks, true, false, ctx, true);
      }
    if (options_.notes && !m_.problems.empty()) report_unreached();
  }

private:
  const std::string& name(SymbolId s) const { return m_.name(s); }

  void emit(Severity s, const SourcePos& pos, std::string message, std::vector<std::string> context) {
    sink_.add(Diagnostic{s, pos, std::move(message), std::move(context)});
  }

  std::string method_context(std::size_t index) const {
    const Method& me = d_.methods[index];
    const auto& same = d_.methods_by_name.at(me.name);
    std::size_t number = std::find(same.begin(), same.end(), index) - same.begin() + 1;
    return "in method " + std::to_string(number) + " of task '" + name(me.name) + "'";
  }
  std::string branch_context(const Method& me, std::size_t b) const {
    return me.branches[b].label == kNoLabel ? "in branch " + std::to_string(b + 1) : "in branch '" + name(me.branches[b].label) + "'";
  }

  static void task_atoms(const TaskTree& t, std::vector<const TaskTree*>& out) {
    if (t.is_atom) out.push_back(&t);
    for (const auto& c : t.children) task_atoms(c, out);
  }

  // A task is viable when some operator, or some method branch whose tasks are all
  // viable, can do it: the least fixpoint, as for the productive symbols of a grammar.
  void compute_viable() {
    for (const auto& op : d_.operators) viable_.insert({op.name, op.arity});
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& me : d_.methods) {
        TaskKey key{me.name, me.arity};
        if (viable_.count(key)) continue;
        for (const auto& b : me.branches) {
          std::vector<const TaskTree*> atoms;
          task_atoms(b.tasks, atoms);
          if (std::all_of(atoms.begin(), atoms.end(), [&](const TaskTree* t) { return viable_.count({t->name, t->arity}) > 0; })) {
            viable_.insert(key);
            changed = true;
            break;
          }
        }
      }
    }
  }

  void compute_reachable() {
    std::vector<TaskKey> work;
    auto reach = [&](const TaskTree* t) {
      if (reached_.insert({t->name, t->arity}).second) work.push_back({t->name, t->arity});
    };
    for (const auto& p : m_.problems)
      for (const auto& part : p.parts) {
        std::vector<const TaskTree*> atoms;
        task_atoms(part.tasks, atoms);
        for (auto* t : atoms) reach(t);
      }
    if (m_.problems.empty()) {  // a domain on its own: every element counts as reached
      for (const auto& op : d_.operators) reached_.insert({op.name, op.arity});
      for (const auto& me : d_.methods) reached_.insert({me.name, me.arity});
      return;
    }
    while (!work.empty()) {
      TaskKey k = work.back();
      work.pop_back();
      auto it = d_.methods_by_name.find(k.name);
      if (it == d_.methods_by_name.end()) continue;
      for (uint32_t mi : it->second) {
        const Method& me = d_.methods[mi];
        if (me.arity != k.arity) continue;
        for (const auto& b : me.branches) {
          std::vector<const TaskTree*> atoms;
          task_atoms(b.tasks, atoms);
          for (auto* t : atoms) reach(t);
        }
      }
    }
  }

  // Task uses: unknown names and arity mismatches. A problem's uses are always needed;
  // a method's matter as much as the method's task does. JSHOP2 1.0.3 plans a use that
  // nothing can do as a task that fails (no operator or method unifies with it), except
  // a problem task the domain never names, which stops it with an exception
  // (docs/jshop2-compat.md); --compat jshop2 plans the former as it does.
  void check_tasks(const TaskTree& tree, bool reached, bool alternatives, const std::vector<std::string>& ctx, bool in_problem = false) {
    std::vector<const TaskTree*> atoms;
    task_atoms(tree, atoms);
    for (const TaskTree* t : atoms) {
      TaskUseFault fault = task_use_fault(m_, t->name, name(t->name), t->arity);
      if (!fault) continue;
      if (fault.kind == TaskUseFault::Kind::UNKNOWN && !in_problem && !reached) {
        emit(Severity::WARNING, t->pos, fault.message + " (no problem task reaches this use)", ctx);
      } else if (fault.kind == TaskUseFault::Kind::UNKNOWN && !in_problem && alternatives) {
        emit(Severity::WARNING, t->pos, fault.message + ", so this branch always fails", ctx);
      } else if (d_.language != Language::JSHOP2) {
        emit(Severity::ERROR, t->pos, fault.message, ctx);  // no JSHOP2 behaviour to keep
      } else if (in_problem && !mentioned_.count(t->name) && fault.kind == TaskUseFault::Kind::UNKNOWN) {
        emit(Severity::ERROR, t->pos, fault.message + " (JSHOP2 1.0.3 stops with an ArrayIndexOutOfBoundsException when its search reaches it)", ctx);
      } else if (options_.jshop2) {
        emit(Severity::WARNING, t->pos, fault.message + "; planned as JSHOP2 1.0.3 plans it, as a task that always fails (--compat jshop2)", ctx);
      } else {
        emit(Severity::ERROR, t->pos, fault.message + " (JSHOP2 1.0.3 plans it as a task that always fails; --compat jshop2 plans it so)", ctx);
      }
    }
  }

  void check_effect_vars(const Effect& e, const std::set<uint32_t>& bound, const VarTable& vars, const char* list, const std::vector<std::string>& ctx) {
    std::set<uint32_t> inner = bound;
    if (e.kind == Effect::Kind::FORALL) {
      inner.insert(e.bound.begin(), e.bound.end());
      std::vector<Occurrence> occ;
      expr_occurrences(ts_, e.condition, occ);
      for (const auto& o : occ) inner.insert(o.var);
      for (const auto& c : e.effects) check_effect_vars(c, inner, vars, list, ctx);
      return;
    }
    std::vector<uint32_t> vs;
    collect_vars(ts_, e.atom, vs);
    report_unbound(vs, bound, vars, e.pos, std::string("in the ") + list + " list", ctx);
  }

  void report_unbound(const std::vector<uint32_t>& vs, const std::set<uint32_t>& bound, const VarTable& vars, const SourcePos& pos, const std::string& where,
                      const std::vector<std::string>& ctx) {
    std::set<uint32_t> seen;
    for (uint32_t v : vs)
      if (!bound.count(v) && seen.insert(v).second)
        emit(Severity::ERROR, pos, "variable '?" + vars.names[v] + "' " + where + " is bound by neither the head nor the precondition", ctx);
  }

  void check_effects(const EffectList& l, const std::set<uint32_t>& bound, const VarTable& vars, const char* list, const std::vector<std::string>& ctx) {
    if (l.is_var) {
      std::vector<uint32_t> vs;
      collect_vars(ts_, l.var, vs);
      report_unbound(vs, bound, vars, l.pos, std::string("used as the ") + list + " list", ctx);
      return;
    }
    for (const auto& e : l.items) check_effect_vars(e, bound, vars, list, ctx);
  }

  // Variables used once in a precondition and nowhere else: usually a typo. In an atom
  // a lone variable is the common way to say "any value" (every shared domain does it),
  // so those are only notes; in a call, an assign or a sort they are warnings.
  void check_singletons(const Precondition& pre, const std::set<uint32_t>& elsewhere, const VarTable& vars, const std::vector<std::string>& ctx) {
    std::vector<Occurrence> occ;
    if (pre.mode == Precondition::Mode::SORT_BY) occ.push_back({pre.sort_var, pre.pos, false});
    expr_occurrences(ts_, pre.expr, occ);
    std::map<uint32_t, std::pair<int, Occurrence>> count;
    for (const auto& o : occ) {
      auto& c = count[o.var];
      if (c.first++ == 0) c.second = o;
    }
    for (auto& [v, c] : count) {
      const std::string& vn = vars.names[v];
      if (c.first != 1 || elsewhere.count(v) || vn.empty() || vn[0] == '_') continue;
      if (c.second.in_atom && !options_.notes) continue;
      emit(c.second.in_atom ? Severity::NOTE : Severity::WARNING, c.second.pos, "variable '?" + vn + "' is used only once; write '?_" + vn + "' if that is intended", ctx);
    }
  }

  std::set<uint32_t> term_vars(TermId t) const {
    std::vector<uint32_t> vs;
    collect_vars(ts_, t, vs);
    return {vs.begin(), vs.end()};
  }

  std::set<uint32_t> precondition_binds(const Precondition& pre) const {
    std::set<uint32_t> b;
    expr_binds(ts_, pre.expr, b);
    return b;
  }

  void check_operator(std::size_t index) {
    const Operator& op = d_.operators[index];
    std::vector<std::string> ctx{"in operator '" + name(op.name) + "'"};
    std::set<uint32_t> bound = term_vars(op.head);
    auto pb = precondition_binds(op.pre);
    bound.insert(pb.begin(), pb.end());
    check_effects(op.del, bound, op.vars, "delete", ctx);
    check_effects(op.add, bound, op.vars, "add", ctx);
    std::vector<uint32_t> cost;
    collect_vars(ts_, op.cost, cost);
    report_unbound(cost, bound, op.vars, m_.domain.operators[index].pos, "in the cost", ctx);

    std::set<uint32_t> elsewhere = term_vars(op.head);
    auto add_effects = [&](const EffectList& l) {
      if (l.is_var) elsewhere.insert(ts_.node(l.var).a);
      for (const auto& e : l.items) add_effect_vars(e, elsewhere);
    };
    add_effects(op.del);
    add_effects(op.add);
    for (uint32_t v : cost) elsewhere.insert(v);
    check_singletons(op.pre, elsewhere, op.vars, ctx);
  }

  void add_effect_vars(const Effect& e, std::set<uint32_t>& out) const {
    if (e.kind == Effect::Kind::FORALL) {
      out.insert(e.bound.begin(), e.bound.end());
      std::vector<Occurrence> occ;
      expr_occurrences(ts_, e.condition, occ);
      for (const auto& o : occ) out.insert(o.var);
      for (const auto& c : e.effects) add_effect_vars(c, out);
      return;
    }
    auto vs = term_vars(e.atom);
    out.insert(vs.begin(), vs.end());
  }

  void check_method(std::size_t index) {
    const Method& me = d_.methods[index];
    TaskKey key{me.name, me.arity};
    bool reached = reached_.count(key) > 0;
    std::set<uint32_t> head = term_vars(me.head);
    for (std::size_t b = 0; b < me.branches.size(); ++b) {
      const MethodBranch& br = me.branches[b];
      std::vector<std::string> ctx{branch_context(me, b), method_context(index)};
      check_tasks(br.tasks, reached, viable_.count(key) > 0, ctx);
      std::set<uint32_t> elsewhere = head;
      std::vector<const TaskTree*> atoms;
      task_atoms(br.tasks, atoms);
      for (auto* t : atoms) {
        auto vs = term_vars(t->task);
        elsewhere.insert(vs.begin(), vs.end());
      }
      check_singletons(br.pre, elsewhere, me.vars, ctx);
    }
  }

  void check_axiom(const Axiom& ax) {
    std::set<uint32_t> head = term_vars(ax.head);
    for (std::size_t b = 0; b < ax.branches.size(); ++b) {
      std::vector<std::string> ctx{"in axiom '" + name(ax.pred) + "'"};
      Precondition pre;
      pre.expr = ax.branches[b].expr;
      check_singletons(pre, head, ax.vars, ctx);
    }
  }

  void report_unreached() {
    for (const auto& op : d_.operators)
      if (!reached_.count({op.name, op.arity}))
        emit(Severity::NOTE, op.pos, "operator '" + name(op.name) + "' is not reached from any problem task", {});
    for (std::size_t i = 0; i < d_.methods.size(); ++i) {
      const Method& me = d_.methods[i];
      if (!reached_.count({me.name, me.arity}))
        emit(Severity::NOTE, me.pos, "method " + std::to_string(std::find(d_.methods_by_name.at(me.name).begin(), d_.methods_by_name.at(me.name).end(), i) - d_.methods_by_name.at(me.name).begin() + 1) +
                                         " of task '" + name(me.name) + "' is not reached from any problem task", {});
    }
  }

  const Model& m_;
  const TermStore& ts_;
  const Domain& d_;
  diag::DiagnosticSink& sink_;
  const CheckOptions& options_;
  std::set<SymbolId> mentioned_;                    // task names the domain writes anywhere (JSHOP2 gives each an index)
  std::set<TaskKey> viable_;                        // tasks some decomposition can finish
  std::set<TaskKey> reached_;                       // tasks the problems' task lists can lead to
};

}  // namespace

std::size_t check_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options) {
  const std::size_t errors_before = sink.count(Severity::ERROR);
  Checker(model, sink, options).run();
  if (!options.jshop2) report_jshop2_differences(model, sink);
  return sink.count(Severity::ERROR) - errors_before;
}

void require_valid_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options) {
  diag::DiagnosticSink found;
  check_model(model, found, options);
  const Diagnostic* first_error = nullptr;
  for (const auto& d : found.items()) {
    if (d.severity != Severity::ERROR) sink.add(d);
    else if (!first_error) first_error = &d;
  }
  if (first_error) throw diag::InputError(*first_error);
}

namespace {
void count_tasks(const TaskTree& t, std::size_t& n) {
  if (t.is_atom) ++n;
  for (const auto& c : t.children) count_tasks(c, n);
}
}  // namespace

std::string summary(const Model& model) {
  const Domain& d = model.domain;
  std::set<SymbolId> preds;
  for (const auto& p : model.problems)
    for (const auto& part : p.parts) {
      // A large state lists atoms of one predicate in runs: a run costs one insertion.
      SymbolId last = kNoLabel;
      for (TermId a : part.atoms) {
        SymbolId pred = atom_pred(*model.terms, a);
        if (pred != last) preds.insert(pred);
        last = pred;
      }
    }
  for (const auto& ax : d.axioms) preds.insert(ax.pred);
  std::string out = "domain " + d.name + ": " + std::to_string(d.operators.size()) + " operators, " + std::to_string(d.methods.size()) +
                    " methods, " + std::to_string(d.axioms.size()) + " axioms, " + std::to_string(preds.size()) + " predicates\n";
  for (const auto& p : model.problems) {
    for (std::size_t i = 0; i < p.parts.size(); ++i) {
      std::size_t tasks = 0;
      count_tasks(p.parts[i].tasks, tasks);
      out += "problem " + p.name + (p.parts.size() > 1 ? " (part " + std::to_string(i + 1) + ")" : std::string()) + ": " +
             std::to_string(p.parts[i].atoms.size()) + " atoms, " + std::to_string(tasks) + " requested tasks\n";
    }
  }
  return out;
}

}  // namespace chop::lang
