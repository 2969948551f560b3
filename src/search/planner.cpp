#include "search/planner.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include "lang/printer.h"
#include "search/completeness.h"
#include "search/memory_use.h"
#include "search/node_keys.h"
#include "search/reachability.h"
#include "search/recursion.h"

namespace chop::search {

using lang::Precondition;
using lang::TermId;
using lang::TermKind;
using lang::TermStore;
using logic::kFreeFrame;

namespace {

using Clock = std::chrono::steady_clock;

// Java's Arrays.sort on objects: for fewer than 32 items, TimSort takes the first run
// (reversing it if strictly descending) and binary-inserts the rest. JSHOP2's :sort-by
// goes through it, and with a comparator that is not a consistent order (the `test`
// example's) only this exact procedure gives JSHOP2's order.
template <typename Cmp>
void java_sort(std::vector<uint32_t>& a, Cmp cmp) {
  std::size_t n = a.size();
  if (n < 2) return;
  if (n >= 32) {
    std::stable_sort(a.begin(), a.end(), [&](uint32_t x, uint32_t y) { return cmp(x, y) < 0; });
    return;
  }
  std::size_t run = 1;
  if (cmp(a[1], a[0]) < 0) {
    run = 2;
    while (run < n && cmp(a[run], a[run - 1]) < 0) ++run;
    std::reverse(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(run));
  } else {
    run = 2;
    while (run < n && cmp(a[run], a[run - 1]) >= 0) ++run;
  }
  for (std::size_t start = run; start < n; ++start) {
    uint32_t pivot = a[start];
    std::size_t left = 0, right = start;
    while (left < right) {
      std::size_t mid = (left + right) >> 1;
      if (cmp(pivot, a[mid]) < 0) right = mid;
      else left = mid + 1;
    }
    for (std::size_t k = start; k > left; --k) a[k] = a[k - 1];
    a[left] = pivot;
  }
}

// Whether every list of the problem's task list and of every method is ordered: then the
// remaining network is a sequence, and the search always works on its first task.
bool totally_ordered(const lang::TaskTree& t) {
  if (t.is_atom) return true;
  if (!t.ordered) return false;
  return std::all_of(t.children.begin(), t.children.end(), totally_ordered);
}
bool totally_ordered(const lang::Domain& d, const lang::TaskTree& tasks) {
  if (!totally_ordered(tasks)) return false;
  for (const auto& m : d.methods)
    for (const auto& b : m.branches)
      if (!totally_ordered(b.tasks)) return false;
  return true;
}
void problem_tasks(const lang::TaskTree& t, std::vector<TermId>& out) {
  if (t.is_atom) out.push_back(t.task);
  for (const auto& c : t.children) problem_tasks(c, out);
}

class Search {
public:
  // `state` is empty, or holds the atoms run() is given already (held_atoms).
  Search(const lang::Model& model, const logic::FunctionTable& functions, state::State& state, const SearchLimits& limits, SearchResult& result,
         const std::function<bool(const Plan&)>& on_plan)
      : model_(model),
        domain_(model.domain),
        terms_(*model.terms),
        state_(state),
        engine_(domain_, terms_, functions, state_),
        functions_(functions),
        limits_(limits),
        result_(result),
        on_plan_(on_plan) {}

  uint64_t satisfier_checks() const { return engine_.stats().atom_checks; }
  // Returns false when the search must stop (a limit, or enough plans).
  bool run(const std::vector<TermId>& atoms, const lang::TaskTree& tasks, uint32_t part, const lang::Expr* goal, uint32_t goal_vars,
           bool held_atoms);

private:
  enum class Phase : uint8_t { START, NEXT_CANDIDATE, OP_ALT, OP_APPLY, OP_CHILD_DONE, OP_NEXT, M_ALT, M_BRANCH, M_EXPAND, M_CHILD_DONE, M_NEXT };
  // One per search node, kept while the node may be backtracked into: a long plan
  // keeps tens of thousands, so the fields are ordered to leave no padding.
  struct Frame {
    const Precondition* pre = nullptr;
    logic::Engine::Mark head_mark{}, pre_mark{};
    TaskNetwork::Mark net_mark{};
    uint32_t state_mark = 0;
    uint32_t scope = 0;
    uint32_t after = kNone;  // the primitive task just done, when scope is the root
    uint32_t cand_begin = 0, cand_end = 0, cand_idx = 0;  // pool range, its size, candidates tried
    uint32_t task = 0;
    uint32_t alt = 0;       // index into the operators or methods of the task's name
    uint32_t branch = 0;
    uint32_t frame = 0;     // engine frame of the operator or method
    uint32_t nvars = 0;
    uint32_t sol_begin = 0, sol_count = 0, sol_idx = 0;  // collected :sort-by satisfiers
    Phase phase = Phase::START;
    bool found = false;
    bool listed = false;  // the candidates are in the pool (from the second one on)
  };
  static_assert(sizeof(Frame) <= 112);

  const std::vector<uint32_t>* operators_of(lang::SymbolId name) const {
    auto it = domain_.operators_by_name.find(name);
    return it == domain_.operators_by_name.end() ? nullptr : &it->second;
  }
  const std::vector<uint32_t>* methods_of(lang::SymbolId name) const {
    auto it = domain_.methods_by_name.find(name);
    return it == domain_.methods_by_name.end() ? nullptr : &it->second;
  }

  bool start_pre(Frame& f, const Precondition& pre, uint32_t nvars);
  // HDDL: with every task list above the task ordered, the precondition that reads the
  // conditions its subtasks need further on (lang/hddl_pullup.h).
  const Precondition& branch_pre(const lang::MethodBranch& b, uint32_t task) const {
    return b.pre_in_order && net_.node(task).ordered_path ? *b.pre_in_order : b.pre;
  }
  [[noreturn]] void throw_user_error(const logic::UserFunctionError& e) const;
  bool next_pre(Frame& f);
  void use_solution(Frame& f);
  // kExtras: the loop with the search additions (loop detection, static pruning). The
  // plain loop is compiled without them, so JSHOP2 input runs the same code as before.
  template <bool kExtras>
  bool search_loop(uint32_t part);
  template <bool kExtras>
  bool apply(const lang::Operator& op, uint32_t frame);
  template <bool kExtras>
  bool apply_from_prior_state(const lang::Operator& op, uint32_t frame);
  bool goal_holds(const lang::Expr& goal, uint32_t vars);
  template <bool kExtras>
  bool apply_list(const lang::EffectList& list, uint32_t frame, bool adding);
  template <bool kExtras>
  bool apply_effect(const lang::Effect& e, uint32_t frame, bool adding);
  template <bool kExtras>
  bool apply_forall_as_jshop2(const lang::Effect& e, uint32_t frame, bool adding);
  template <bool kExtras>
  bool apply_atom(TermId atom, bool adding, bool protection);
  TermId atom_value(TermId t, uint32_t frame, const lang::Effect* where);
  void instantiate(const lang::TaskTree& t, uint32_t frame, std::vector<TermId>& out);
  void record_plan(uint32_t part);
  bool keep_cheapest(uint32_t part);
  double bound() const;
  bool out_of_time();
  bool over_memory();

