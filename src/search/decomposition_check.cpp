#include "search/decomposition_check.h"

#include <algorithm>
#include <deque>
#include <unordered_map>

#include "lang/printer.h"
#include "logic/engine.h"
#include "search/plan_names.h"
#include "state/state.h"

namespace chop::search {

namespace {

using lang::SymbolId;
using lang::TermId;
using logic::kFreeFrame;
constexpr uint32_t kNoPos = UINT32_MAX;
constexpr uint32_t kNone = UINT32_MAX;
// Matchings kept per decomposition, and combinations of them replayed, before the
// check gives up on an ambiguous plan (the competition's plans have one matching each).
constexpr std::size_t kMaxMatchings = 64;
constexpr std::size_t kMaxReplays = 4096;

// One way to assign a decomposition's listed subtasks to its method's subtasks.
struct Matching {
  std::vector<TermId> values;      // the method's variables (VAR terms where left free)
  std::vector<uint32_t> member_of;  // listed subtask j -> the member of the method's task list
};

class Checker {
public:
  Checker(const lang::Model& model, const lang::Problem& problem, const IpcPlan& plan, const logic::FunctionTable& functions,
          const DecompositionOptions& options, std::vector<diag::Diagnostic>& warnings)
      : model_(model),
        info_(model.domain.hddl),
        plan_(plan),
        terms_(*model.terms),
        state_(terms_),
        engine_(model.domain, terms_, functions, state_),
        part_(first_part(problem)),
        names_(model, part_, options.lenient),
        warnings_(warnings) {}

  void run() {
    index_lines();
    const std::vector<uint32_t> roots = root_nodes();
    for (auto& n : nodes_)
      if (!n.artificial) resolve_line(n);
    reach(roots);
    for (uint32_t r : roots) span(r);
    add_root(roots);
    for (uint32_t n = 0; n < nodes_.size(); ++n)
      if (!nodes_[n].artificial && (!nodes_[n].line || !nodes_[n].line->primitive)) find_matchings(n);
    choose(0);
    if (!replayed_ok_) throw diag::InputError(first_failure_);
  }

private:
  struct Node {
    const IpcLine* line = nullptr;  // null: the problem's task network (the root)
    std::vector<uint32_t> kids;     // node indices, as listed
    uint32_t first = kNoPos, last = kNoPos;  // positions of the first and last action below
    bool reached = false;
    bool artificial = false;        // an artificial `__top` line: the root below stands for it
    TermId task = 0;                // the ground task, (!op args) for actions
    const lang::TaskTree* list = nullptr;       // the method's (or the problem's) task list
    const lang::Method* method = nullptr;
    const lang::Precondition* pre = nullptr;    // the method's precondition as written
    std::vector<Matching> matchings;
    uint32_t chosen = 0;
  };

  static const lang::ProblemPart& first_part(const lang::Problem& problem) {
    if (problem.parts.empty()) diag::fail(problem.pos, "the problem has no initial state");
    return problem.parts.front();
  }
  [[noreturn]] void bad(const diag::SourcePos& pos, std::string message) { throw diag::InputError(diag::Diagnostic{diag::Severity::ERROR, pos, std::move(message), {}}); }
  void warn(const diag::SourcePos& pos, std::string message) { warnings_.push_back(diag::Diagnostic{diag::Severity::WARNING, pos, std::move(message), {}}); }
  std::string text(TermId t) const {
    std::string s = lang::term_text(terms_, t);
    if (s.size() > 1 && s[1] == '!') s.erase(1, 1);
    return s;
  }
  std::string written(const IpcLine& l) const {
    std::string s;
    for (const auto& w : l.words) s += (s.empty() ? "" : " ") + w.text;
    return "(" + s + ")";
  }
  std::string line_name(uint32_t n) const { return nodes_[n].line ? "task " + std::to_string(nodes_[n].line->id) : std::string("the root tasks"); }

