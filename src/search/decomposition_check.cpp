#include "search/decomposition_check.h"

#include <algorithm>
#include <deque>
#include <unordered_map>

#include "lang/printer.h"
#include "logic/engine.h"
#include "state/state.h"

namespace chop::search {

namespace {

using lang::TermId;
using logic::kFreeFrame;
constexpr uint32_t kNoPos = UINT32_MAX;

class Checker {
public:
  Checker(const lang::Model& model, const lang::Problem& problem, const IpcPlan& plan, const logic::FunctionTable& functions)
      : model_(model), problem_(problem), plan_(plan), terms_(*model.terms), state_(terms_), engine_(model.domain, terms_, functions, state_) {}

  void run() {
    index_lines();
    const std::vector<uint32_t> roots = root_nodes();
    reach(roots);
    for (uint32_t r : roots) span(r);
    for (std::size_t k = 0; k < roots.size(); ++k) place(roots, k, static_cast<uint32_t>(plan_.actions.size()), kNoPos);
    if (problem_.parts.empty()) bad(plan_.root_pos, "the problem has no initial state");
    const lang::ProblemPart& part = problem_.parts.front();
    check_roots(roots, part.tasks);
    for (TermId a : part.atoms) state_.add(a);
    const auto n = static_cast<uint32_t>(plan_.actions.size());
    for (uint32_t p = 0; p <= n; ++p) {
      for (uint32_t node : due_[p]) check_method(node, p);
      if (p < n) replay(p);
    }
    if (part.goal) {
      const auto mark = engine_.mark();
      const bool holds = engine_.solve(*part.goal, engine_.alloc_frame(part.goal_vars.count()), true);
      engine_.restore(mark);
      if (!holds) bad(plan_.end_pos, "the final state does not satisfy the problem's :goal");
    }
  }

private:
  struct Node {
    const IpcLine* line = nullptr;
    std::vector<uint32_t> kids;  // node indices, as listed
    uint32_t first = kNoPos, last = kNoPos;  // positions of the first and last action below
    bool reached = false;
  };

  [[noreturn]] void bad(const diag::SourcePos& pos, std::string message) { throw diag::InputError(diag::Diagnostic{diag::Severity::ERROR, pos, std::move(message), {}}); }
  std::string text(TermId t) const {
    std::string s = lang::term_text(terms_, t);
    if (s.size() > 1 && s[1] == '!') s.erase(1, 1);
    return s;
  }
  std::string name_of(TermId task) const {
    std::string s = model_.name(terms_.symbol_of(terms_.head(task)));
    return !s.empty() && s[0] == '!' ? s.substr(1) : s;
  }