  const lang::Model& model_;
  const lang::Domain& domain_;
  TermStore& terms_;
  state::State& state_;
  logic::Engine engine_;
  const logic::FunctionTable& functions_;
  const SearchLimits& limits_;
  SearchResult& result_;
  const std::function<bool(const Plan&)>& on_plan_;
  TaskNetwork net_;
  state::BigVector<Frame> stack_;
  // Candidate pool: a frame lists its candidates here only when it comes to its second
  // one, so a search that never backtracks keeps none (an unordered list of n tasks
  // would otherwise cost n entries a frame). Frames own ranges of it, LIFO.
  std::vector<uint32_t> candidates_;
  void list_candidates(const Frame& f);
  std::vector<uint32_t> scratch_;
  std::vector<TermId> solutions_;     // :sort-by satisfier pool (LIFO)
  std::vector<TermId> instantiated_;  // the task terms of the decomposition being made
  std::vector<PlanStep> steps_;
  double cost_ = 0.0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point next_memory_check_ = start_;
  bool hddl_ = model_.domain.language == lang::Language::HDDL;
  bool depth_cut_ = false;
  uint64_t plans_this_part_ = 0;
  Plan streamed_;  // the last plan found, when plans are not kept

  // prune_unreachable
  bool prune_ = false;
  Reachability reach_;
  // loop_detection: the key of the current state and network, and of each node on the path.
  bool loops_ = false;
  bool visited_ = false;   // prune_visited: keys stay in on_path_ once seen
  bool task_repeats_ = false;  // prune_task_repeats
  const lang::Expr* goal_ = nullptr;  // HDDL :goal, tested when the task network is empty
  uint32_t goal_vars_ = 0;
  // prune_task_repeats: (task term, state) of every decomposition under way, with its node.
  std::unordered_multimap<NodeKey, uint32_t, NodeKeyHash> open_decompositions_;
  NodeKey decomposition_key(uint32_t task) const {
    NodeKey k = state_key_;
    add_key(k, element_key(kTaskTag, net_.node(task).task, 0xfffffffeu));
    return k;
  }
  [[gnu::noinline]] bool repeats_open_decomposition(uint32_t task) const;
  [[gnu::noinline]] void open_decomposition(uint32_t task) { open_decompositions_.emplace(decomposition_key(task), task); }
  [[gnu::noinline]] void close_decomposition(uint32_t task);
  // prune_task_repeats, HDDL: the recursive calls of the methods under way, by method and
  // values (search/recursion.h), with the node of the call.
  std::vector<RecursiveCall> calls_;
  std::unordered_multimap<NodeKey, uint32_t, NodeKeyHash> open_calls_;
  // The remembered calls tried since a recursive call last completed (kept across
  // backtracking), and the calls under way, innermost last, with their frame's depth.
  std::unordered_set<NodeKey, NodeKeyHash> tried_calls_;
  std::vector<std::pair<uint32_t, std::size_t>> open_knots_;
  [[gnu::noinline]] void forget_tried_calls_once_done() {
    while (!open_knots_.empty() && net_.node(open_knots_.back().first).done) {
      open_knots_.pop_back();
      tried_calls_.clear();
    }
  }
  bool marks_call(uint32_t method) const { return method < calls_.size() && calls_[method].subtask != UINT32_MAX; }
  NodeKey call_key(uint32_t method, uint32_t frame) {
    const auto& vars = calls_[method].vars;
    NodeKey k = element_key(kCallTag, method, vars.size());
    for (uint32_t j = 0; j < vars.size(); ++j) add_key(k, element_key(kCallTag, engine_.resolve_value(frame, vars[j]), j + 1));
    return k;
  }
  [[gnu::noinline]] bool repeats_open_call(uint32_t method, uint32_t frame, uint32_t task);
  [[gnu::noinline]] void open_call(uint32_t method, uint32_t frame, uint32_t task) {
    open_calls_.emplace(call_key(method, frame), net_.child(task, calls_[method].subtask));
  }
  [[gnu::noinline]] void close_call(uint32_t method, uint32_t frame, uint32_t task);
  bool sequence_ = false;  // totally ordered: the network's key is kept incrementally
  NodeKey state_key_, net_key_;
  uint32_t open_tasks_ = 0;  // sequence_: tasks left in the network
  struct Saved {
    NodeKey state, net;
    uint32_t open = 0;
  };
  state::BigVector<Saved> saved_;   // per stack depth: the keys before the frame's change
  state::BigVector<NodeKey> path_;  // per stack depth: the key its node put on on_path_
  KeySet on_path_;
  bool repeats_on_path(uint32_t scope);
  // Whether the key table, about to double, would take the process past its memory
  // limit: the search stops before, not after (a doubling would overshoot it by half).
  [[gnu::noinline]] bool keys_would_pass_memory_limit() const {
    const std::size_t more = on_path_.growth_bytes();
    return more != 0 && resident_bytes() + more > limits_.memory_limit_bytes;
  }
  NodeKey network_key() const;
  Saved& saved_at_top() {
    if (saved_.size() < stack_.size()) saved_.resize(stack_.size());
    return saved_[stack_.size() - 1];
  }
  void task_out(TermId task) {
    --open_tasks_;
    sub_key(net_key_, element_key(kTaskTag, task, open_tasks_));
  }
  void task_in(TermId task, uint32_t position) { add_key(net_key_, element_key(kTaskTag, task, position)); }
  // The loop-detection steps of the search loop, kept out of line so that the loop of
  // the plain search is compiled as it was without them.
  [[gnu::noinline]] void loops_finish(uint32_t task);
  [[gnu::noinline]] void loops_expand(uint32_t task);
  [[gnu::noinline]] void loops_restore_net();
  [[gnu::noinline]] void loops_save_state() { saved_at_top().state = state_key_; }
  [[gnu::noinline]] void loops_restore_state() { state_key_ = saved_[stack_.size() - 1].state; }
  [[gnu::noinline]] void loops_atom(TermId atom, uint64_t tag, bool adding) { (adding ? add_key : sub_key)(state_key_, element_key(tag, atom)); }
  [[gnu::noinline]] bool operator_dead(uint32_t task, uint32_t alt) const { return reach_.operator_dead[(*operators_of(net_.node(task).name))[alt]]; }
  [[gnu::noinline]] uint8_t branch_fate(uint32_t task, uint32_t alt, uint32_t branch) const {
    return reach_.branch_fate[(*methods_of(net_.node(task).name))[alt]][branch];
  }
};

// loop_detection: a primitive task leaves the network (the keys before are saved).
void Search::loops_finish(uint32_t task) {
  Saved& saved = saved_at_top();
  saved.net = net_key_;
  saved.open = open_tasks_;
  if (sequence_) task_out(net_.node(task).task);
}

// loop_detection: a compound task is replaced by instantiated_ (the keys before are saved).
void Search::loops_expand(uint32_t task) {
  Saved& saved = saved_at_top();
  saved.net = net_key_;
  saved.open = open_tasks_;
  if (!sequence_) return;
  task_out(net_.node(task).task);
  const auto k = static_cast<uint32_t>(instantiated_.size());
  for (uint32_t j = 0; j < k; ++j) task_in(instantiated_[j], open_tasks_ + k - 1 - j);
  open_tasks_ += k;
}

void Search::loops_restore_net() {
  net_key_ = saved_[stack_.size() - 1].net;
  open_tasks_ = saved_[stack_.size() - 1].open;
}

// loop_detection: the remaining network's key, walked from the root when it is not a
// sequence. Ordered lists chain their children's keys, unordered ones sum them (so any
// order of the same members agrees), and a list with one member is that member.
NodeKey Search::network_key() const {
  struct Walk {
    const TaskNetwork& net;
    NodeKey of(uint32_t n) const {
      const TaskNode& node = net.node(n);
      if (node.is_task && !node.expanded) return element_key(kTaskTag, node.task, node.immediate);
      NodeKey k;
      uint32_t members = 0;
      NodeKey only;
      for (uint32_t c = 0; c < node.child_count; ++c) {
        uint32_t child = net.child(n, c);
        if (net.node(child).done) continue;
        NodeKey ck = of(child);
        only = ck;
        ++members;
        if (node.ordered) k = {mix64(k.a * 0x9E3779B97F4A7C15ull + ck.a), mix64(k.b * 0xC2B2AE3D27D4EB4Full + ck.b)};
        else add_key(k, ck);
      }
      if (members == 1) return only;
      add_key(k, element_key(kListTag, node.ordered, members));
      return k;
    }
  };
  if (net_.node(net_.root()).done) return {};
  return Walk{net_}.of(net_.root());
}

// prune_task_repeats: whether compound task `task` is, in the same state, the same task as
// one whose decomposition it is part of (an ancestor not yet done).
bool Search::repeats_open_decomposition(uint32_t task) const {
  auto [from, to] = open_decompositions_.equal_range(decomposition_key(task));
  for (auto it = from; it != to; ++it) {
    if (net_.node(it->second).done) continue;
    for (uint32_t a = net_.node(task).tree_parent; a != kNone; a = net_.node(a).tree_parent)
      if (a == it->second) return true;
  }
  return false;
}

// Whether `task`, about to be decomposed by `method` with these values, lies inside the
// recursive call of the same method with the same values, still under way.
bool Search::repeats_open_call(uint32_t method, uint32_t frame, uint32_t task) {
  auto [from, to] = open_calls_.equal_range(call_key(method, frame));
  for (auto it = from; it != to; ++it) {
    if (net_.node(it->second).done) continue;
    for (uint32_t a = task; a != kNone; a = net_.node(a).tree_parent)
      if (a == it->second) return true;
  }
  return false;
}

void Search::close_call(uint32_t method, uint32_t frame, uint32_t task) {
  const uint32_t call = net_.child(task, calls_[method].subtask);
  auto [from, to] = open_calls_.equal_range(call_key(method, frame));
  for (auto it = from; it != to; ++it)
    if (it->second == call) {
      open_calls_.erase(it);
      return;
    }
}

void Search::close_decomposition(uint32_t task) {
  auto [from, to] = open_decompositions_.equal_range(decomposition_key(task));
  for (auto it = from; it != to; ++it)
    if (it->second == task) {
      open_decompositions_.erase(it);
      return;
    }
}

// loop_detection, at the start of a node: whether its state and network repeat a node on
// its path; if not, the node joins the path. Keys of nodes that have left the path (their
// frames were popped) are dropped here, lazily, as the path is walked again.
bool Search::repeats_on_path(uint32_t scope) {
  const std::size_t depth = stack_.size() - 1;
  while (!visited_ && path_.size() > depth) {
    on_path_.erase(path_.back());
    path_.pop_back();
  }
  NodeKey k = state_key_;
  if (sequence_) {
    add_key(k, net_key_);
  } else {
    add_key(k, network_key());
    // Outside a sequence the next choice is limited to the subtasks of the task just
    // decomposed (its scope), so the scope is part of the node.
    if (scope != net_.root()) add_key(k, element_key(kListTag, net_.node(scope).task, 0xffffffffu));
  }
  if (!on_path_.insert(k)) return true;
  if (!visited_) path_.push_back(k);
  return false;
}

// optimize_cost: the cost a branch must stay below to be worth finishing.
double Search::bound() const {
  const uint64_t wanted = limits_.max_plans;
  if (wanted == 0 || result_.plans.size() < wanted) return std::numeric_limits<double>::infinity();
  return result_.plans[wanted - 1].cost;
}

// optimize_cost: records the plan just found among the cheapest kept so far (sorted by
// cost, ties in the order found), unless the same actions are kept already. Returns
// false when on_plan asks to stop.
bool Search::keep_cheapest(uint32_t part) {
  auto& plans = result_.plans;
  auto same = [&](const Plan& p) {
    if (p.cost != cost_ || p.steps.size() != steps_.size()) return false;
    for (std::size_t i = 0; i < steps_.size(); ++i)
      if (p.steps[i].action != steps_[i].action) return false;
    return true;
  };
  if (std::any_of(plans.begin(), plans.end(), same)) return true;
  record_plan(part);
  std::size_t at = plans.size() - 1;
  while (at > 0 && plans[at - 1].cost > cost_) --at;
  std::rotate(plans.begin() + static_cast<std::ptrdiff_t>(at), plans.end() - 1, plans.end());
  auto& states = result_.final_states;
  if (limits_.keep_final_states) std::rotate(states.begin() + static_cast<std::ptrdiff_t>(at), states.end() - 1, states.end());
  const uint64_t wanted = limits_.max_plans;
  if (wanted != 0 && plans.size() > wanted) {
    plans.pop_back();
    if (limits_.keep_final_states) states.pop_back();
  }
  ++result_.stats.bound_improvements;
  return !on_plan_ || on_plan_(plans[at]);
}

// Lists a frame's candidates again, on its first backtrack. Everything done below it
// has been undone by then, so the task network, and with it the list, is as it was
// when the frame started.
void Search::list_candidates(const Frame& f) {
  if (f.after != kNone) net_.first_tasks_after(f.after, scratch_);
  else net_.first_tasks(f.scope, scratch_);
  if (scratch_.size() != f.cand_end) throw PlanningError("internal error: a node's candidate tasks changed on backtracking");
  candidates_.resize(f.cand_begin);  // what lies above belonged to frames that are gone
  candidates_.insert(candidates_.end(), scratch_.begin(), scratch_.end());
}

bool Search::out_of_time() {
  if (limits_.time_limit_seconds <= 0) return false;
  return std::chrono::duration<double>(Clock::now() - start_).count() > limits_.time_limit_seconds;
}

// Every few milliseconds, whether the process has passed its memory limit.
bool Search::over_memory() {
  const auto now = Clock::now();
  if (now < next_memory_check_) return false;
  next_memory_check_ = now + std::chrono::milliseconds(5);
  return resident_bytes() > limits_.memory_limit_bytes;
}

bool Search::start_pre(Frame& f, const Precondition& pre, uint32_t nvars) {
  f.pre = &pre;
  f.nvars = nvars;
  f.pre_mark = engine_.mark();
  if (pre.mode != Precondition::Mode::SORT_BY) return engine_.solve(pre.expr, f.frame, pre.mode == Precondition::Mode::FIRST);
  // :sort-by collects every satisfier, then orders them stably by the sort variable.
  f.sol_begin = static_cast<uint32_t>(solutions_.size());
  f.sol_count = 0;
  for (bool ok = engine_.solve(pre.expr, f.frame); ok; ok = engine_.next()) {
    for (uint32_t k = 0; k < nvars; ++k) solutions_.push_back(engine_.resolve_value(f.frame, k));
    ++f.sol_count;
  }
  if (f.sol_count == 0) return false;
  std::vector<uint32_t> order(f.sol_count);
  for (uint32_t i = 0; i < f.sol_count; ++i) order[i] = i;
  auto key = [&](uint32_t i) { return solutions_[f.sol_begin + i * nvars + pre.sort_var]; };
  auto number = [&](TermId t) {
    if (terms_.kind(t) != TermKind::NUMBER) throw PlanningError("the ':sort-by' variable is bound to something that is not a number (use a comparator to sort other values)");
    return terms_.number_of(t);
  };
  if (pre.order == lang::SortOrder::USER) {
    const logic::UserComparator* c = functions_.find_comparator(pre.comparator);
    if (!c) throw PlanningError("unknown comparator '" + pre.comparator + "' in ':sort-by' (comparators are registered through the library or loaded with --plugin)");
    java_sort(order, [&](uint32_t a, uint32_t b) { return (*c)(terms_, key(a), key(b)); });
  } else {
    bool less = pre.order == lang::SortOrder::LESS;
    java_sort(order, [&](uint32_t a, uint32_t b) {
      double x = number(key(a)), y = number(key(b));
      if (!less) std::swap(x, y);
      return x < y ? -1 : (x > y ? 1 : 0);
    });
  }
  std::vector<TermId> sorted;
  sorted.reserve(static_cast<std::size_t>(f.sol_count) * nvars);
  for (uint32_t i : order)
    for (uint32_t k = 0; k < nvars; ++k) sorted.push_back(solutions_[f.sol_begin + i * nvars + k]);
  std::copy(sorted.begin(), sorted.end(), solutions_.begin() + f.sol_begin);
  f.sol_idx = 0;
  use_solution(f);
  return true;
}

void Search::use_solution(Frame& f) {
  engine_.restore(f.pre_mark);
  const TermId* values = &solutions_[f.sol_begin + f.sol_idx * f.nvars];
  for (uint32_t k = 0; k < f.nvars; ++k)
    if (terms_.kind(values[k]) != TermKind::VAR) engine_.bind(f.frame, k, values[k]);
}

void Search::throw_user_error(const logic::UserFunctionError& e) const {
  const Frame& f = stack_.back();
  const auto& node = net_.node(f.task);
  std::string task = lang::term_text(terms_, node.task);
  diag::SourcePos pos;
  std::vector<std::string> context;
  const bool in_operator = f.phase >= Phase::OP_ALT && f.phase <= Phase::OP_NEXT;
  if (in_operator) {
    const auto* ops = operators_of(node.name);
    if (ops && f.alt < ops->size()) {
      const lang::Operator& op = domain_.operators[(*ops)[f.alt]];
      pos = op.pre.pos.known() ? op.pre.pos : op.pos;
      context.push_back("in operator '" + model_.name(op.name) + "' for task " + task);
    }
  } else if (f.phase >= Phase::M_ALT) {
    const auto* ms = methods_of(node.name);
    if (ms && f.alt < ms->size()) {
      const lang::Method& m = domain_.methods[(*ms)[f.alt]];
      pos = f.branch < m.branches.size() && m.branches[f.branch].pre.pos.known() ? m.branches[f.branch].pre.pos : m.pos;
      std::string branch = f.branch < m.branches.size() && m.branches[f.branch].label != lang::kNoLabel ? "branch '" + model_.name(m.branches[f.branch].label) + "'"
                                                                                                        : "branch " + std::to_string(f.branch + 1);
      context.push_back("in " + branch + " of method '" + model_.name(m.name) + "' for task " + task);
    }
  }
  throw PlanningError(e.what(), pos, std::move(context));
}

bool Search::next_pre(Frame& f) {
  if (f.pre->mode != Precondition::Mode::SORT_BY) return engine_.next();
  if (++f.sol_idx < f.sol_count) {
    use_solution(f);
    return true;
  }
  engine_.restore(f.pre_mark);
  solutions_.resize(f.sol_begin);
  return false;
}

TermId Search::atom_value(TermId t, uint32_t frame, const lang::Effect* where) {
  TermId a = engine_.resolve(t, frame);
  if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL)
    throw PlanningError(where ? where->pos.to_string() + ": effect is not an atom" : "effect list element is not an atom");
  if (!terms_.ground(a)) throw PlanningError((where ? where->pos.to_string() + ": " : std::string()) + "effect atom has an unbound variable");
  return a;
}

template <bool kExtras>
bool Search::apply_atom(TermId atom, bool adding, bool protection) {
  if (protection) {
    if (adding) state_.protect(atom);
    else state_.unprotect(atom);
    if (kExtras && loops_) loops_atom(atom, kProtectTag, adding);
    return true;
  }
  if (adding) {
    if (state_.add(atom) && kExtras && loops_) loops_atom(atom, kAtomTag, true);
    return true;
  }
  if (state_.protection(atom) > 0) return false;
  if (state_.remove(atom) && kExtras && loops_) loops_atom(atom, kAtomTag, false);
  return true;
}

template <bool kExtras>
bool Search::apply_effect(const lang::Effect& e, uint32_t frame, bool adding) {
  using K = lang::Effect::Kind;
  switch (e.kind) {
    case K::ATOM:
    case K::VAR: return apply_atom<kExtras>(atom_value(e.atom, frame, &e), adding, false);
    case K::PROTECTION: return apply_atom<kExtras>(atom_value(e.atom, frame, &e), adding, true);
    case K::FORALL: {
      if (limits_.compat == Compat::JSHOP2) return apply_forall_as_jshop2<kExtras>(e, frame, adding);
      // Every satisfier of the condition, in the state as updated so far.
      std::vector<std::pair<TermId, bool>> atoms;
      for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
        for (const auto& inner : e.effects) atoms.emplace_back(atom_value(inner.atom, frame, &inner), inner.kind == K::PROTECTION);
      for (auto& [a, prot] : atoms)
        if (!apply_atom<kExtras>(a, adding, prot)) return false;
      return true;
    }
  }
  return true;
}

// JSHOP2 1.0.3 (DelAddForAll): each satisfier's atoms are deleted or added before the
// next satisfier is looked for, in a state walked by position, so deleting the atom
// just found makes the one after it be skipped.
template <bool kExtras>
bool Search::apply_forall_as_jshop2(const lang::Effect& e, uint32_t frame, bool adding) {
  auto mark = engine_.mark();
  logic::Engine::PositionalScope positional(engine_);
  try {
    for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next()) {
      for (const auto& inner : e.effects) {
        if (!apply_atom<kExtras>(atom_value(inner.atom, frame, &inner), adding, inner.kind == lang::Effect::Kind::PROTECTION)) {
          engine_.restore(mark);  // a protected atom: the operator does not apply
          return false;
        }
      }
    }
  } catch (...) {
    engine_.restore(mark);
    throw;
  }
  return true;
}

