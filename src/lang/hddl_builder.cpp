#include "lang/hddl_builder.h"
#include "lang/hddl_pullup.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace chop::lang {

using diag::Diagnostic;
using diag::InputError;
using diag::Severity;
using sexpr::NodeRef;

bool is_hddl_text(std::string_view text) {
  std::size_t i = 0;
  auto skip = [&] {
    while (i < text.size()) {
      if (std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      else if (text[i] == ';')
        while (i < text.size() && text[i] != '\n') ++i;
      else break;
    }
  };
  skip();
  if (i >= text.size() || text[i] != '(') return false;
  ++i;
  skip();
  std::string_view word = text.substr(i, 6);
  if (word.size() != 6) return false;
  for (std::size_t k = 0; k < 6; ++k)
    if (std::tolower(static_cast<unsigned char>(word[k])) != "define"[k]) return false;
  return i + 6 == text.size() || std::isspace(static_cast<unsigned char>(text[i + 6])) || text[i + 6] == '(' || text[i + 6] == ';';
}

namespace {

bool is_keyword(const NodeRef& n) { return n.is_symbol() && !n.text().empty() && n.text()[0] == ':'; }
bool is_variable(const NodeRef& n) { return n.is_symbol() && !n.text().empty() && n.text()[0] == '?'; }
bool is_plain_name(const NodeRef& n) { return n.is_symbol() && !is_keyword(n) && !is_variable(n); }

// The requirements chop reads; anything else is named in an error.
const std::set<std::string>& supported_requirements() {
  static const std::set<std::string> names{":strips", ":typing", ":hierarchy", ":htn", ":negative-preconditions", ":method-preconditions",
                                           ":equality", ":disjunctive-preconditions", ":existential-preconditions", ":universal-preconditions",
                                           ":quantified-preconditions", ":conditional-effects", ":adl", ":htn-method-prec", ":htn-ordering",
                                           // Singular spellings the competition's own files use (Robot, Childsnack, ...).
                                           ":method-precondition", ":existential-precondition", ":universal-precondition",
                                           ":negative-precondition", ":disjunctive-precondition", ":quantified-precondition"};
  return names;
}

// A name or variable of a typed list `a b - t c - (either u v)`, with its types.
struct Typed {
  NodeRef node;
  std::vector<SymbolId> types;  // one, or the members of an `either`
};

// One literal of an action's effect, with the quantifiers and conditions around it.
struct FlatEffect {
  std::vector<uint32_t> bound;
  std::vector<Expr> conditions;
  TermId atom = 0;
  bool adding = true;
  diag::SourcePos pos;
};

class HddlBuilder {
public:
  HddlBuilder(Model& model, diag::DiagnosticSink& sink) : model_(model), terms_(*model.terms), info_(model.domain.hddl), sink_(sink) {}

  void domain(const sexpr::Tree& tree);
  void problem(const sexpr::Tree& tree);

private:
  // ---- errors, as the JSHOP2 builder words them --------------------------------------
  [[noreturn]] void fail_at(const diag::SourcePos& pos, const std::string& message) {
    Diagnostic d{Severity::ERROR, pos, message, {}};
    for (auto it = context_.rbegin(); it != context_.rend(); ++it) d.context.push_back(*it);
    throw InputError(std::move(d));
  }
  [[noreturn]] void fail(const NodeRef& at, const std::string& message) { fail_at(at.pos(), message); }
  [[noreturn]] void expected(const NodeRef& at, const std::string& what) { fail(at, "expected " + what + ", found " + at.describe()); }
  // Reports what a list lacks at the ')' that closes it.
  [[noreturn]] void missing(const NodeRef& list, const std::string& what) { fail_at(diag::SourcePos{list.pos().file, sexpr::closing_offset(list)}, "expected " + what + ", found ')'"); }
  struct Context {
    HddlBuilder& b;
    Context(HddlBuilder& builder, std::string text) : b(builder) { b.context_.push_back(std::move(text)); }
    ~Context() { b.context_.pop_back(); }
  };
  // A proper list (not dotted), else an error naming what was expected.
  std::vector<NodeRef> list_of(const NodeRef& n, const std::string& what) {
    if (n.is_nil() && n.is_list()) return {};
    if (!n.is_list()) expected(n, what);
    if (n.is_dotted()) fail(n, "expected " + what + ", found a dotted list");
    return n.children();
  }

  // ---- names ---------------------------------------------------------------------------
  // As written: the symbol table matches names case-insensitively (HDDL's rule) and
  // keeps the first spelling, which every output prints.
  SymbolId intern(const NodeRef& n) { return terms_.symbols().intern(n.text()); }
  SymbolId name(const NodeRef& n, const char* what) {
    if (!is_plain_name(n)) expected(n, what);
    return intern(n);
  }
  // A declaration's name: every output writes it as declared here, whatever spelling
  // of it was read first (a type, a predicate, a use before the declaration).
  SymbolId declared_name(const NodeRef& n, const char* what) {
    SymbolId s = name(n, what);
    terms_.symbols().respell(s, n.text());
    return s;
  }
  const std::string& text_of(SymbolId s) const { return model_.name(s); }

  // ---- types ---------------------------------------------------------------------------
  SymbolId object_type() { return terms_.symbols().intern("object"); }
  bool type_known(SymbolId t) { return t == object_type() || info_.type_parents.count(t) > 0; }
  std::vector<SymbolId> type_ref(const NodeRef& n) {
    if (n.is_list() && n.size() > 0 && n[0].is_symbol("either")) {
      auto items = list_of(n, "a type");
      if (items.size() < 2) missing(n, "a type after 'either'");
      std::vector<SymbolId> out;
      for (std::size_t i = 1; i < items.size(); ++i) {
        auto one = type_ref(items[i]);
        out.insert(out.end(), one.begin(), one.end());
      }
      return out;
    }
    SymbolId t = name(n, "a type name or '(either ...)'");
    if (!declaring_types_ && !type_known(t)) fail(n, "unknown type '" + text_of(t) + "'");
    return {t};
  }
  // `-type` written without the space, as one competition domain has it
  // (Ultralight-Cockpit's `?c -HeadingCondition`): the competition's parser reads the
  // '-' apart, as the type's marker. Returns the type, or nothing for any other node.
  std::optional<std::vector<SymbolId>> attached_type(const NodeRef& n) {
    if (!n.is_symbol()) return std::nullopt;
    const std::string_view t = n.text();
    if (t.size() < 2 || t[0] != '-' || !std::isalpha(static_cast<unsigned char>(t[1]))) return std::nullopt;
    SymbolId type = terms_.symbols().intern(t.substr(1));
    if (!type_known(type)) fail(n, "unknown type '" + text_of(type) + "'");
    return std::vector<SymbolId>{type};
  }
  // Reads `a b - t c d - u e`: untyped members are objects.
  std::vector<Typed> typed_list(const NodeRef& n, bool variables, const char* what) {
    std::vector<Typed> out;
    std::size_t untyped_from = 0;
    auto items = list_of(n, std::string("a list of ") + what);
    for (std::size_t i = 0; i < items.size(); ++i) {
      const NodeRef& it = items[i];
      if (auto attached = attached_type(it)) {
        if (untyped_from == out.size()) fail(it, std::string("expected ") + (variables ? "a variable" : "a name") + " before '-', found '-'");
        for (std::size_t k = untyped_from; k < out.size(); ++k) out[k].types = *attached;
        untyped_from = out.size();
        continue;
      }
      if (it.is_symbol("-")) {
        if (untyped_from == out.size()) fail(it, std::string("expected ") + (variables ? "a variable" : "a name") + " before '-', found '-'");
        if (i + 1 >= items.size()) missing(n, "a type after '-'");
        auto types = type_ref(items[++i]);
        for (std::size_t k = untyped_from; k < out.size(); ++k) out[k].types = types;
        untyped_from = out.size();
        continue;
      }
      if (variables) {
        if (!is_variable(it)) expected(it, "a variable '?name'");
        if (it.text().size() < 2) fail(it, "expected a variable name after '?', found a lone '?'");
      } else if (!is_plain_name(it)) {
        expected(it, what == std::string("types") ? "a type name" : "an object name");
      }
      out.push_back(Typed{it, {}});
    }
    for (std::size_t k = untyped_from; k < out.size(); ++k) out[k].types = {object_type()};
    return out;
  }
  // The type and all its supertypes, object last.
  std::vector<SymbolId> ancestors(SymbolId t) {
    std::vector<SymbolId> out{t};
    for (std::size_t i = 0; i < out.size(); ++i) {
      auto it = info_.type_parents.find(out[i]);
      if (it == info_.type_parents.end()) continue;
      for (SymbolId p : it->second)
        if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
    }
    if (std::find(out.begin(), out.end(), object_type()) == out.end()) out.push_back(object_type());
    return out;
  }
  TermId type_atom(SymbolId type, TermId arg) { return terms_.list({terms_.symbol(info_.type_predicate.at(type)), arg}); }
  // The test that variable `var` has one of `types`.
  Expr type_test(uint32_t var, const std::vector<SymbolId>& types, const diag::SourcePos& pos) {
    Expr e;
    e.pos = pos;
    if (types.size() > 1) e.kind = ExprKind::OR;
    for (SymbolId t : types) {
      Expr a;
      a.kind = ExprKind::ATOM;
      a.pos = pos;
      a.pred = info_.type_predicate.at(t);
      a.term = type_atom(t, terms_.var(var));
      if (types.size() == 1) return a;
      e.children.push_back(std::move(a));
    }
    return e;
  }

  // ---- variables and terms --------------------------------------------------------------
  uint32_t variable(const NodeRef& n) {
    std::string v = n.folded().substr(1);
    if (v.empty()) fail(n, "expected a variable name after '?', found a lone '?'");
    if (std::find(scope_.begin(), scope_.end(), v) == scope_.end())
      fail(n, "variable '" + std::string(n.text()) + "' is not declared here (not a parameter, nor bound by 'forall' or 'exists')");
    for (uint32_t i = 0; i < vars_->names.size(); ++i)
      if (vars_->names[i] == v) return i;
    vars_->names.push_back(v);
    return vars_->count() - 1;
  }
  // Declares a variable in the current table and scope.
  uint32_t declare(const NodeRef& n) {
    std::string v = n.folded().substr(1);
    scope_.push_back(v);
    for (uint32_t i = 0; i < vars_->names.size(); ++i)
      if (vars_->names[i] == v) return i;
    vars_->names.push_back(v);
    return vars_->count() - 1;
  }
  TermId term(const NodeRef& n) {
    if (is_variable(n)) {
      if (!vars_) fail(n, "expected an object " + ground_where_ + ", found variable '" + std::string(n.text()) + "'");
      return terms_.var(variable(n));
    }
    if (n.is_number()) return terms_.number(n.number());
    if (!is_plain_name(n)) expected(n, "an object or a variable");
    return terms_.symbol(intern(n));
  }
  // (pred args...) of a declared predicate, with its arity checked.
  TermId atom(const NodeRef& n, SymbolId* pred_out) {
    auto items = list_of(n, "an atom");
    if (items.empty()) expected(n, "an atom");
    SymbolId pred = name(items[0], "a predicate name");
    auto it = info_.predicate_arity.find(pred);
    if (it == info_.predicate_arity.end()) fail(items[0], "unknown predicate '" + text_of(pred) + "' (not in ':predicates')");
    if (items.size() - 1 != it->second)
      fail(items[0], "predicate '" + text_of(pred) + "' takes " + std::to_string(it->second) + " argument" + (it->second == 1 ? "" : "s") + ", found " +
                         std::to_string(items.size() - 1));
    std::vector<TermId> ts{terms_.symbol(pred)};
    for (std::size_t i = 1; i < items.size(); ++i) ts.push_back(term(items[i]));
    if (pred_out) *pred_out = pred;
    return terms_.list(ts);
  }

  // ---- goal descriptions ----------------------------------------------------------------
  Expr conjunction(std::vector<Expr> members, const diag::SourcePos& pos) {
    Expr e;
    e.pos = pos;
    e.children = std::move(members);
    return e;
  }
  // The variables of a quantifier, declared for its body; their type tests.
  std::vector<Expr> quantified(const NodeRef& list, std::vector<uint32_t>& bound) {
    std::vector<Expr> tests;
    for (const Typed& t : typed_list(list, true, "variables")) {
      uint32_t v = declare(t.node);
      bound.push_back(v);
      tests.push_back(type_test(v, t.types, t.node.pos()));
    }
    return tests;
  }
  Expr expr(const NodeRef& n) {
    Expr e;
    e.pos = n.pos();
    if (n.is_list() && n.size() == 0) return e;  // () is true
    if (!n.is_list()) expected(n, "a logical expression");
    auto items = list_of(n, "a logical expression");
    const NodeRef& head = items[0];
    auto count = [&](std::size_t want, const char* what) {
      if (items.size() - 1 != want) fail(head, "expected " + std::string(what) + " after '" + std::string(head.text()) + "', found " + std::to_string(items.size() - 1));
    };
    if (head.is_symbol("and") || head.is_symbol("or")) {
      if (head.is_symbol("or")) e.kind = ExprKind::OR;
      for (std::size_t i = 1; i < items.size(); ++i) e.children.push_back(expr(items[i]));
      return e;
    }
    if (head.is_symbol("not")) {
      count(1, "1 logical expression");
      e.kind = ExprKind::NOT;
      e.children.push_back(expr(items[1]));
      return e;
    }
    if (head.is_symbol("imply")) {
      count(2, "2 logical expressions");
      e.kind = ExprKind::IMPLY;
      e.children.push_back(expr(items[1]));
      e.children.push_back(expr(items[2]));
      return e;
    }
    if (head.is_symbol("exists") || head.is_symbol("forall")) {
      count(2, "a variable list and a logical expression");
      std::size_t scope_mark = scope_.size();
      std::vector<uint32_t> bound;
      std::vector<Expr> tests = quantified(items[1], bound);
      Expr body = expr(items[2]);
      scope_.resize(scope_mark);
      if (head.is_symbol("forall")) {
        e.kind = ExprKind::FORALL;
        e.bound = std::move(bound);
        e.children.push_back(conjunction(std::move(tests), items[1].pos()));
        e.children.push_back(std::move(body));
        return e;
      }
      // Some binding exists: a test that binds nothing outside (not (not ...)), so a
      // method precondition does not yield one decomposition per witness.
      tests.push_back(std::move(body));
      Expr inner;
      inner.kind = ExprKind::NOT;
      inner.pos = e.pos;
      inner.children.push_back(conjunction(std::move(tests), e.pos));
      e.kind = ExprKind::NOT;
      e.children.push_back(std::move(inner));
      return e;
    }
    if (head.is_symbol("=")) {
      count(2, "2 terms");
      e.kind = ExprKind::CALL;
      e.term = terms_.call(terms_.symbols().intern("="), terms_.list({term(items[1]), term(items[2])}));
      return e;
    }
    if (head.is_symbol("when")) fail(head, "expected a logical expression, found 'when' (conditional effects belong in ':effect')");
    if (!is_plain_name(head)) fail(head, "expected a predicate or a logical connective, found " + head.describe());
    e.kind = ExprKind::ATOM;
    e.term = atom(n, &e.pred);
    return e;
  }

  // ---- effects --------------------------------------------------------------------------
  void flat_effects(const NodeRef& n, std::vector<uint32_t> bound, std::vector<Expr> conditions, std::vector<FlatEffect>& out) {
    if (n.is_list() && n.size() == 0) return;
    if (!n.is_list()) expected(n, "an effect");
    auto items = list_of(n, "an effect");
    const NodeRef& head = items[0];
    if (head.is_symbol("and")) {
      for (std::size_t i = 1; i < items.size(); ++i) flat_effects(items[i], bound, conditions, out);
      return;
    }
    if (head.is_symbol("forall")) {
      if (items.size() != 3) fail(head, "expected a variable list and an effect after 'forall', found " + std::to_string(items.size() - 1));
      std::size_t scope_mark = scope_.size();
      std::vector<Expr> tests = quantified(items[1], bound);
      for (auto& t : tests) conditions.push_back(std::move(t));
      flat_effects(items[2], std::move(bound), std::move(conditions), out);
      scope_.resize(scope_mark);
      return;
    }
    if (head.is_symbol("when")) {
      if (items.size() != 3) fail(head, "expected a condition and an effect after 'when', found " + std::to_string(items.size() - 1));
      conditions.push_back(expr(items[1]));
      flat_effects(items[2], std::move(bound), std::move(conditions), out);
      return;
    }
    FlatEffect f;
    f.pos = n.pos();
    f.bound = std::move(bound);
    f.conditions = std::move(conditions);
    if (head.is_symbol("not")) {
      if (items.size() != 2) fail(head, "expected 1 atom after 'not', found " + std::to_string(items.size() - 1));
      f.adding = false;
      f.atom = atom(items[1], nullptr);
    } else {
      if (head.is_symbol("increase") || head.is_symbol("decrease") || head.is_symbol("assign"))
        fail(head, "numeric effect '" + std::string(head.text()) + "' is not supported (HDDL actions have no costs in chop)");
      if (!is_plain_name(head)) fail(head, "expected an atom, '(not atom)', '(and ...)', '(forall ...)' or '(when ...)', found " + head.describe());
      f.atom = atom(n, nullptr);
    }
    out.push_back(std::move(f));
  }
  void effects(const NodeRef& n, Operator& op) {
    std::vector<FlatEffect> flat;
    flat_effects(n, {}, {}, flat);
    op.del.pos = op.add.pos = n.pos();
    for (auto& f : flat) {
      Effect e;
      e.pos = f.pos;
      e.atom = f.atom;
      if (!f.bound.empty() || !f.conditions.empty()) {
        Effect quantified;
        quantified.kind = Effect::Kind::FORALL;
        quantified.pos = f.pos;
        quantified.bound = std::move(f.bound);
        quantified.condition = conjunction(std::move(f.conditions), f.pos);
        quantified.effects.push_back(std::move(e));
        e = std::move(quantified);
        op.effects_from_prior_state = true;
      }
      (f.adding ? op.add : op.del).items.push_back(std::move(e));
    }
  }

  // ---- task networks ---------------------------------------------------------------------
  // A subtask `(name args...)` or `(id (name args...))`, checked against :tasks and :action.
  TaskTree subtask(const NodeRef& n, SymbolId* id) {
    auto items = list_of(n, "a subtask '(id (task args...))' or '(task args...)'");
    if (items.empty()) expected(n, "a subtask '(id (task args...))' or '(task args...)'");
    NodeRef task_node = n;
    *id = kNoLabel;
    if (items.size() == 2 && items[1].is_list()) {
      *id = name(items[0], "a subtask id");
      task_node = items[1];
      items = list_of(task_node, "a task '(name args...)'");
      if (items.empty()) expected(task_node, "a task '(name args...)'");
    }
    TaskTree t;
    t.is_atom = true;
    t.pos = task_node.pos();
    SymbolId written = name(items[0], "a task name");
    uint32_t arity = 0;
    if (auto a = info_.action_symbol.find(written); a != info_.action_symbol.end()) {
      t.name = a->second;
      // A problem's builder has not read the domain's actions: their operators say it.
      auto known = action_arity_.find(written);
      if (known != action_arity_.end()) {
        arity = known->second;
      } else {
        const auto& ops = model_.domain.operators_by_name;
        auto op = ops.find(a->second);
        arity = op == ops.end() ? 0 : model_.domain.operators[op->second.front()].arity;
      }
    } else if (auto c = info_.task_arity.find(written); c != info_.task_arity.end()) {
      t.name = written;
      arity = c->second;
    } else {
      fail(items[0], "unknown task '" + text_of(written) + "' (not in ':tasks', nor an action)");
    }
    if (items.size() - 1 != arity)
      fail(items[0], "task '" + text_of(written) + "' takes " + std::to_string(arity) + " argument" + (arity == 1 ? "" : "s") + ", found " + std::to_string(items.size() - 1));
    std::vector<TermId> ts{terms_.symbol(t.name)};
    for (std::size_t i = 1; i < items.size(); ++i) ts.push_back(term(items[i]));
    t.arity = arity;
    t.task = terms_.list(ts);
    return t;
  }
  // The subtasks of `:subtasks` and its kin: (), one subtask, or (and subtask...).
  TaskTree subtasks(const NodeRef& n, bool ordered) {
    TaskTree list;
    list.pos = n.pos();
    list.ordered = ordered;
    if (n.is_list() && n.size() == 0) return list;
    if (!n.is_list()) expected(n, "a list of subtasks");
    std::vector<NodeRef> members;
    if (n[0].is_symbol("and")) {
      auto items = list_of(n, "a list of subtasks");
      members.assign(items.begin() + 1, items.end());
    } else {
      members.push_back(n);
    }
    for (const NodeRef& m : members) {
      SymbolId id;
      list.children.push_back(subtask(m, &id));
      if (id != kNoLabel && std::find(list.ids.begin(), list.ids.end(), id) != list.ids.end()) fail(m[0], "duplicate subtask id '" + text_of(id) + "'");
      list.ids.push_back(id);
      id_nodes_.push_back(m);
    }
    return list;
  }
  // Applies `:ordering` to the (unordered) list: a chain becomes an ordered list in the
  // chain's order, anything else a partial order.
  void ordering(const NodeRef& n, TaskTree& list) {
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    auto index_of = [&](const NodeRef& idn) {
      SymbolId id = name(idn, "a subtask id");
      for (uint32_t k = 0; k < list.ids.size(); ++k)
        if (list.ids[k] == id) return k;
      fail(idn, "unknown subtask id '" + text_of(id) + "'");
    };
    auto constraint = [&](const NodeRef& c) {
      auto items = list_of(c, "an ordering constraint '(< id1 id2)'");
      // `(t1 < t2)`, the infix form several competition problems use, read as `(< t1 t2)`.
      if (items.size() == 3 && !(items[0].is_symbol("<") || items[0].is_symbol(">")) && (items[1].is_symbol("<") || items[1].is_symbol(">")))
        std::swap(items[0], items[1]);
      if (items.empty() || !(items[0].is_symbol("<") || items[0].is_symbol(">"))) expected(c.size() ? items[0] : c, "an ordering constraint '(< id1 id2)'");
      if (items.size() != 3) fail(items[0], "expected 2 subtask ids after '" + std::string(items[0].text()) + "', found " + std::to_string(items.size() - 1));
      uint32_t a = index_of(items[1]), b = index_of(items[2]);
      if (items[0].is_symbol(">")) std::swap(a, b);
      if (a == b) fail(items[1], "subtask '" + text_of(list.ids[a]) + "' cannot precede itself");
      edges.emplace_back(a, b);
    };
    if (n.is_list() && n.size() == 0) return;
    if (!n.is_list()) expected(n, "ordering constraints");
    if (n[0].is_symbol("and")) {
      auto items = list_of(n, "ordering constraints");
      for (std::size_t i = 1; i < items.size(); ++i) constraint(items[i]);
    } else {
      constraint(n);
    }
    if (edges.empty()) return;
    const uint32_t count = static_cast<uint32_t>(list.children.size());
    std::vector<std::vector<uint32_t>> preds(count);
    for (auto [a, b] : edges)
      if (std::find(preds[b].begin(), preds[b].end(), a) == preds[b].end()) preds[b].push_back(a);
    // Kahn's algorithm: a cycle is an error; a single choice at every step is a chain.
    std::vector<uint32_t> indegree(count, 0), order;
    for (uint32_t b = 0; b < count; ++b) indegree[b] = static_cast<uint32_t>(preds[b].size());
    bool chain = true;
    std::vector<bool> placed(count, false);
    while (order.size() < count) {
      std::vector<uint32_t> ready;
      for (uint32_t k = 0; k < count; ++k)
        if (!placed[k] && indegree[k] == 0) ready.push_back(k);
      if (ready.empty()) fail(n, "the ordering constraints form a cycle");
      if (ready.size() > 1) chain = false;
      uint32_t k = ready.front();
      placed[k] = true;
      order.push_back(k);
      for (uint32_t b = 0; b < count; ++b)
        if (std::find(preds[b].begin(), preds[b].end(), k) != preds[b].end()) --indegree[b];
    }
    if (chain) {
      TaskTree sorted = list;
      sorted.children.clear();
      sorted.ids.clear();
      for (uint32_t k : order) {
        sorted.children.push_back(list.children[k]);
        sorted.ids.push_back(list.ids[k]);
      }
      sorted.ordered = true;
      list = std::move(sorted);
      return;
    }
    list.predecessors = std::move(preds);
  }
  // Reads the task network keywords of a method or :htn from `fields`.
  struct NetworkFields {
    const NodeRef* subtasks = nullptr;
    bool ordered = false;
    const NodeRef* ordering = nullptr;
    const NodeRef* constraints = nullptr;
  };
  bool network_field(const NodeRef& key, const NodeRef& value, NetworkFields& f) {
    if (key.is_symbol(":subtasks") || key.is_symbol(":tasks") || key.is_symbol(":ordered-subtasks") || key.is_symbol(":ordered-tasks")) {
      if (f.subtasks) fail(key, "a second list of subtasks ('" + std::string(key.text()) + "')");
      f.subtasks = &value;
      f.ordered = key.is_symbol(":ordered-subtasks") || key.is_symbol(":ordered-tasks");
      return true;
    }
    if (key.is_symbol(":ordering")) {
      f.ordering = &value;
      return true;
    }
    if (key.is_symbol(":constraints")) {
      f.constraints = &value;
      return true;
    }
    return false;
  }
  TaskTree network(const NetworkFields& f, const NodeRef& owner) {
    id_nodes_.clear();
    TaskTree list;
    list.pos = owner.pos();
    if (f.subtasks) list = subtasks(*f.subtasks, f.ordered);
    if (list.children.size() <= 1) list.ordered = true;
    if (f.ordering) {
      if (f.ordered && !(f.ordering->is_list() && f.ordering->size() == 0))
        fail(*f.ordering, "':ordering' with ordered subtasks: the subtasks are ordered already");
      ordering(*f.ordering, list);
    }
    return list;
  }

  // Collects the variable indices in a term or expression.
  void term_vars(TermId t, std::vector<uint32_t>& out) const {
    switch (terms_.kind(t)) {
      case TermKind::VAR: out.push_back(terms_.node(t).a); return;
      case TermKind::CONS:
        term_vars(terms_.head(t), out);
        term_vars(terms_.tail(t), out);
        return;
      case TermKind::CALL: term_vars(terms_.node(t).b, out); return;
      default: return;
    }
  }
  void expr_vars(const Expr& e, std::vector<uint32_t>& out) const {
    if (e.kind == ExprKind::ATOM || e.kind == ExprKind::CALL || e.kind == ExprKind::VAR_ATOM) term_vars(e.term, out);
    for (const auto& c : e.children) expr_vars(c, out);
  }

  // The precondition of a method or action: the type tests of its parameters placed
  // where each is cheapest and still right. A parameter the task head binds is tested
  // first; one a positive atom of the precondition binds is tested right after that
  // atom; one that first appears anywhere else (under not, or, =, a quantifier) is
  // enumerated over its type just before; one that appears only in the subtasks is
  // enumerated at the end.
  Precondition typed_precondition(const std::vector<std::pair<uint32_t, Typed>>& params, const std::vector<uint32_t>& head_vars, std::vector<Expr> conjuncts,
                                  const std::vector<uint32_t>& used_elsewhere, const diag::SourcePos& pos) {
    std::vector<Expr> out;
    std::vector<std::size_t> pending;
    const SymbolId object = object_type();
    for (std::size_t k = 0; k < params.size(); ++k) {
      const auto& [var, typed] = params[k];
      if (std::find(head_vars.begin(), head_vars.end(), var) != head_vars.end()) {
        if (!(typed.types.size() == 1 && typed.types[0] == object)) out.push_back(type_test(var, typed.types, typed.node.pos()));
      } else {
        pending.push_back(k);
      }
    }
    auto take = [&](const std::vector<uint32_t>& vars, std::vector<Expr>& into) {
      for (auto it = pending.begin(); it != pending.end();) {
        const auto& [var, typed] = params[*it];
        if (std::find(vars.begin(), vars.end(), var) != vars.end()) {
          into.push_back(type_test(var, typed.types, typed.node.pos()));
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
    };
    for (auto& c : conjuncts) {
      std::vector<uint32_t> vars;
      expr_vars(c, vars);
      if (c.kind == ExprKind::ATOM) {
        out.push_back(std::move(c));
        take(vars, out);
      } else {
        take(vars, out);
        out.push_back(std::move(c));
      }
    }
    take(used_elsewhere, out);
    // A parameter used nowhere: some object of its type must exist.
    for (std::size_t k : pending) {
      const auto& [var, typed] = params[k];
      Expr inner;
      inner.kind = ExprKind::NOT;
      inner.pos = pos;
      inner.children.push_back(type_test(var, typed.types, typed.node.pos()));
      Expr e;
      e.kind = ExprKind::NOT;
      e.pos = pos;
      e.children.push_back(std::move(inner));
      out.push_back(std::move(e));
    }
    Precondition p;
    p.pos = pos;
    p.expr = conjunction(std::move(out), pos);
    return p;
  }
  static void append_conjuncts(Expr e, std::vector<Expr>& out) {
    if (e.kind == ExprKind::AND) {
      for (auto& c : e.children) append_conjuncts(std::move(c), out);
      return;
    }
    out.push_back(std::move(e));
  }

  // Keyword/value pairs after a definition's name.
  std::vector<std::pair<NodeRef, NodeRef>> fields(const NodeRef& n, const std::vector<NodeRef>& items, std::size_t first) {
    std::vector<std::pair<NodeRef, NodeRef>> out;
    for (std::size_t i = first; i < items.size(); i += 2) {
      if (!is_keyword(items[i])) expected(items[i], "a keyword such as ':parameters'");
      if (i + 1 >= items.size()) missing(n, "a value after '" + std::string(items[i].text()) + "'");
      out.emplace_back(items[i], items[i + 1]);
    }
    return out;
  }
  std::vector<std::pair<uint32_t, Typed>> parameters(const NodeRef& list) {
    std::vector<std::pair<uint32_t, Typed>> out;
    for (const Typed& t : typed_list(list, true, "parameters")) {
      std::string v = t.node.folded().substr(1);
      if (std::find(scope_.begin(), scope_.end(), v) != scope_.end()) fail(t.node, "parameter '" + std::string(t.node.text()) + "' is declared twice");
      out.emplace_back(declare(t.node), t);
    }
    return out;
  }

  // ---- domain sections -------------------------------------------------------------------
  void requirements(const NodeRef& section, const std::vector<NodeRef>& items) {
    std::vector<std::string> unsupported;
    for (std::size_t i = 1; i < items.size(); ++i) {
      if (!is_keyword(items[i])) expected(items[i], "a requirement such as ':typing'");
      std::string r = items[i].folded();
      info_.requirements.push_back(r);
      if (!supported_requirements().count(r)) unsupported.push_back(r);
    }
    if (unsupported.empty()) return;
    std::string names;
    for (const auto& r : unsupported) names += (names.empty() ? "'" : ", '") + r + "'";
    for (std::size_t i = 1; i < items.size(); ++i)
      if (items[i].folded() == unsupported.front())
        fail(items[i], "unsupported requirement" + std::string(unsupported.size() > 1 ? "s " : " ") + names + " (chop reads HDDL's hierarchy, typing, equality, " +
                           "negative, disjunctive and quantified preconditions and conditional effects)");
    (void)section;
  }
  void types(const NodeRef& section) {
    declaring_types_ = true;
    // The section's members after the keyword, read as a typed list.
    auto items = section.children();
    std::vector<Typed> declared;
    std::size_t untyped_from = 0;
    for (std::size_t i = 1; i < items.size(); ++i) {
      if (items[i].is_symbol("-")) {
        if (untyped_from == declared.size()) fail(items[i], "expected a type name before '-', found '-'");
        if (i + 1 >= items.size()) missing(section, "a type after '-'");
        auto parents = type_ref(items[++i]);
        for (std::size_t k = untyped_from; k < declared.size(); ++k) declared[k].types = parents;
        untyped_from = declared.size();
        continue;
      }
      if (!is_plain_name(items[i])) expected(items[i], "a type name");
      declared.push_back(Typed{items[i], {}});
    }
    declaring_types_ = false;
    for (const Typed& t : declared) {
      SymbolId s = intern(t.node);
      if (!info_.type_parents.count(s)) info_.types.push_back(s);
      auto& parents = info_.type_parents[s];
      for (SymbolId p : t.types)
        if (p != s && std::find(parents.begin(), parents.end(), p) == parents.end()) parents.push_back(p);
    }
    // Parents named only as parents are types too.
    for (const Typed& t : declared)
      for (SymbolId p : t.types)
        if (p != object_type() && !info_.type_parents.count(p)) {
          info_.types.push_back(p);
          info_.type_parents[p];
        }
  }
  void predicates(const std::vector<NodeRef>& items) {
    for (std::size_t i = 1; i < items.size(); ++i) {
      auto parts = list_of(items[i], "a predicate '(name ?args...)'");
      if (parts.empty()) expected(items[i], "a predicate '(name ?args...)'");
      SymbolId p = name(parts[0], "a predicate name");
      auto typed = typed_args(items[i], parts);
      info_.predicate_arity[p] = static_cast<uint32_t>(typed);
      declaration_nodes_.emplace(p, parts[0]);
    }
  }
  // Counts `?a ?b - t` after a declaration's name, checking the types; `types_out`
  // gets each argument's types (object when untyped).
  std::size_t typed_args(const NodeRef& decl, const std::vector<NodeRef>& parts, std::vector<std::vector<SymbolId>>* types_out = nullptr) {
    std::vector<std::vector<SymbolId>> types;
    std::size_t untyped_from = 0;
    for (std::size_t k = 1; k < parts.size(); ++k) {
      if (auto attached = attached_type(parts[k])) {
        for (std::size_t j = untyped_from; j < types.size(); ++j) types[j] = *attached;
        untyped_from = types.size();
        continue;
      }
      if (parts[k].is_symbol("-")) {
        if (k + 1 >= parts.size()) missing(decl, "a type after '-'");
        auto t = type_ref(parts[++k]);
        for (std::size_t j = untyped_from; j < types.size(); ++j) types[j] = t;
        untyped_from = types.size();
        continue;
      }
      if (!is_variable(parts[k])) expected(parts[k], "a variable '?name'");
      types.push_back({object_type()});
    }
    const std::size_t count = types.size();
    if (types_out) *types_out = std::move(types);
    return count;
  }
  void tasks(const std::vector<NodeRef>& items) {
    for (std::size_t i = 1; i < items.size(); ++i) {
      auto parts = list_of(items[i], "a task '(name ?args...)'");
      if (parts.empty()) expected(items[i], "a task '(name ?args...)'");
      SymbolId t = declared_name(parts[0], "a task name");
      if (info_.task_arity.count(t)) fail(parts[0], "task '" + text_of(t) + "' is declared twice");
      info_.task_arity[t] = static_cast<uint32_t>(typed_args(items[i], parts, &info_.parameter_types[t]));
    }
  }

  // `(:task name :parameters (?a - t ...))`, the form the competition's domains use;
  // `(:tasks (name ?a - t) ...)` above is the other.
  void task(const NodeRef& n, const std::vector<NodeRef>& parts) {
    if (parts.size() < 2) missing(n, "a task name");
    SymbolId t = declared_name(parts[1], "a task name");
    if (info_.task_arity.count(t)) fail(parts[1], "task '" + text_of(t) + "' is declared twice");
    std::size_t arity = 0;
    for (const auto& [key, value] : fields(n, parts, 2)) {
      if (!key.is_symbol(":parameters")) fail(key, "expected ':parameters', found keyword '" + std::string(key.text()) + "'");
      std::vector<NodeRef> decl{parts[1]};  // typed_args reads from the second member
      for (const auto& p : list_of(value, "a parameter list '(?x - type ...)'")) decl.push_back(p);
      arity = typed_args(value, decl, &info_.parameter_types[t]);
    }
    info_.parameter_types[t];  // no :parameters: none
    info_.task_arity[t] = static_cast<uint32_t>(arity);
    declaration_nodes_.emplace(t, parts[1]);
  }

  void action(const NodeRef& n, const std::vector<NodeRef>& items) {
    Operator op;
    op.pos = n.pos();
    SymbolId written = intern(items[1]);
    op.name = info_.action_symbol.at(written);
    Context c(*this, "in action '" + text_of(written) + "'");
    vars_ = &op.vars;
    scope_.clear();
    std::vector<std::pair<uint32_t, Typed>> params;
    const NodeRef* pre = nullptr;
    const NodeRef* eff = nullptr;
    const auto keyed = fields(n, items, 2);  // kept: the pointers below point into it
    for (const auto& [key, value] : keyed) {
      if (key.is_symbol(":parameters")) params = parameters(value);
      else if (key.is_symbol(":precondition")) pre = &value;
      else if (key.is_symbol(":effect")) eff = &value;
      else fail(key, "expected ':parameters', ':precondition' or ':effect', found keyword '" + std::string(key.text()) + "'");
    }
    std::vector<TermId> head{terms_.symbol(op.name)};
    std::vector<uint32_t> head_vars;
    auto& types = info_.parameter_types[op.name];
    types.clear();
    for (auto& [v, t] : params) {
      head.push_back(terms_.var(v));
      head_vars.push_back(v);
      types.push_back(t.types);
    }
    op.head = terms_.list(head);
    op.arity = static_cast<uint32_t>(params.size());
    std::vector<Expr> conjuncts;
    if (pre) append_conjuncts(expr(*pre), conjuncts);
    op.pre = typed_precondition(params, head_vars, std::move(conjuncts), {}, pre ? pre->pos() : n.pos());
    if (eff) effects(*eff, op);
    op.cost = terms_.number(1.0);
    vars_ = nullptr;
    auto& d = model_.domain;
    d.operators_by_name[op.name].push_back(static_cast<uint32_t>(d.operators.size()));
    d.operators.push_back(std::move(op));
  }

  // Adds to every method's precondition the conditions below it that hold when it is
  // applied (lang/hddl_pullup.h): parameters only the subtasks name are then bound from
  // the state (Satellite's do_mission names neither the satellite nor the instrument),
  // and a decomposition whose subtasks could not complete is cut where it starts.
  void pull_up() {
    auto& d = model_.domain;
    std::vector<std::vector<Expr>> own(d.methods.size());
    for (const auto& draft : drafts_) own[draft.method] = draft.conjuncts;
    const std::vector<PulledConditions> pulled = pull_up_conditions(d, terms_, own);
    for (const auto& draft : drafts_) {
      MethodBranch& b = d.methods[draft.method].branches.front();
      auto with = [&](const std::vector<Expr>& more) {
        std::vector<Expr> conjuncts = draft.conjuncts;
        conjuncts.insert(conjuncts.end(), more.begin(), more.end());
        conjuncts = cheapest_order(std::move(conjuncts), draft.head_vars, terms_);
        return typed_precondition(draft.params, draft.head_vars, std::move(conjuncts), draft.subtask_vars, draft.pos);
      };
      const PulledConditions& p = pulled[draft.method];
      b.pre = with(p.anywhere);
      if (p.in_order.size() != p.anywhere.size()) b.pre_in_order = with(p.in_order);
    }
  }

  void method(const NodeRef& n, const std::vector<NodeRef>& items) {
    Method m;
    m.pos = n.pos();
    SymbolId label = declared_name(items[1], "a method name");
    if (!method_names_.insert(label).second) fail(items[1], "method '" + text_of(label) + "' is defined twice");
    Context c(*this, "in method '" + text_of(label) + "'");
    vars_ = &m.vars;
    scope_.clear();
    std::vector<std::pair<uint32_t, Typed>> params;
    const NodeRef* task = nullptr;
    const NodeRef* pre = nullptr;
    NetworkFields net;
    const auto keyed = fields(n, items, 2);  // kept: the pointers below point into it
    for (const auto& [key, value] : keyed) {
      if (key.is_symbol(":parameters")) params = parameters(value);
      else if (key.is_symbol(":task")) task = &value;
      else if (key.is_symbol(":precondition")) pre = &value;
      else if (!network_field(key, value, net))
        fail(key, "expected ':parameters', ':task', ':precondition', ':subtasks', ':ordered-subtasks', ':ordering' or ':constraints', found keyword '" +
                      std::string(key.text()) + "'");
    }
    if (!task) missing(n, "':task' and the task this method decomposes");
    auto head_items = list_of(*task, "a task '(name args...)'");
    if (head_items.empty()) expected(*task, "a task '(name args...)'");
    SymbolId task_name = name(head_items[0], "a task name");
    auto arity = info_.task_arity.find(task_name);
    if (arity == info_.task_arity.end()) {
      if (info_.action_symbol.count(task_name)) fail(head_items[0], "expected a compound task, found action '" + text_of(task_name) + "'");
      fail(head_items[0], "unknown task '" + text_of(task_name) + "' (not in ':tasks')");
    }
    if (head_items.size() - 1 != arity->second)
      fail(head_items[0], "task '" + text_of(task_name) + "' takes " + std::to_string(arity->second) + " argument" + (arity->second == 1 ? "" : "s") + ", found " +
                              std::to_string(head_items.size() - 1));
    std::vector<TermId> head{terms_.symbol(task_name)};
    for (std::size_t i = 1; i < head_items.size(); ++i) head.push_back(term(head_items[i]));
    m.name = task_name;
    m.head = terms_.list(head);
    m.arity = arity->second;
    std::vector<uint32_t> head_vars;
    term_vars(m.head, head_vars);

    MethodBranch b;
    b.label = label;
    b.pos = n.pos();
    b.tasks = network(net, n);
    std::vector<uint32_t> subtask_vars;
    for (const auto& t : b.tasks.children) term_vars(t.task, subtask_vars);
    std::vector<Expr> conjuncts;
    if (pre) append_conjuncts(expr(*pre), conjuncts);
    if (net.constraints) append_conjuncts(expr(*net.constraints), conjuncts);
    const diag::SourcePos pre_pos = pre ? pre->pos() : n.pos();
    // The conditions pulled up from the subtasks join once every method is read
    // (pull_up_conditions, at the end of the domain).
    b.pre = typed_precondition(params, head_vars, conjuncts, subtask_vars, pre_pos);
    info_.method_preconditions.resize(model_.domain.methods.size());
    info_.method_preconditions.push_back(b.pre);
    drafts_.push_back(MethodDraft{static_cast<uint32_t>(model_.domain.methods.size()), params, head_vars, std::move(conjuncts), subtask_vars, pre_pos});
    m.branches.push_back(std::move(b));
    vars_ = nullptr;
    auto& d = model_.domain;
    d.methods_by_name[m.name].push_back(static_cast<uint32_t>(d.methods.size()));
    d.methods.push_back(std::move(m));
  }

  // An initial task network with parameters: its variables are bound as a method's
  // are, so it becomes the one method `__top_method` of an artificial task `__top`
  // (the competition's own convention, which its verifier and `chop validate` accept),
  // and the problem's network is that one task.
  TaskTree top_network(const NodeRef& params_node, const NetworkFields& net, const NodeRef& htn) {
    auto& d = model_.domain;
    const SymbolId top = terms_.symbols().intern("__top");
    if (info_.task_arity.count(top) || info_.action_symbol.count(top))
      fail(params_node, "':htn' with ':parameters' needs the task name '__top', which the domain or an earlier problem uses");
    Method m;
    m.pos = htn.pos();
    m.name = top;
    m.head = terms_.list({terms_.symbol(top)});
    m.arity = 0;
    vars_ = &m.vars;
    scope_.clear();
    auto params = parameters(params_node);
    MethodBranch b;
    b.label = terms_.symbols().intern("__top_method");
    b.pos = htn.pos();
    b.tasks = network(net, htn);
    std::vector<uint32_t> subtask_vars;
    for (const auto& t : b.tasks.children) term_vars(t.task, subtask_vars);
    std::vector<Expr> conjuncts;
    if (net.constraints) append_conjuncts(expr(*net.constraints), conjuncts);
    b.pre = typed_precondition(params, {}, std::move(conjuncts), subtask_vars, params_node.pos());
    info_.method_preconditions.resize(d.methods.size());
    info_.method_preconditions.push_back(b.pre);
    m.branches.push_back(std::move(b));
    info_.task_arity[top] = 0;
    info_.parameter_types[top];
    d.methods_by_name[top].push_back(static_cast<uint32_t>(d.methods.size()));
    d.methods.push_back(std::move(m));
    TaskTree root;
    root.pos = htn.pos();
    TaskTree task;
    task.is_atom = true;
    task.name = top;
    task.task = d.methods.back().head;
    task.pos = htn.pos();
    root.children.push_back(std::move(task));
    root.ids.push_back(kNoLabel);
    return root;
  }

  // The type predicates: a type's own name, unless a predicate has it.
  void name_type_predicates() {
    std::vector<SymbolId> all = info_.types;
    all.push_back(object_type());
    for (SymbolId t : all) {
      std::string base = text_of(t);
      std::string p = base;
      for (int k = 0; info_.predicate_arity.count(terms_.symbols().intern(p)); ++k) p = "type-" + base + (k ? "-" + std::to_string(k) : "");
      info_.type_predicate[t] = terms_.symbols().intern(p);
    }
  }
  // Type atoms of `object` for its type and every supertype, once each.
  void add_type_atoms(SymbolId object, SymbolId type, ProblemPart& part, std::unordered_set<TermId>& seen) {
    for (SymbolId t : ancestors(type)) {
      TermId a = type_atom(t, terms_.symbol(object));
      if (seen.insert(a).second) {
        part.atoms.push_back(a);
        part.atom_offsets.push_back(0);
      }
    }
  }

  // The single form `(define (kind name) ...)`.
  std::vector<NodeRef> define_form(const sexpr::Tree& tree, const char* kind, SymbolId* name_out, NodeRef* form_out) {
    auto forms = tree.forms();
    if (forms.empty())
      fail_at(diag::SourcePos{tree.file(), static_cast<uint32_t>(tree.file()->text().size())}, std::string("expected '(define (") + kind + " ...) ...)', found end of file");
    if (forms.size() > 1) fail(forms[1], "expected end of file after the 'define' form, found " + forms[1].describe());
    const NodeRef& f = forms[0];
    auto items = list_of(f, "'(define ...)'");
    if (items.empty() || !items[0].is_symbol("define")) expected(items.empty() ? f : items[0], "'define'");
    if (items.size() < 2) missing(f, std::string("'(") + kind + " name)'");
    auto head = list_of(items[1], std::string("'(") + kind + " name)'");
    if (head.empty() || !head[0].is_symbol(kind)) expected(head.empty() ? items[1] : head[0], std::string("'") + kind + "'");
    if (head.size() < 2) missing(items[1], std::string("a ") + kind + " name");
    if (head.size() > 2) fail(head[2], "unexpected " + head[2].describe() + " after the " + kind + " name");
    *name_out = name(head[1], kind == std::string("domain") ? "a domain name" : "a problem name");
    *form_out = f;
    for (std::size_t i = 2; i < items.size(); ++i) {
      auto parts = list_of(items[i], "a section such as '(:requirements ...)'");
      if (parts.empty() || !is_keyword(parts[0])) expected(parts.empty() ? items[i] : parts[0], "a section keyword such as ':requirements'");
    }
    return items;
  }

  Model& model_;
  TermStore& terms_;
  HddlInfo& info_;
  diag::DiagnosticSink& sink_;
  VarTable* vars_ = nullptr;
  std::vector<std::string> scope_;  // names of the variables declared where the reading is
  std::vector<std::string> context_;
  std::string ground_where_ = "here";
  bool declaring_types_ = false;
  std::unordered_map<SymbolId, uint32_t> action_arity_;
  std::unordered_map<SymbolId, NodeRef> declaration_nodes_;
  std::unordered_set<SymbolId> method_names_;
  std::vector<NodeRef> id_nodes_;
  // What a method's precondition is made of, kept until every method is read.
  struct MethodDraft {
    uint32_t method;
    std::vector<std::pair<uint32_t, Typed>> params;
    std::vector<uint32_t> head_vars;
    std::vector<Expr> conjuncts;  // its own precondition and constraints
    std::vector<uint32_t> subtask_vars;
    diag::SourcePos pos;
  };
  std::vector<MethodDraft> drafts_;
};

void HddlBuilder::domain(const sexpr::Tree& tree) {
  SymbolId dname;
  NodeRef form(&tree, 0);
  auto items = define_form(tree, "domain", &dname, &form);
  auto& d = model_.domain;
  d.language = Language::HDDL;
  d.name = text_of(dname);
  d.pos = form.pos();
  Context c(*this, "in domain '" + d.name + "'");
  // Declarations first, so that methods may name actions defined after them.
  bool seen_types = false;
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    const NodeRef& key = parts[0];
    if (key.is_symbol(":requirements")) requirements(items[i], parts);
    else if (key.is_symbol(":types")) {
      if (seen_types) fail(key, "a second ':types' section");
      seen_types = true;
      types(items[i]);
    }
  }
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    const NodeRef& key = parts[0];
    if (key.is_symbol(":predicates")) predicates(parts);
    else if (key.is_symbol(":tasks")) tasks(parts);
    else if (key.is_symbol(":task")) task(items[i], parts);
    else if (key.is_symbol(":action")) {
      if (parts.size() < 2) missing(items[i], "an action name");
      SymbolId a = declared_name(parts[1], "an action name");
      if (info_.action_symbol.count(a)) fail(parts[1], "action '" + text_of(a) + "' is defined twice");
      info_.action_symbol[a] = terms_.symbols().intern("!" + text_of(a));
      // Arity from the :parameters field, read again (checked) when the action is built.
      uint32_t arity = 0;
      for (std::size_t k = 2; k + 1 < parts.size(); k += 2)
        if (parts[k].is_symbol(":parameters") && parts[k + 1].is_list())
          for (const auto& p : parts[k + 1].children())
            if (is_variable(p)) ++arity;
      action_arity_[a] = arity;
    } else if (!key.is_symbol(":requirements") && !key.is_symbol(":types") && !key.is_symbol(":constants") && !key.is_symbol(":method")) {
      if (key.is_symbol(":functions")) fail(key, "':functions' (numeric fluents) is not supported");
      fail(key, "expected ':requirements', ':types', ':constants', ':predicates', ':task', ':tasks', ':method' or ':action', found keyword '" + std::string(key.text()) + "'");
    }
  }
  for (auto& [t, n] : info_.task_arity)
    if (info_.action_symbol.count(t)) fail(declaration_nodes_.count(t) ? declaration_nodes_.at(t) : form, "'" + text_of(t) + "' is both a task and an action");
  name_type_predicates();
  // :constants: the section's members after the keyword.
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    if (!parts[0].is_symbol(":constants")) continue;
    std::vector<NodeRef> members(parts.begin() + 1, parts.end());
    std::size_t untyped_from = info_.constants.size();
    for (std::size_t k = 0; k < members.size(); ++k) {
      if (members[k].is_symbol("-")) {
        if (k + 1 >= members.size()) missing(items[i], "a type after '-'");
        auto types = type_ref(members[++k]);
        if (types.size() != 1) fail(members[k], "expected one type for a constant, found '(either ...)'");
        for (std::size_t j = untyped_from; j < info_.constants.size(); ++j) info_.constants[j].second = types[0];
        untyped_from = info_.constants.size();
        continue;
      }
      info_.constants.emplace_back(declared_name(members[k], "a constant name"), object_type());
    }
  }
  // Actions before methods (each kept in file order), so that a method can read the
  // preconditions of the actions among its subtasks.
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    if (parts[0].is_symbol(":action")) action(items[i], parts);
  }
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    if (parts[0].is_symbol(":method")) {
      if (parts.size() < 2) missing(items[i], "a method name");
      method(items[i], parts);
    }
  }
  pull_up();
}