  // ---- the lines --------------------------------------------------------------------------
  void index_lines() {
    for (const auto& l : plan_.actions) add_line(l);
    for (const auto& l : plan_.decompositions) add_line(l);
    for (auto& n : nodes_)
      for (uint32_t id : n.line->children) {
        auto it = by_id_.find(id);
        if (it == by_id_.end()) bad(n.line->pos, "task id " + std::to_string(id) + " is not defined by any line");
        if (id == n.line->id) bad(n.line->pos, "task " + std::to_string(id) + " lists itself as a subtask");
        n.kids.push_back(it->second);
      }
  }
  void add_line(const IpcLine& l) {
    if (by_id_.count(l.id)) bad(l.pos, "task id " + std::to_string(l.id) + " is defined twice");
    by_id_[l.id] = static_cast<uint32_t>(nodes_.size());
    Node n;
    n.line = &l;
    nodes_.push_back(std::move(n));
  }

  // The task and objects a line names, as declared; its arguments of their parameters' types.
  void resolve_line(Node& n) {
    const IpcLine& l = *n.line;
    const IpcWord& head = l.words.front();
    PlanNames::Found f = names_.task(head.text, l.primitive);
    if (!f.ok()) {
      if (f.near != lang::kNoLabel)
        bad(head.pos, std::string(l.primitive ? "action" : "task") + " '" + head.text + "' is not declared: the domain writes '" + names_.spelling(f.near) +
                          "' (names are compared as written; --lenient ignores letter case and reads '_' as '-')");
      if (names_.is_other_kind(head.text, l.primitive))
        bad(head.pos, "'" + head.text + "' is " + (l.primitive ? "a compound task, listed among the actions" : "an action, listed among the decompositions"));
      bad(head.pos, std::string("unknown ") + (l.primitive ? "action" : "task") + " '" + head.text + "'");
    }
    if (names_.spelling(f.symbol) != head.text)
      warn(head.pos, "'" + head.text + "' read as '" + names_.spelling(f.symbol) + "' (lenient)");
    const SymbolId symbol = l.primitive ? info_.action_symbol.at(f.symbol) : f.symbol;
    auto types_it = info_.parameter_types.find(symbol);
    static const std::vector<std::vector<SymbolId>> none;
    const auto& types = types_it == info_.parameter_types.end() ? none : types_it->second;
    std::size_t given = l.words.size() - 1;
    if (given > types.size()) {
      warn(l.words[types.size() + 1].pos, "'" + head.text + "' takes " + std::to_string(types.size()) + " argument" + (types.size() == 1 ? "" : "s") + ", the line gives " +
                                              std::to_string(given) + "; the rest are ignored, as the competition's verifier ignores them");
      given = types.size();
    }
    if (given < types.size())
      bad(head.pos, "'" + head.text + "' takes " + std::to_string(types.size()) + " argument" + (types.size() == 1 ? "" : "s") + ", the line gives " + std::to_string(given));
    std::vector<TermId> items{terms_.symbol(symbol)};
    for (std::size_t k = 0; k < given; ++k) {
      const IpcWord& w = l.words[k + 1];
      PlanNames::Found o = names_.object(w.text);
      if (!o.ok()) {
        if (o.near != lang::kNoLabel)
          bad(w.pos, "object '" + w.text + "' is not declared: the problem writes '" + names_.spelling(o.near) +
                         "' (names are compared as written; --lenient ignores letter case and reads '_' as '-')");
        bad(w.pos, "unknown object '" + w.text + "'");
      }
      if (names_.spelling(o.symbol) != w.text) warn(w.pos, "'" + w.text + "' read as '" + names_.spelling(o.symbol) + "' (lenient)");
      if (!names_.has_type(o.symbol, types[k])) {
        std::string want;
        for (SymbolId t : types[k]) want += (want.empty() ? "'" : " or '") + model_.name(t) + "'";
        bad(w.pos, "argument " + std::to_string(k + 1) + " of '" + head.text + "' must be of type " + want + ", and '" + w.text + "' is not");
      }
      items.push_back(terms_.symbol(o.symbol));
    }
    n.task = terms_.list(items);
  }