template <bool kExtras>
bool Search::apply_list(const lang::EffectList& list, uint32_t frame, bool adding) {
  if (list.is_var) {
    TermId l = engine_.resolve(list.var, frame);
    for (; terms_.kind(l) == TermKind::CONS; l = terms_.tail(l)) {
      TermId a = terms_.head(l);
      if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL || !terms_.ground(a))
        throw PlanningError(list.pos.to_string() + ": the list bound to this variable holds something that is not a ground atom");
      if (!apply_atom<kExtras>(a, adding, false)) return false;
    }
    return true;
  }
  for (const auto& e : list.items)
    if (!apply_effect<kExtras>(e, frame, adding)) return false;
  return true;
}

template <bool kExtras>
bool Search::apply(const lang::Operator& op, uint32_t frame) {
  if (op.effects_from_prior_state) return apply_from_prior_state<kExtras>(op, frame);
  return apply_list<kExtras>(op.del, frame, false) && apply_list<kExtras>(op.add, frame, true);
}

// HDDL (PDDL) effects: every condition is read in the state before the action; then
// the deletions are made, then the additions.
template <bool kExtras>
bool Search::apply_from_prior_state(const lang::Operator& op, uint32_t frame) {
  using K = lang::Effect::Kind;
  std::vector<TermId> del, add;
  auto collect = [&](const lang::EffectList& list, std::vector<TermId>& out) {
    for (const auto& e : list.items) {
      if (e.kind != K::FORALL) {
        out.push_back(atom_value(e.atom, frame, &e));
        continue;
      }
      for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
        for (const auto& inner : e.effects) out.push_back(atom_value(inner.atom, frame, &inner));
    }
  };
  collect(op.del, del);
  collect(op.add, add);
  for (TermId a : del)
    if (!apply_atom<kExtras>(a, false, false)) return false;
  for (TermId a : add) apply_atom<kExtras>(a, true, false);
  return true;
}