void HddlBuilder::problem(const sexpr::Tree& tree) {
  SymbolId pname;
  NodeRef form(&tree, 0);
  auto items = define_form(tree, "problem", &pname, &form);
  Problem p;
  p.language = Language::HDDL;
  p.name = text_of(pname);
  p.pos = form.pos();
  p.file = tree.file();
  Context c(*this, "in problem '" + p.name + "'");
  if (model_.domain.language != Language::HDDL) fail(form, "an HDDL problem needs an HDDL domain; the domain loaded is JSHOP2's");
  ProblemPart part;
  part.pos = form.pos();
  std::unordered_set<TermId> seen;
  std::vector<TermId> init;
  std::vector<uint32_t> init_offsets;
  const NodeRef* htn = nullptr;
  bool have_domain = false;
  for (std::size_t i = 2; i < items.size(); ++i) {
    auto parts = items[i].children();
    const NodeRef& key = parts[0];
    if (key.is_symbol(":domain")) {
      if (parts.size() != 2) fail(key, "expected the domain name after ':domain'");
      p.domain_name = text_of(name(parts[1], "the domain name"));
      have_domain = true;
      if (p.domain_name != model_.domain.name)
        sink_.warn(parts[1].pos(), "problem '" + p.name + "' names domain '" + p.domain_name + "', but the domain loaded is '" + model_.domain.name + "'");
    } else if (key.is_symbol(":requirements")) {
      requirements(items[i], parts);
    } else if (key.is_symbol(":objects")) {
      std::vector<NodeRef> members(parts.begin() + 1, parts.end());
      std::vector<SymbolId> untyped;
      for (std::size_t k = 0; k < members.size(); ++k) {
        if (members[k].is_symbol("-")) {
          if (untyped.empty()) fail(members[k], "expected an object name before '-', found '-'");
          if (k + 1 >= members.size()) missing(items[i], "a type after '-'");
          auto types = type_ref(members[++k]);
          if (types.size() != 1) fail(members[k], "expected one type for an object, found '(either ...)'");
          for (SymbolId o : untyped) add_type_atoms(o, types[0], part, seen);
          untyped.clear();
          continue;
        }
        untyped.push_back(declared_name(members[k], "an object name"));
      }
      for (SymbolId o : untyped) add_type_atoms(o, object_type(), part, seen);
    } else if (key.is_symbol(":htn")) {
      if (htn) fail(key, "a second ':htn' section");
      htn = &items[i];
    } else if (key.is_symbol(":init")) {
      vars_ = nullptr;
      ground_where_ = "in ':init'";
      for (std::size_t k = 1; k < parts.size(); ++k) {
        if (parts[k].is_list() && parts[k].size() > 0 && parts[k][0].is_symbol("=")) fail(parts[k][0], "numeric fluents ('=' in ':init') are not supported");
        init.push_back(atom(parts[k], nullptr));
        init_offsets.push_back(parts[k].pos().offset);
      }
    } else if (key.is_symbol(":goal")) {
      if (parts.size() != 2) fail(key, "expected 1 logical expression after ':goal', found " + std::to_string(parts.size() - 1));
      vars_ = &part.goal_vars;
      scope_.clear();
      part.goal = expr(parts[1]);
      vars_ = nullptr;
    } else {
      fail(key, "expected ':domain', ':requirements', ':objects', ':htn', ':init' or ':goal', found keyword '" + std::string(key.text()) + "'");
    }
  }
  if (!have_domain) missing(form, "'(:domain name)'");
  for (auto [object, type] : info_.constants) add_type_atoms(object, type, part, seen);
  // The initial state: :init first, in file order, then the type atoms.
  init.insert(init.end(), part.atoms.begin(), part.atoms.end());
  init_offsets.insert(init_offsets.end(), part.atom_offsets.begin(), part.atom_offsets.end());
  part.atoms = std::move(init);
  part.atom_offsets = std::move(init_offsets);
  if (!htn) missing(form, "the initial task network '(:htn ...)'");
  {
    Context ch(*this, "in ':htn'");
    auto parts = htn->children();
    NetworkFields net;
    VarTable none;
    vars_ = &none;
    scope_.clear();
    const auto keyed = fields(*htn, parts, 1);
    const NodeRef* params = nullptr;
    for (const auto& [key, value] : keyed) {
      if (key.is_symbol(":parameters")) {
        if (!value.is_list()) expected(value, "a parameter list '(?x - type ...)'");
        if (value.size() > 0) params = &value;
      } else if (!network_field(key, value, net)) {
        fail(key, "expected ':parameters', ':subtasks', ':ordered-subtasks', ':ordering' or ':constraints', found keyword '" + std::string(key.text()) + "'");
      }
    }
    if (net.constraints && !(net.constraints->is_list() && net.constraints->size() == 0) && !params)
      fail(*net.constraints, "':constraints' in ':htn' without ':parameters': there is nothing to constrain");
    part.tasks = params ? top_network(*params, net, *htn) : network(net, *htn);
    vars_ = nullptr;
  }
  p.parts.push_back(std::move(part));
  model_.problems.push_back(std::move(p));
}

}  // namespace

void build_hddl_domain(Model& model, const sexpr::Tree& tree, diag::DiagnosticSink& sink) {
  model.terms->symbols().set_case_insensitive();
  HddlBuilder(model, sink).domain(tree);
}
void build_hddl_problem(Model& model, const sexpr::Tree& tree, diag::DiagnosticSink& sink) { HddlBuilder(model, sink).problem(tree); }

}  // namespace chop::lang