  // The root ids; an artificial `__top` task stands for its subtasks, unless `__top` is
  // the problem's own network (an `:htn` with parameters reads as one, with its method).
  std::vector<uint32_t> root_nodes() {
    std::vector<uint32_t> roots;
    for (uint32_t id : plan_.roots) {
      auto it = by_id_.find(id);
      if (it == by_id_.end()) bad(plan_.root_pos, "root task id " + std::to_string(id) + " is not defined by any line");
      roots.push_back(it->second);
    }
    if (roots.size() == 1 && !nodes_[roots[0]].line->primitive && nodes_[roots[0]].line->words.front().text == "__top" && !top_is_declared()) {
      Node& top = nodes_[roots[0]];
      if (top.line->method.text != "__top_method") bad(top.line->pos, "the artificial task '__top' must be decomposed by '__top_method'");
      top.reached = true;
      top.artificial = true;  // the root node added below stands for the problem's network
      return top.kids;
    }
    return roots;
  }
  bool top_is_declared() const {
    for (const auto& [name, ids] : model_.domain.methods_by_name)
      if (model_.name(name) == "__top") return true;
    return false;
  }
  // Every line is reached from the roots exactly once.
  void reach(const std::vector<uint32_t>& roots) {
    // Breadth first, so that a task listed twice is reported where it is listed again.
    std::deque<std::pair<uint32_t, const IpcLine*>> todo;  // node, the line that lists it
    for (uint32_t r : roots) todo.emplace_back(r, nullptr);
    while (!todo.empty()) {
      auto [n, from] = todo.front();
      todo.pop_front();
      if (nodes_[n].reached)
        bad(from ? from->pos : plan_.root_pos, "task " + std::to_string(nodes_[n].line->id) + " is listed as a subtask more than once");
      nodes_[n].reached = true;
      for (uint32_t k : nodes_[n].kids) todo.emplace_back(k, nodes_[n].line);
    }
    for (const auto& n : nodes_)
      if (!n.reached) bad(n.line->pos, "task " + std::to_string(n.line->id) + " is not reached from the root tasks");
  }
  void span(uint32_t n) {
    Node& node = nodes_[n];
    if (node.line && node.line->primitive) {
      node.first = node.last = n;  // actions are the first nodes, in plan order
      if (!node.kids.empty()) bad(node.line->pos, "an action has no subtasks");
      return;
    }
    for (uint32_t k : node.kids) {
      span(k);
      const Node& c = nodes_[k];
      if (c.first == kNoPos) continue;
      node.first = node.first == kNoPos ? c.first : std::min(node.first, c.first);
      node.last = node.last == kNoPos ? c.last : std::max(node.last, c.last);
    }
  }
  // The problem's network as one more node, whose method is the problem's task list.
  void add_root(const std::vector<uint32_t>& roots) {
    Node root;
    root.kids = roots;
    root.reached = true;
    root_list_ = part_.tasks;
    if (part_.tasks.is_atom) {
      root_list_ = lang::TaskTree{};
      root_list_.children.push_back(part_.tasks);
    }
    for (const auto& c : root_list_.children)
      if (!c.is_atom) bad(plan_.root_pos, "nested task lists (JSHOP2) cannot be checked in the competition's format");
    if (roots.size() != root_list_.children.size())
      bad(plan_.root_pos, "the problem's task network has " + std::to_string(root_list_.children.size()) + " task" + (root_list_.children.size() == 1 ? "" : "s") +
                              ", the root line lists " + std::to_string(roots.size()));
    root.list = &root_list_;
    root_ = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back(std::move(root));
    for (uint32_t r : roots) span_root(r);
  }
  void span_root(uint32_t r) {
    Node& root = nodes_[root_];
    const Node& c = nodes_[r];
    if (c.first == kNoPos) return;
    root.first = root.first == kNoPos ? c.first : std::min(root.first, c.first);
    root.last = root.last == kNoPos ? c.last : std::max(root.last, c.last);
  }