bool Search::goal_holds(const lang::Expr& goal, uint32_t vars) {
  const logic::Engine::Mark mark = engine_.mark();
  const bool holds = engine_.solve(goal, engine_.alloc_frame(vars), true);
  engine_.restore(mark);
  return holds;
}

void Search::instantiate(const lang::TaskTree& t, uint32_t frame, std::vector<TermId>& out) {
  if (t.is_atom) {
    out.push_back(engine_.resolve(t.task, frame));
    return;
  }
  for (const auto& c : t.children) instantiate(c, frame, out);
}

void Search::record_plan(uint32_t part) {
  ++result_.plans_found;
  Plan plan;
  plan.steps = steps_;
  plan.cost = cost_;
  plan.part = part;
  if (!limits_.keep_plans && !limits_.optimize_cost) {
    streamed_ = std::move(plan);
    return;
  }
  // Decomposition tree: every task node, linked to the compound task that created it.
  std::vector<uint32_t> tree_index(net_.size(), kNone);
  for (uint32_t i = 0; i < net_.size(); ++i) {
    const TaskNode& n = net_.node(i);
    if (!n.is_task) continue;
    tree_index[i] = static_cast<uint32_t>(plan.tree.nodes.size());
    TreeNode t;
    t.task = n.task;
    t.primitive = n.primitive;
    t.method = n.method;
    t.branch = n.branch;
    t.step = n.step;
    plan.tree.nodes.push_back(t);
    if (n.tree_parent == kNone) plan.tree.roots.push_back(tree_index[i]);
    else plan.tree.nodes[tree_index[n.tree_parent]].children.push_back(tree_index[i]);
  }
  result_.plans.push_back(std::move(plan));
  if (limits_.keep_final_states) result_.final_states.push_back(state_.atoms());
}