  void index_lines() {
    for (const auto& l : plan_.actions) add_line(l);
    for (const auto& l : plan_.decompositions) add_line(l);
    for (auto& n : nodes_)
      for (uint32_t id : n.line->children) {
        auto it = by_id_.find(id);
        if (it == by_id_.end()) bad(n.line->pos, "task id " + std::to_string(id) + " is not defined by any line");
        n.kids.push_back(it->second);
      }
    due_.resize(plan_.actions.size() + 1);
  }
  void add_line(const IpcLine& l) {
    if (by_id_.count(l.id)) bad(l.pos, "task id " + std::to_string(l.id) + " is defined twice");
    by_id_[l.id] = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back(Node{&l, {}, kNoPos, kNoPos, false});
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
    if (roots.size() == 1 && !nodes_[roots[0]].line->primitive && name_of(nodes_[roots[0]].line->task) == "__top" && !top_is_declared()) {
      Node& top = nodes_[roots[0]];
      if (top.line->method != "__top_method") bad(top.line->pos, "the artificial task '__top' must be decomposed by '__top_method'");
      top.reached = true;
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
    if (node.line->primitive) {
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
  // Where each decomposition is checked: where its first action starts; one without
  // actions where the next listed sibling with actions starts (or its parent ends).
  void place(const std::vector<uint32_t>& siblings, std::size_t k, uint32_t end, uint32_t parent_at) {
    const uint32_t n = siblings[k];
    Node& node = nodes_[n];
    uint32_t at = node.first;
    if (at == kNoPos) {
      at = parent_at != kNoPos ? parent_at : end;
      for (std::size_t j = k + 1; j < siblings.size(); ++j)
        if (nodes_[siblings[j]].first != kNoPos) {
          at = nodes_[siblings[j]].first;
          break;
        }
    }
    if (node.line->primitive) return;
    due_[at].push_back(n);
    const uint32_t child_end = node.last == kNoPos ? at : node.last + 1;
    for (std::size_t j = 0; j < node.kids.size(); ++j) place(node.kids, j, child_end, node.first == kNoPos ? at : kNoPos);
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
  // Assigns listed child j onwards to unused members; calls done() on a full match.
  template <typename Done>
  bool match(const lang::TaskTree& list, const std::vector<std::vector<bool>>& before, const std::vector<uint32_t>& kids, uint32_t frame, std::size_t j,
             std::vector<uint32_t>& member_of, std::vector<bool>& used, Done&& done) {
    if (j == kids.size()) return done();
    for (std::size_t k = 0; k < list.children.size(); ++k) {
      if (used[k]) continue;
      bool ordered = true;
      for (std::size_t i = 0; i < j && ordered; ++i) {
        if (before[k][member_of[i]]) ordered = precedes(kids[i], kids[j]);
        else if (before[member_of[i]][k]) ordered = precedes(kids[j], kids[i]);
      }
      if (!ordered) continue;
      const auto mark = engine_.mark();
      if (engine_.unify(list.children[k].task, frame, nodes_[kids[j]].line->task, kFreeFrame)) {
        used[k] = true;
        member_of[j] = static_cast<uint32_t>(k);
        if (match(list, before, kids, frame, j + 1, member_of, used, done)) return true;
        used[k] = false;
      }
      engine_.restore(mark);
    }
    return false;
  }
  void check_flat(const lang::TaskTree& list, const diag::SourcePos& pos) {
    for (const auto& c : list.children)
      if (!c.is_atom) bad(pos, "nested task lists (JSHOP2) cannot be checked in the competition's format");
  }

  void check_roots(const std::vector<uint32_t>& roots, const lang::TaskTree& tasks) {
    lang::TaskTree list;
    if (tasks.is_atom) list.children.push_back(tasks);
    else list = tasks;
    check_flat(list, plan_.root_pos);
    if (roots.size() != list.children.size())
      bad(plan_.root_pos, "the problem's task network has " + std::to_string(list.children.size()) + " task" + (list.children.size() == 1 ? "" : "s") +
                              ", the root line lists " + std::to_string(roots.size()));
    const auto before = precedence(list);
    std::vector<uint32_t> member_of(roots.size());
    std::vector<bool> used(list.children.size(), false);
    const auto mark = engine_.mark();
    const uint32_t frame = engine_.alloc_frame(0);
    if (!match(list, before, roots, frame, 0, member_of, used, [] { return true; }))
      bad(plan_.root_pos, "the root tasks do not match the problem's task network (its tasks, or the order of their actions)");
    engine_.restore(mark);
  }

  void check_method(uint32_t n, uint32_t position) {
    const IpcLine& line = *nodes_[n].line;
    if (labels_.empty())
      for (uint32_t m = 0; m < model_.domain.methods.size(); ++m)
        for (uint32_t b = 0; b < model_.domain.methods[m].branches.size(); ++b)
          if (model_.domain.methods[m].branches[b].label != lang::kNoLabel) labels_.emplace(model_.name(model_.domain.methods[m].branches[b].label), std::make_pair(m, b));
    auto it = labels_.find(line.method);
    if (it == labels_.end()) bad(line.pos, "unknown method '" + line.method + "'");
    const lang::Method& m = model_.domain.methods[it->second.first];
    const lang::MethodBranch& branch = m.branches[it->second.second];
    if (m.name != terms_.symbol_of(terms_.head(line.task)))
      bad(line.pos, "method '" + line.method + "' decomposes task '" + model_.name(m.name) + "', not '" + name_of(line.task) + "'");
    const auto mark = engine_.mark();
    const uint32_t frame = engine_.alloc_frame(m.vars.count());
    if (!engine_.unify(m.head, frame, line.task, kFreeFrame)) bad(line.pos, "task " + text(line.task) + " does not match the task of method '" + line.method + "', " + text(m.head));
    check_flat(branch.tasks, line.pos);
    const auto& kids = nodes_[n].kids;
    if (kids.size() != branch.tasks.children.size())
      bad(line.pos, "method '" + line.method + "' has " + std::to_string(branch.tasks.children.size()) + " subtask" + (branch.tasks.children.size() == 1 ? "" : "s") +
                        ", the line lists " + std::to_string(kids.size()));
    bool matched = false;
    const auto before = precedence(branch.tasks);
    std::vector<uint32_t> member_of(kids.size());
    std::vector<bool> used(branch.tasks.children.size(), false);
    const bool ok = match(branch.tasks, before, kids, frame, 0, member_of, used, [&] {
      matched = true;
      const auto pre_mark = engine_.mark();
      const bool holds = engine_.solve(branch.pre.expr, frame, true);
      engine_.restore(pre_mark);
      return holds;
    });
    engine_.restore(mark);
    if (ok) return;
    if (!matched) bad(line.pos, "the subtasks listed do not match those of method '" + line.method + "' (their tasks, or the order of their actions)");
    const std::string where = position < plan_.actions.size() ? "before action " + std::to_string(plan_.actions[position].id) : std::string("at the end of the plan");
    bad(line.pos, "the precondition of method '" + line.method + "' does not hold " + where);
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
  void replay(uint32_t p) {
    const IpcLine& line = plan_.actions[p];
    auto it = model_.domain.operators_by_name.find(terms_.symbol_of(terms_.head(line.task)));
    if (it == model_.domain.operators_by_name.end()) bad(line.pos, "unknown action '" + name_of(line.task) + "'");
    bool matched = false;
    for (uint32_t oi : it->second) {
      const lang::Operator& op = model_.domain.operators[oi];
      const auto mark = engine_.mark();
      const uint32_t frame = engine_.alloc_frame(op.vars.count());
      if (!engine_.unify(op.head, frame, line.task, kFreeFrame)) {
        engine_.restore(mark);
        continue;
      }
      matched = true;
      if (!engine_.solve(op.pre.expr, frame, true)) {
        engine_.restore(mark);
        continue;
      }
      std::vector<TermId> del, add;
      if (op.effects_from_prior_state || op.del.is_var || op.add.is_var) {
        collect(op.del, frame, line, del);
        collect(op.add, frame, line, add);
        for (TermId a : del) state_.remove(a);
        for (TermId a : add) state_.add(a);
      } else {
        collect(op.del, frame, line, del);
        for (TermId a : del) state_.remove(a);
        collect(op.add, frame, line, add);
        for (TermId a : add) state_.add(a);
      }
      engine_.restore(mark);
      return;
    }
    if (!matched) bad(line.pos, "action " + text(line.task) + " does not match the parameters of action '" + name_of(line.task) + "'");
    bad(line.pos, "the precondition of action " + text(line.task) + " does not hold");
  }

  const lang::Model& model_;
  const lang::Problem& problem_;
  const IpcPlan& plan_;
  lang::TermStore& terms_;
  state::State state_;
  logic::Engine engine_;
  std::vector<Node> nodes_;
  std::unordered_map<uint32_t, uint32_t> by_id_;
  std::vector<std::vector<uint32_t>> due_;  // position -> decompositions checked there
  std::unordered_map<std::string, std::pair<uint32_t, uint32_t>> labels_;  // method name -> (method, branch)
};

}  // namespace

DecompositionResult check_decomposition(const lang::Model& model, const lang::Problem& problem, const IpcPlan& plan, const logic::FunctionTable& functions) {
  DecompositionResult r;
  try {
    Checker(model, problem, plan, functions).run();
    r.valid = true;
  } catch (const diag::InputError& e) {
    r.error = e.diagnostic();
  } catch (const logic::EvalError& e) {
    r.error = diag::Diagnostic{diag::Severity::ERROR, plan.end_pos, e.what(), {}};
  }
  return r;
}

}  // namespace chop::search