  // ---- matching subtasks to listed ids ----------------------------------------------------
  // before[k]: the members that must be done before member k (transitively).
  static std::vector<std::vector<bool>> precedence(const lang::TaskTree& list) {
    const std::size_t count = list.children.size();
    std::vector<std::vector<bool>> before(count, std::vector<bool>(count, false));
    for (std::size_t k = 0; k < count; ++k) {
      if (list.ordered)
        for (std::size_t p = 0; p < k; ++p) before[k][p] = true;
      else if (list.partial())
        for (uint32_t p : list.predecessors[k]) before[k][p] = true;
    }
    for (std::size_t m = 0; m < count; ++m)
      for (std::size_t a = 0; a < count; ++a)
        if (before[a][m])
          for (std::size_t b = 0; b < count; ++b)
            if (before[m][b]) before[a][b] = true;
    return before;
  }
  bool precedes(uint32_t a, uint32_t b) const {
    const Node &x = nodes_[a], &y = nodes_[b];
    return x.first == kNoPos || y.first == kNoPos || x.last < y.first;
  }
  // Assigns listed child j onwards to unused members; calls done() on each full match
  // until it returns true. As in the competition's verifier, the listing is itself an
  // order the method allows: a member is listed only after every member it follows.
  template <typename Done>
  bool match(const lang::TaskTree& list, const std::vector<std::vector<bool>>& before, const std::vector<uint32_t>& kids, uint32_t frame, std::size_t j,
             std::vector<uint32_t>& member_of, std::vector<bool>& used, Done&& done) {
    if (j == kids.size()) return done();
    for (std::size_t k = 0; k < list.children.size(); ++k) {
      if (used[k]) continue;
      bool listed_in_order = true;
      for (std::size_t p = 0; p < list.children.size() && listed_in_order; ++p)
        if (before[k][p] && !used[p]) listed_in_order = false;
      if (!listed_in_order) continue;
      bool ordered = true;
      for (std::size_t i = 0; i < j && ordered; ++i) {
        if (before[k][member_of[i]]) ordered = precedes(kids[i], kids[j]);
        else if (before[member_of[i]][k]) ordered = precedes(kids[j], kids[i]);
      }
      if (!ordered) continue;
      const auto mark = engine_.mark();
      if (engine_.unify(list.children[k].task, frame, nodes_[kids[j]].task, kFreeFrame)) {
        used[k] = true;
        member_of[j] = static_cast<uint32_t>(k);
        if (match(list, before, kids, frame, j + 1, member_of, used, done)) return true;
        used[k] = false;
      }
      engine_.restore(mark);
    }
    return false;
  }

  // The method a decomposition names, among its task's methods.
  void find_method(Node& node) {
    const IpcLine& line = *node.line;
    const SymbolId task = terms_.symbol_of(terms_.head(node.task));
    std::vector<SymbolId> labels;
    std::vector<std::pair<uint32_t, uint32_t>> where;
    if (auto it = model_.domain.methods_by_name.find(task); it != model_.domain.methods_by_name.end())
      for (uint32_t m : it->second)
        for (uint32_t b = 0; b < model_.domain.methods[m].branches.size(); ++b)
          if (model_.domain.methods[m].branches[b].label != lang::kNoLabel) {
            labels.push_back(model_.domain.methods[m].branches[b].label);
            where.emplace_back(m, b);
          }
    PlanNames::Found f = names_.method(line.method.text, labels);
    if (!f.ok()) {
      if (f.near != lang::kNoLabel)
        bad(line.method.pos, "method '" + line.method.text + "' is not declared: the domain writes '" + names_.spelling(f.near) +
                                 "' (names are compared as written; --lenient ignores letter case and reads '_' as '-')");
      for (const auto& m : model_.domain.methods)
        for (const auto& b : m.branches)
          if (b.label != lang::kNoLabel && PlanNames::lenient_form(model_.name(b.label)) == PlanNames::lenient_form(line.method.text))
            bad(line.method.pos, "method '" + line.method.text + "' decomposes task '" + model_.name(m.name) + "', not '" + line.words.front().text + "'");
      bad(line.method.pos, "unknown method '" + line.method.text + "' of task '" + line.words.front().text + "'");
    }
    if (names_.spelling(f.symbol) != line.method.text) warn(line.method.pos, "'" + line.method.text + "' read as '" + names_.spelling(f.symbol) + "' (lenient)");
    const auto [m, b] = where[std::find(labels.begin(), labels.end(), f.symbol) - labels.begin()];
    node.method = &model_.domain.methods[m];
    node.list = &node.method->branches[b].tasks;
    node.pre = m < info_.method_preconditions.size() ? &info_.method_preconditions[m] : &node.method->branches[b].pre;
    for (const auto& c : node.list->children)
      if (!c.is_atom) bad(line.pos, "nested task lists (JSHOP2) cannot be checked in the competition's format");
  }