bool Search::run(const std::vector<TermId>& atoms, const lang::TaskTree& tasks, uint32_t part, const lang::Expr* goal, uint32_t goal_vars,
                 bool held_atoms) {
  goal_ = goal;
  goal_vars_ = goal_vars;
  loops_ = limits_.loop_detection.value_or(false);
  visited_ = loops_ && limits_.prune_visited.value_or(false) && limits_.max_plans == 1 && !limits_.optimize_cost;
  task_repeats_ = loops_ && limits_.prune_task_repeats.value_or(false);
  prune_ = limits_.prune_unreachable.value_or(false);
  if (prune_) reach_ = analyse_reachability(domain_, terms_, atoms);
  if (task_repeats_ && hddl_) {
    std::vector<TermId> roots;
    problem_tasks(tasks, roots);
    std::vector<lang::SymbolId> names;
    for (TermId t : roots) names.push_back(terms_.symbol_of(terms_.head(t)));
    calls_ = find_recursive_calls(domain_, terms_, names);
  }
  if (!held_atoms) {
    for (TermId a : atoms)
      if (state_.add(a) && loops_) add_key(state_key_, element_key(kAtomTag, a));
  } else if (loops_) {
    for (TermId a : state_.atoms()) add_key(state_key_, element_key(kAtomTag, a));
  }
  net_.reset(tasks, terms_);
  if (loops_) {
    sequence_ = totally_ordered(domain_, tasks);
    if (sequence_) {
      instantiated_.clear();
      problem_tasks(tasks, instantiated_);
      open_tasks_ = static_cast<uint32_t>(instantiated_.size());
      for (uint32_t i = 0; i < open_tasks_; ++i) task_in(instantiated_[i], open_tasks_ - 1 - i);
    }
  }
  plans_this_part_ = 0;
  return loops_ || prune_ ? search_loop<true>(part) : search_loop<false>(part);
}