  // Every assignment of a decomposition's listed subtasks to its method's that agrees
  // with their tasks and with the order of the actions below them.
  void find_matchings(uint32_t n) {
    Node& node = nodes_[n];
    uint32_t nvars = 0;
    if (node.line) {
      find_method(node);
      nvars = node.method->vars.count();
    }
    const auto& kids = node.kids;
    if (node.line && kids.size() != node.list->children.size())
      bad(node.line->pos, "method '" + node.line->method.text + "' has " + std::to_string(node.list->children.size()) + " subtask" +
                              (node.list->children.size() == 1 ? "" : "s") + ", the line lists " + std::to_string(kids.size()));
    const auto mark = engine_.mark();
    const uint32_t frame = engine_.alloc_frame(nvars);
    if (node.line && !engine_.unify(node.method->head, frame, node.task, kFreeFrame))
      bad(node.line->pos, "task " + written(*node.line) + " does not match the task of method '" + node.line->method.text + "', " + text(node.method->head));
    const auto before = precedence(*node.list);
    std::vector<uint32_t> member_of(kids.size());
    std::vector<bool> used(node.list->children.size(), false);
    match(*node.list, before, kids, frame, 0, member_of, used, [&] {
      Matching m;
      m.member_of = member_of;
      for (uint32_t k = 0; k < nvars; ++k) m.values.push_back(engine_.resolve_value(frame, k));
      node.matchings.push_back(std::move(m));
      return node.matchings.size() >= kMaxMatchings;
    });
    engine_.restore(mark);
    if (!node.matchings.empty()) return;
    if (!node.line) bad(plan_.root_pos, "the root tasks do not match the problem's task network (their tasks, the order they are listed in, or the order of their actions)");
    bad(node.line->pos, "the subtasks listed do not match those of method '" + node.line->method.text + "' (their tasks, the order they are listed in, or the order of their actions)");
  }

  // Tries the combinations of matchings of the decompositions that have several.
  void choose(uint32_t n) {
    if (replayed_ok_ || replays_ >= kMaxReplays) return;
    while (n < nodes_.size() && nodes_[n].matchings.size() <= 1) ++n;
    if (n == nodes_.size()) {
      ++replays_;
      try {
        replay();
        replayed_ok_ = true;
      } catch (const diag::InputError& e) {
        if (replays_ == 1) first_failure_ = e.diagnostic();
      }
      return;
    }
    for (uint32_t c = 0; c < nodes_[n].matchings.size() && !replayed_ok_; ++c) {
      nodes_[n].chosen = c;
      choose(n + 1);
    }
  }

  // ---- replaying the actions, with each method's precondition in its window -----------------
  // Every task has a start and an end event; an action's are one. A start waits for its
  // parent's start and for the end of every task its parent's ordering puts before it;
  // an end waits for its subtasks' ends; an action also waits for the action before it.
  // Taking a decomposition's start reads its method's precondition: it is taken in the
  // first state where the precondition holds once the start may happen (taking it early
  // never hurts: a start changes nothing), and must be taken before its first action.
  uint32_t start_of(uint32_t n) const { return 2 * n; }
  uint32_t end_of(uint32_t n) const { return nodes_[n].line && nodes_[n].line->primitive ? 2 * n : 2 * n + 1; }