template <bool kExtras>
bool Search::search_loop(uint32_t part) {
  const uint64_t wanted = limits_.max_plans;
  stack_.clear();
  stack_.push_back(Frame{});
  uint64_t ticks = 0;
  auto push_child = [&](uint32_t scope, uint32_t after = kNone) {
    Frame child;
    child.scope = scope;
    child.after = after;
    stack_.push_back(child);
  };
  // A user function that fails is reported at the node that called it; the try costs
  // nothing while nothing is thrown.
  try {
  while (!stack_.empty()) {
    // The clock is read every 256 steps (a step is well under a microsecond to a few
    // microseconds): often enough that the limit holds to a few milliseconds.
    if ((++ticks & 255) == 0) {
      if (out_of_time()) {
        result_.status = SearchStatus::TIME_LIMIT;
        return false;
      }
      if (limits_.memory_limit_bytes && over_memory()) {
        result_.status = SearchStatus::MEMORY_LIMIT;
        return false;
      }
    }
    Frame& f = stack_.back();
    switch (f.phase) {
      case Phase::START: {
        ++result_.stats.nodes;
        if (limits_.node_limit && result_.stats.nodes > limits_.node_limit) {
          result_.status = SearchStatus::NODE_LIMIT;
          return false;
        }
        if (stack_.size() > result_.stats.max_depth) result_.stats.max_depth = stack_.size();
        if (limits_.optimize_cost && cost_ >= bound()) {
          ++result_.stats.pruned;
          stack_.pop_back();
          break;
        }
        if (f.after != kNone) net_.first_tasks_after(f.after, scratch_);
        else net_.first_tasks(f.scope, scratch_);
        if (scratch_.empty() && f.scope != net_.root()) {
          f.scope = net_.root();
          net_.first_tasks(f.scope, scratch_);
        }
        // SHOP2's order: the choice after a decomposition is among its subtasks. With a
        // list that is not ordered above it, other tasks may be ready, and HDDL would
        // let them come first (search/completeness.h).
        if (hddl_ && f.scope != net_.root() && !net_.node(f.scope).ordered_path) ++result_.stats.scope_limited;
        if (scratch_.empty() && goal_ && !goal_holds(*goal_, goal_vars_)) {
          ++result_.stats.goal_rejections;
          ++result_.stats.backtracks;
          stack_.pop_back();
          break;
        }
        if (scratch_.empty() && limits_.optimize_cost) {
          if (!keep_cheapest(part)) return false;
          stack_.pop_back();
          break;
        }
        if (scratch_.empty()) {
          record_plan(part);
          ++plans_this_part_;
          const Plan& found = limits_.keep_plans ? result_.plans.back() : streamed_;
          if (on_plan_ && !on_plan_(found)) return false;
          if (wanted != 0 && plans_this_part_ >= wanted) return true;
          stack_.pop_back();
          break;
        }
        if (kExtras && !open_knots_.empty()) forget_tried_calls_once_done();
        if (loops_ && limits_.memory_limit_bytes && keys_would_pass_memory_limit()) {
          result_.status = SearchStatus::MEMORY_LIMIT;
          return false;
        }
        if (loops_ && repeats_on_path(f.scope)) {
          ++result_.stats.loops_pruned;
          stack_.pop_back();
          ++result_.stats.backtracks;
          break;
        }
        if (limits_.max_depth && stack_.size() > limits_.max_depth) {
          depth_cut_ = true;
          stack_.pop_back();
          ++result_.stats.backtracks;
          break;
        }
        f.cand_begin = static_cast<uint32_t>(candidates_.size());
        f.cand_end = static_cast<uint32_t>(scratch_.size());
        f.cand_idx = 0;
        f.task = scratch_.front();
        f.phase = Phase::NEXT_CANDIDATE;
        break;
      }
      case Phase::NEXT_CANDIDATE: {
        if (f.cand_idx == f.cand_end) {
          if (f.listed) candidates_.resize(f.cand_begin);
          stack_.pop_back();
          ++result_.stats.backtracks;
          break;
        }
        if (f.cand_idx > 0) {
          if (!f.listed) list_candidates(f);
          f.listed = true;
          f.task = candidates_[f.cand_begin + f.cand_idx];
        }
        ++f.cand_idx;
        f.alt = 0;
        if (net_.node(f.task).primitive) {
          f.net_mark = net_.mark();
          if (kExtras && loops_) loops_finish(f.task);
          net_.finish(f.task);
          f.phase = Phase::OP_ALT;
        } else {
          f.phase = Phase::M_ALT;
        }
        break;
      }
      case Phase::OP_ALT: {
        const auto* ops = operators_of(net_.node(f.task).name);
        if (!ops || f.alt >= ops->size()) {
          net_.undo_to(f.net_mark);
          if (kExtras && loops_) loops_restore_net();
          f.phase = Phase::NEXT_CANDIDATE;
          break;
        }
        if (kExtras && prune_ && operator_dead(f.task, f.alt)) {
          ++result_.stats.unreachable_pruned;
          ++f.alt;
          break;
        }
        const lang::Operator& op = domain_.operators[(*ops)[f.alt]];
        f.head_mark = engine_.mark();
        f.frame = engine_.alloc_frame(op.vars.count());
        if (!engine_.unify(op.head, f.frame, net_.node(f.task).task, kFreeFrame) || !start_pre(f, op.pre, op.vars.count())) {
          engine_.restore(f.head_mark);
          ++f.alt;
          break;
        }
        f.phase = Phase::OP_APPLY;
        break;
      }
      case Phase::OP_APPLY: {
        const lang::Operator& op = domain_.operators[(*operators_of(net_.node(f.task).name))[f.alt]];
        f.state_mark = static_cast<uint32_t>(state_.mark());
        if (kExtras && loops_) loops_save_state();
        if (apply<kExtras>(op, f.frame)) {
          PlanStep step;
          step.action = engine_.resolve(op.head, f.frame);
          step.cost = engine_.eval_number(op.cost, f.frame, "the operator's cost");
          if (limits_.optimize_cost && step.cost < 0)
            throw PlanningError(op.pos.to_string() + ": the cost of " + lang::term_text(terms_, step.action) + " is " + lang::format_number(step.cost) +
                                "; finding the cheapest plan needs non-negative operator costs");
          if (limits_.optimize_cost && cost_ + step.cost >= bound()) {
            ++result_.stats.pruned;
            state_.undo_to(f.state_mark);
            if (kExtras && loops_) loops_restore_state();
            f.phase = Phase::OP_NEXT;
            break;
          }
          net_.set_step(f.task, static_cast<uint32_t>(steps_.size()));
          steps_.push_back(step);
          cost_ += step.cost;
          f.phase = Phase::OP_CHILD_DONE;
          push_child(net_.root(), f.task);
        } else {
          state_.undo_to(f.state_mark);
          if (kExtras && loops_) loops_restore_state();
          f.phase = Phase::OP_NEXT;
        }
        break;
      }
      case Phase::OP_CHILD_DONE: {
        cost_ -= steps_.back().cost;
        steps_.pop_back();
        state_.undo_to(f.state_mark);
        if (kExtras && loops_) loops_restore_state();
        f.phase = Phase::OP_NEXT;
        break;
      }
      case Phase::OP_NEXT: {
        if (next_pre(f)) {
          f.phase = Phase::OP_APPLY;
        } else {
          engine_.restore(f.head_mark);
          ++f.alt;
          f.phase = Phase::OP_ALT;
        }
        break;
      }
      case Phase::M_ALT: {
        const auto* ms = methods_of(net_.node(f.task).name);
        if (!ms || f.alt >= ms->size()) {
          f.phase = Phase::NEXT_CANDIDATE;
          break;
        }
        if (kExtras && task_repeats_ && f.alt == 0 && repeats_open_decomposition(f.task)) {
          ++result_.stats.loops_pruned;
          ++result_.stats.task_repeats_pruned;
          f.phase = Phase::NEXT_CANDIDATE;
          break;
        }
        const lang::Method& m = domain_.methods[(*ms)[f.alt]];
        f.head_mark = engine_.mark();
        f.frame = engine_.alloc_frame(m.vars.count());
        if (!engine_.unify(m.head, f.frame, net_.node(f.task).task, kFreeFrame)) {
          engine_.restore(f.head_mark);
          ++f.alt;
          break;
        }
        f.branch = 0;
        f.found = false;
        f.phase = Phase::M_BRANCH;
        break;
      }
      case Phase::M_BRANCH: {
        const lang::Method& m = domain_.methods[(*methods_of(net_.node(f.task).name))[f.alt]];
        // Branches are if-then-else: once one had a satisfier, the rest are never tried.
        if (f.found || f.branch >= m.branches.size()) {
          engine_.restore(f.head_mark);
          ++f.alt;
          f.phase = Phase::M_ALT;
          break;
        }
        if (kExtras && prune_) {
          // A branch whose precondition never holds is passed over, as its failing
          // precondition would be. One whose subtasks never complete still stops the
          // branches after it when its precondition holds (if-then-else), unless it is last.
          uint8_t fate = branch_fate(f.task, f.alt, f.branch);
          if (fate == PRECONDITION_NEVER_HOLDS || (fate == SUBTASK_NEVER_COMPLETES && f.branch + 1 == m.branches.size())) {
            ++result_.stats.unreachable_pruned;
            ++f.branch;
            break;
          }
        }
        if (start_pre(f, branch_pre(m.branches[f.branch], f.task), m.vars.count())) f.phase = Phase::M_EXPAND;
        else ++f.branch;
        break;
      }
      case Phase::M_EXPAND: {
        uint32_t mi = (*methods_of(net_.node(f.task).name))[f.alt];
        const lang::Method& m = domain_.methods[mi];
        const lang::TaskTree& subtasks = m.branches[f.branch].tasks;
        if (kExtras && prune_ && branch_fate(f.task, f.alt, f.branch) == SUBTASK_NEVER_COMPLETES) {
          ++result_.stats.unreachable_pruned;
          if (f.pre->mode == Precondition::Mode::SORT_BY) solutions_.resize(f.sol_begin);
          f.found = true;
          f.phase = Phase::M_BRANCH;
          break;
        }
        if (kExtras && task_repeats_ && marks_call(mi) &&
            ((calls_[mi].remembered && tried_calls_.count(call_key(mi, f.frame))) || repeats_open_call(mi, f.frame, f.task))) {
          ++result_.stats.loops_pruned;
          ++result_.stats.task_repeats_pruned;
          f.phase = Phase::M_NEXT;
          break;
        }
        instantiated_.clear();
        instantiate(subtasks, f.frame, instantiated_);
        if (kExtras && loops_) loops_expand(f.task);
        if (kExtras && task_repeats_) open_decomposition(f.task);
        f.net_mark = net_.mark();
        net_.expand(f.task, subtasks, instantiated_, mi, f.branch, limits_.compat == Compat::JSHOP2);
        if (kExtras && task_repeats_ && marks_call(mi)) {
          open_call(mi, f.frame, f.task);
          if (calls_[mi].remembered) {
            tried_calls_.insert(call_key(mi, f.frame));
            open_knots_.emplace_back(net_.child(f.task, calls_[mi].subtask), stack_.size());
          }
        }
        f.phase = Phase::M_CHILD_DONE;
        push_child(f.task);
        break;
      }
      case Phase::M_CHILD_DONE: {
        f.found = true;
        if (kExtras && task_repeats_) {
          const uint32_t mi = (*methods_of(net_.node(f.task).name))[f.alt];
          if (marks_call(mi)) close_call(mi, f.frame, f.task);
          if (!open_knots_.empty() && open_knots_.back().second == stack_.size()) open_knots_.pop_back();
        }
        net_.undo_to(f.net_mark);
        if (kExtras && task_repeats_) close_decomposition(f.task);
        if (kExtras && loops_) loops_restore_net();
        f.phase = Phase::M_NEXT;
        break;
      }
      case Phase::M_NEXT: {
        if (next_pre(f)) {
          f.phase = Phase::M_EXPAND;
        } else {
          ++f.branch;
          f.phase = Phase::M_BRANCH;
        }
        break;
      }
    }
  }
  } catch (const logic::UserFunctionError& e) {
    throw_user_error(e);
  }
  const uint64_t found = limits_.optimize_cost ? result_.plans.size() : plans_this_part_;
  if (depth_cut_ && (wanted == 0 || found < wanted)) result_.status = SearchStatus::DEPTH_LIMIT;
  if (limits_.optimize_cost) result_.optimal = !depth_cut_;
  return true;
}

}  // namespace