  void replay() {
    const auto count = static_cast<uint32_t>(2 * nodes_.size());
    succ_.assign(count, {});
    waiting_.assign(count, 0);
    taken_.assign(count, false);
    ready_at_.assign(count, kNoPos);
    for (uint32_t n = 0; n < nodes_.size(); ++n) {
      const Node& node = nodes_[n];
      if (node.artificial || (node.line && node.line->primitive)) continue;
      if (node.kids.empty()) edge(start_of(n), end_of(n));
      for (uint32_t k : node.kids) {
        edge(start_of(n), start_of(k));
        edge(end_of(k), end_of(n));
      }
      const Matching& m = node.matchings[node.chosen];
      std::vector<uint32_t> kid_of_member(node.list->children.size());
      for (uint32_t j = 0; j < node.kids.size(); ++j) kid_of_member[m.member_of[j]] = node.kids[j];
      for (uint32_t k = 0; k < node.list->children.size(); ++k) {
        if (node.list->ordered) {
          if (k > 0) edge(end_of(kid_of_member[k - 1]), start_of(kid_of_member[k]));
        } else if (node.list->partial()) {
          for (uint32_t p : node.list->predecessors[k]) edge(end_of(kid_of_member[p]), start_of(kid_of_member[k]));
        }
      }
    }
    const auto actions = static_cast<uint32_t>(plan_.actions.size());
    for (uint32_t p = 0; p + 1 < actions; ++p) edge(start_of(p), start_of(p + 1));

    state_.undo_to(0);
    for (TermId a : part_.atoms) state_.add(a);
    pending_.clear();
    open_.clear();
    for (uint32_t v = 0; v < count; ++v)
      if (waiting_[v] == 0 && is_event(v)) became_ready(v, 0);
    for (uint32_t p = 0; p <= actions; ++p) {
      settle(p);
      if (p == actions) break;
      if (waiting_[start_of(p)] > 0 || taken_[start_of(p)]) blocked(p);
      run_action(p);
      take(start_of(p), p + 1);
    }
    for (uint32_t v = 0; v < count; ++v)
      if (is_event(v) && !taken_[v]) blocked(actions);
    if (part_.goal) {
      const auto mark = engine_.mark();
      const bool holds = engine_.solve(*part_.goal, engine_.alloc_frame(part_.goal_vars.count()), true);
      engine_.restore(mark);
      if (!holds) bad(plan_.end_pos, "the final state does not satisfy the problem's :goal");
    }
  }
  // Vertices that stand for an event: an action's end is its start.
  bool is_event(uint32_t v) const { return v % 2 == 0 || !(nodes_[v / 2].line && nodes_[v / 2].line->primitive); }
  void edge(uint32_t from, uint32_t to) {
    succ_[from].push_back(to);
    ++waiting_[to];
  }
  void became_ready(uint32_t v, uint32_t p) {
    ready_at_[v] = p;
    const uint32_t n = v / 2;
    if (nodes_[n].line && nodes_[n].line->primitive) return;  // an action waits for its turn
    open_.push_back(v);
  }
  void take(uint32_t v, uint32_t p) {
    taken_[v] = true;
    for (uint32_t s : succ_[v])
      if (--waiting_[s] == 0) became_ready(s, p);
  }
  // Takes every start and end that may happen in the state before action p.
  void settle(uint32_t p) {
    for (uint32_t v : pending_) open_.push_back(v);
    pending_.clear();
    while (!open_.empty()) {
      const uint32_t v = open_.back();
      open_.pop_back();
      if (v % 2 == 0 && !precondition_holds(v / 2)) {
        pending_.push_back(v);
        continue;
      }
      take(v, p);
    }
  }
  bool precondition_holds(uint32_t n) {
    const Node& node = nodes_[n];
    if (!node.pre || node.artificial) return true;
    const Matching& m = node.matchings[node.chosen];
    const auto mark = engine_.mark();
    const uint32_t frame = engine_.alloc_frame(static_cast<uint32_t>(m.values.size()));
    for (uint32_t k = 0; k < m.values.size(); ++k)
      if (terms_.ground(m.values[k])) engine_.bind(frame, k, m.values[k]);
    const bool holds = engine_.solve(node.pre->expr, frame, true);
    engine_.restore(mark);
    return holds;
  }
  // Action p (or the end of the plan) cannot happen: name the decomposition that is late.
  [[noreturn]] void blocked(uint32_t p) {
    for (uint32_t v : pending_) {
      const Node& node = nodes_[v / 2];
      const std::string from = ready_at_[v] == 0 ? std::string("the initial state") : "action " + std::to_string(plan_.actions[ready_at_[v] - 1].id);
      const std::string to = p < plan_.actions.size() ? "before action " + std::to_string(plan_.actions[p].id) : std::string("at the end of the plan");
      const std::string span = ready_at_[v] == 0 ? "from " + from + " on" : "from after " + from + " on";
      if (node.line)
        bad(node.line->pos, "the precondition of method '" + node.line->method.text + "' holds at no point where task " + std::to_string(node.line->id) +
                                " may start: " + span + ", " + to);
      bad(plan_.root_pos, "the constraints of the problem's task network do not hold");
    }
    if (p < plan_.actions.size()) bad(plan_.actions[p].pos, "action " + std::to_string(plan_.actions[p].id) + " comes before a task ordered before it is done");
    bad(plan_.end_pos, "some task is not done at the end of the plan");
  }