namespace {
std::string one_line(const std::string& message, const diag::SourcePos& pos, const std::vector<std::string>& context) {
  std::string out = pos.known() ? pos.to_string() + ": " + message : message;
  for (const auto& c : context) out += ", " + c;
  return out;
}
}  // namespace

PlanningError::PlanningError(const std::string& message, diag::SourcePos pos, std::vector<std::string> context)
    : std::runtime_error(one_line(message, pos, context)), diagnostic_{diag::Severity::ERROR, pos, message, std::move(context)} {}

Planner::Planner(const lang::Model& model, const logic::FunctionTable& functions) : model_(model), functions_(functions) {}

SearchLimits resolve_search_defaults(const SearchLimits& limits, const lang::Model& model) {
  SearchLimits l = limits;
  const bool hddl = model.domain.language == lang::Language::HDDL;
  if (!l.loop_detection) l.loop_detection = hddl;
  if (!l.prune_visited) l.prune_visited = hddl;
  if (!l.prune_task_repeats) l.prune_task_repeats = hddl;
  if (!l.prune_unreachable) l.prune_unreachable = hddl;
  if (!l.strategy) l.strategy = SearchStrategy::DEPTH_FIRST;
  return l;
}

namespace {

// `kept`, when given and not in use, is the state to plan on, brought to `atoms`; else
// the search builds its own.
SearchResult one_pass(const lang::Model& model, const logic::FunctionTable& functions, const std::vector<TermId>& atoms, const lang::TaskTree& tasks,
                      const SearchLimits& limits, uint32_t part, const std::function<bool(const Plan&)>& on_plan, const lang::Expr* goal,
                      uint32_t goal_vars, state::ReusableState* kept) {
  SearchResult result;
  auto start = Clock::now();
  const bool reuse = kept && kept->take();
  std::optional<state::State> own;
  state::State& st = reuse ? kept->hold(atoms) : own.emplace(*model.terms);
  struct Release {
    state::ReusableState* kept;
    ~Release() {
      if (kept) kept->release();
    }
  } release{reuse ? kept : nullptr};
  {
    Search search(model, functions, st, limits, result, on_plan);
    try {
      search.run(atoms, tasks, part, goal, goal_vars, reuse);
      result.stats.satisfier_checks = search.satisfier_checks();
    } catch (const logic::EvalError& e) {
      throw PlanningError(e.what());
    }
  }
  result.stats.iterations = 1;
  result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

// Iterative deepening: depth-first passes under a depth bound that doubles. A pass that
// finds the plans asked for, or that no bound cut (every branch explored), is the last.
// The plans are those of the last pass, handed to on_plan only then, since a pass that
// falls short finds again, in the next pass, every plan it found.
SearchResult deepening(const lang::Model& model, const logic::FunctionTable& functions, const std::vector<TermId>& atoms, const lang::TaskTree& tasks,
                       const SearchLimits& limits, uint32_t part, const std::function<bool(const Plan&)>& on_plan, const lang::Expr* goal,
                       uint32_t goal_vars, state::ReusableState* kept) {
  auto start = Clock::now();
  SearchLimits pass = limits;
  pass.keep_plans = true;
  // A node first met deep, and cut by the bound, may have a plan when met higher up: under
  // a depth bound only repeats on the path may be pruned.
  pass.prune_visited = false;
  SearchStats total;
  uint64_t bound = std::max<uint64_t>(1, limits.initial_depth_bound);
  const std::function<bool(const Plan&)> none;
  SearchResult r;
  while (true) {
    const bool last_bound = limits.max_depth && bound >= limits.max_depth;
    pass.max_depth = last_bound ? limits.max_depth : bound;
    if (limits.time_limit_seconds > 0) {
      double used = std::chrono::duration<double>(Clock::now() - start).count();
      if (used >= limits.time_limit_seconds) {
        r = SearchResult{};
        r.status = SearchStatus::TIME_LIMIT;
        break;
      }
      pass.time_limit_seconds = limits.time_limit_seconds - used;
    }
    if (limits.node_limit) {
      if (total.nodes >= limits.node_limit) {
        r = SearchResult{};
        r.status = SearchStatus::NODE_LIMIT;
        break;
      }
      pass.node_limit = limits.node_limit - total.nodes;
    }
    r = one_pass(model, functions, atoms, tasks, pass, part, none, goal, goal_vars, kept);
    total.nodes += r.stats.nodes;
    total.backtracks += r.stats.backtracks;
    total.satisfier_checks += r.stats.satisfier_checks;
    total.max_depth = std::max(total.max_depth, r.stats.max_depth);
    total.pruned += r.stats.pruned;
    total.bound_improvements += r.stats.bound_improvements;
    total.loops_pruned += r.stats.loops_pruned;
    total.unreachable_pruned += r.stats.unreachable_pruned;
    total.goal_rejections += r.stats.goal_rejections;
    total.task_repeats_pruned += r.stats.task_repeats_pruned;
    total.scope_limited += r.stats.scope_limited;
    ++total.iterations;
    // DEPTH_LIMIT: a branch was cut and fewer plans than asked for were found.
    if (r.status != SearchStatus::DEPTH_LIMIT || last_bound) break;
    bound *= 2;
  }
  r.stats = total;
  if (!limits.keep_plans) r.plans_found = r.plans.size();
  if (on_plan) {
    for (const auto& p : r.plans)
      if (!on_plan(p)) break;
  }
  if (!limits.keep_plans) r.plans.clear();
  r.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace

SearchResult Planner::plan_part(const std::vector<TermId>& atoms, const lang::TaskTree& tasks, const SearchLimits& limits, uint32_t part,
                               const lang::Expr* goal, uint32_t goal_vars) {
  return plan_part_on(atoms, tasks, limits, part, goal, goal_vars, reuse_state_ ? &kept_.get(*model_.terms) : nullptr);
}

SearchResult Planner::plan_part_on(const std::vector<TermId>& atoms, const lang::TaskTree& tasks, const SearchLimits& limits, uint32_t part,
                                   const lang::Expr* goal, uint32_t goal_vars, state::ReusableState* kept) {
  SearchLimits l = resolve_search_defaults(limits, model_);
  return search_completing(l, [&](const SearchLimits& x) {
    if (*x.strategy == SearchStrategy::ITERATIVE_DEEPENING) return deepening(model_, functions_, atoms, tasks, x, part, on_plan, goal, goal_vars, kept);
    return one_pass(model_, functions_, atoms, tasks, x, part, on_plan, goal, goal_vars, kept);
  });
}

SearchResult Planner::plan(const lang::Problem& problem, const SearchLimits& limits) {
  SearchResult total;
  auto start = Clock::now();
  for (uint32_t i = 0; i < problem.parts.size(); ++i) {
    SearchLimits l = limits;
    if (limits.time_limit_seconds > 0) {
      double used = std::chrono::duration<double>(Clock::now() - start).count();
      l.time_limit_seconds = std::max(1e-9, limits.time_limit_seconds - used);
    }
    const lang::ProblemPart& pp = problem.parts[i];
    // Each part once, from its own state: nothing to keep (and its memory is freed
    // before the plans are written).
    SearchResult r = plan_part_on(pp.atoms, pp.tasks, l, i, pp.goal ? &*pp.goal : nullptr, pp.goal_vars.count(), nullptr);
    for (auto& p : r.plans) total.plans.push_back(std::move(p));
    total.plans_found += r.plans_found;
    for (auto& st : r.final_states) total.final_states.push_back(std::move(st));
    total.stats.pruned += r.stats.pruned;
    total.stats.bound_improvements += r.stats.bound_improvements;
    total.stats.loops_pruned += r.stats.loops_pruned;
    total.stats.unreachable_pruned += r.stats.unreachable_pruned;
    total.stats.iterations += r.stats.iterations;
    total.optimal = (i == 0 || total.optimal) && r.optimal;
    total.stats.nodes += r.stats.nodes;
    total.stats.backtracks += r.stats.backtracks;
    total.stats.satisfier_checks += r.stats.satisfier_checks;
    total.stats.max_depth = std::max(total.stats.max_depth, r.stats.max_depth);
    total.stats.goal_rejections += r.stats.goal_rejections;
    total.stats.task_repeats_pruned += r.stats.task_repeats_pruned;
    total.stats.scope_limited += r.stats.scope_limited;
    total.stats.researches += r.stats.researches;
    if (r.status != SearchStatus::COMPLETE) {
      total.status = r.status;
      if (r.status != SearchStatus::DEPTH_LIMIT && r.status != SearchStatus::INCOMPLETE) break;
    }
  }
  total.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return total;
}

}  // namespace chop::search