  // ---- actions ------------------------------------------------------------------------------
  TermId ground(TermId t, uint32_t frame, const IpcLine& line) {
    TermId a = engine_.resolve(t, frame);
    if (!terms_.ground(a)) bad(line.pos, "an effect of this action is not ground: " + lang::term_text(terms_, a));
    return a;
  }
  void collect(const lang::EffectList& list, uint32_t frame, const IpcLine& line, std::vector<TermId>& out) {
    for (const auto& e : list.items) {
      if (e.kind != lang::Effect::Kind::FORALL) {
        out.push_back(ground(e.atom, frame, line));
        continue;
      }
      for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
        for (const auto& inner : e.effects) out.push_back(ground(inner.atom, frame, line));
    }
  }
  void run_action(uint32_t p) {
    const IpcLine& line = plan_.actions[p];
    const TermId task = nodes_[p].task;
    auto it = model_.domain.operators_by_name.find(terms_.symbol_of(terms_.head(task)));
    if (it == model_.domain.operators_by_name.end()) bad(line.pos, "unknown action '" + line.words.front().text + "'");
    bool matched = false;
    for (uint32_t oi : it->second) {
      const lang::Operator& op = model_.domain.operators[oi];
      const auto mark = engine_.mark();
      const uint32_t frame = engine_.alloc_frame(op.vars.count());
      if (!engine_.unify(op.head, frame, task, kFreeFrame)) {
        engine_.restore(mark);
        continue;
      }
      matched = true;
      if (!engine_.solve(op.pre.expr, frame, true)) {
        engine_.restore(mark);
        continue;
      }
      // Deletions, then additions (an atom both deleted and added stays), every
      // condition read in the state before the action.
      std::vector<TermId> del, add;
      collect(op.del, frame, line, del);
      if (!op.effects_from_prior_state) {
        for (TermId a : del) state_.remove(a);
        del.clear();
      }
      collect(op.add, frame, line, add);
      for (TermId a : del) state_.remove(a);
      for (TermId a : add) state_.add(a);
      engine_.restore(mark);
      return;
    }
    if (!matched) bad(line.pos, "action " + written(line) + " does not match the parameters of action '" + line.words.front().text + "'");
    bad(line.pos, "the precondition of action " + written(line) + " does not hold");
  }

  const lang::Model& model_;
  const lang::HddlInfo& info_;
  const IpcPlan& plan_;
  lang::TermStore& terms_;
  state::State state_;
  logic::Engine engine_;
  const lang::ProblemPart& part_;
  PlanNames names_;
  std::vector<diag::Diagnostic>& warnings_;
  std::vector<Node> nodes_;
  std::unordered_map<uint32_t, uint32_t> by_id_;
  lang::TaskTree root_list_;
  uint32_t root_ = kNone;
  // replay()
  std::vector<std::vector<uint32_t>> succ_;
  std::vector<uint32_t> waiting_;   // predecessors not taken
  std::vector<bool> taken_;
  std::vector<uint32_t> ready_at_;  // the position from which the event may happen
  std::vector<uint32_t> open_, pending_;  // events to look at; starts whose precondition failed
  std::size_t replays_ = 0;
  bool replayed_ok_ = false;
  diag::Diagnostic first_failure_;
};

}  // namespace

DecompositionResult check_decomposition(const lang::Model& model, const lang::Problem& problem, const IpcPlan& plan, const logic::FunctionTable& functions,
                                        const DecompositionOptions& options) {
  DecompositionResult r;
  try {
    Checker(model, problem, plan, functions, options, r.warnings).run();
    r.valid = true;
  } catch (const diag::InputError& e) {
    r.error = e.diagnostic();
  } catch (const logic::EvalError& e) {
    r.error = diag::Diagnostic{diag::Severity::ERROR, plan.end_pos, e.what(), {}};
  }
  return r;
}

}  // namespace chop::search
