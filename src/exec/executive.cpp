#include "exec/executive.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "lang/printer.h"
#include "priority/optimal_order.h"

namespace chop::exec {

using lang::TermId;

const char* order_name(Order o) { return o == Order::OPTIMAL ? "optimal" : "table"; }

bool parse_order(std::string_view name, Order& out) {
  if (name == "table") out = Order::TABLE;
  else if (name == "optimal") out = Order::OPTIMAL;
  else return false;
  return true;
}

Executive::Executive(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                     std::vector<TermId> initial_world, ExecutiveOptions options)
    : model_(model), functions_(functions), table_(table), options_(std::move(options)), planner_(model, functions), world_(std::move(initial_world)) {
  finished_.set_categories(table_);
}

std::string Executive::text(TermId t) const { return lang::term_text(*model_.terms, t); }

double Executive::duration_of(TermId action, double cost) const { return options_.duration ? options_.duration(action, cost) : cost; }

void Executive::add_log(double time, LogKind kind, int request, std::string text) {
  LogEntry e{time, kind, request, std::move(text)};
  if (options_.on_log) options_.on_log(e);
  if (options_.log) log_.push_back(std::move(e));
}

bool Executive::idle() const { return !running_ && open_.empty(); }

void Executive::finished_now(uint32_t r) {
  if (options_.keep_finished > 0) finished_.add(r);
}

// Called at the end of each call that changes the executive. A finished request still
// named by the current plan (a cancelled one whose action is running, one served by a
// shared JSHOP2 segment) is held until the plan lets it go. Retired requests take no
// part in any decision: only open requests are planned and ordered.
void Executive::retire_finished() {
  if (!finished_.over(options_.keep_finished)) return;
  std::vector<uint32_t> named;
  if (running_) named.push_back(running_->request);
  for (const Segment& s : agenda_) {
    named.insert(named.end(), s.requests.begin(), s.requests.end());
    named.insert(named.end(), s.step_request.begin(), s.step_request.end());
  }
  finished_.retire(requests_, options_.keep_finished, std::move(named), now_);
}

uint32_t Executive::submit(TermId task, double time, double deadline) {
  now_ = std::max(now_, time);
  Request r;
  r.id = requests_.issued();
  r.task = task;
  r.arrival = time;
  r.deadline = deadline;
  r.work = {task};
  const lang::TermStore& ts = *model_.terms;
  std::string detail = classify_request(r, model_, table_, options_.preempt_rank);
  uint32_t id = requests_.add(std::move(r)).id;
  add_log(time, LogKind::ARRIVE, static_cast<int>(id), text(task) + " arrives" + detail);
  if (!is_task_term(ts, task)) {
    mark_impossible(id, time, text(task) + " is not a ground task (name args...)");
    retire_finished();
    return id;
  }
  open_.push_back(id);
  dirty_ = true;
  retire_finished();
  return id;
}

void Executive::change_world(const WorldChange& change, double time) {
  now_ = std::max(now_, time);
  world_.apply(change);
  std::string t = "world:";
  for (TermId a : change.del) t += " -" + text(a);
  for (TermId a : change.add) t += " +" + text(a);
  add_log(time, LogKind::CHANGE, -1, std::move(t));
  dirty_ = true;
  retire_finished();
}

std::optional<NextAction> Executive::next_action(double time) {
  if (running_) throw std::logic_error("next_action() while an action is running");
  now_ = std::max(now_, time);
  if (options_.replan_every_action) dirty_ = true;
  // Each pass either returns, or replans (at most once unless a planned action turns
  // out not to apply, which marks its request impossible and so makes progress).
  for (int guard = 0; guard < 100000; ++guard) {
    finish_requests(time);
    if (dirty_ || (agenda_.empty() && !open_.empty())) {
      replan(time);
      dirty_ = false;
      finish_requests(time);
      if (dirty_ && options_.choose) continue;  // a request needed no action: choose again
    }
    if (agenda_.empty()) {
      retire_finished();
      return std::nullopt;
    }
    Segment& s = agenda_.front();
    if (s.executed >= s.plan.steps.size()) continue;
    const search::PlanStep& step = s.plan.steps[s.executed];
    uint32_t r = s.step_request[s.executed];
    std::string why;
    std::optional<ActionEffects> fx = action_effects(model_, functions_, world_.atoms(), step.action, &why);
    if (!fx) {
      mark_impossible(r, time, "its planned action " + text(step.action) + " does not apply: " + why);
      dirty_ = true;
      continue;
    }
    Request& q = requests_[r];
    if (q.start < 0) q.start = time;
    q.status = RequestStatus::RUNNING;
    current_ = static_cast<int>(r);
    running_ = NextAction{step.action, step.cost, r};
    running_effects_ = std::move(fx);
    running_start_ = time;
    add_log(time, LogKind::START, static_cast<int>(r), "start " + text(step.action) + " for " + text(q.task));
    retire_finished();
    return running_;
  }
  throw std::logic_error("the executive made no progress");
}

void Executive::action_done(double time) {
  if (!running_) throw std::logic_error("action_done() with no action running");
  now_ = std::max(now_, time);
  world_.apply(running_effects_->changes);
  Request& q = requests_[running_->request];
  ++q.actions;
  add_log(time, LogKind::FINISH, static_cast<int>(q.id), "finish " + text(running_->action));
  ++agenda_.front().executed;
  running_.reset();
  running_effects_.reset();
  finish_requests(time);
  retire_finished();
}

void Executive::action_failed(const WorldChange& change, double time, const std::string& why) {
  if (!running_) throw std::logic_error("action_failed() with no action running");
  now_ = std::max(now_, time);
  world_.apply(change);
  Request& q = requests_[running_->request];
  ++q.actions;
  ++q.failures;
  std::string t = text(running_->action) + " failed";
  if (!why.empty()) t += " (" + why + ")";
  for (TermId a : change.del) t += " -" + text(a);
  for (TermId a : change.add) t += " +" + text(a);
  add_log(time, LogKind::FAIL, static_cast<int>(q.id), std::move(t));
  running_.reset();
  running_effects_.reset();
  dirty_ = true;
  retire_finished();
}

void Executive::finish_requests(double time) {
  while (!agenda_.empty()) {
    Segment& s = agenda_.front();
    for (std::size_t i = 0; i < s.requests.size(); ++i) {
      Request& q = requests_[s.requests[i]];
      if (is_finished(q.status)) continue;
      if (s.last_step[i] >= static_cast<int>(s.executed)) continue;
      q.status = RequestStatus::DONE;
      if (q.start < 0) q.start = time;
      q.finish = time;
      q.work.clear();
      open_.erase(std::find(open_.begin(), open_.end(), q.id));
      finished_now(q.id);
      if (current_ == static_cast<int>(q.id)) current_ = -1;
      if (options_.choose) dirty_ = true;  // the robot is free: a moment of choice
      add_log(time, LogKind::DONE, static_cast<int>(q.id), text(q.task) + " done, response " + fmt_time(q.finish - q.arrival));
    }
    if (s.executed < s.plan.steps.size()) break;
    agenda_.erase(agenda_.begin());
  }
}

void Executive::mark_impossible(uint32_t r, double time, std::string reason) {
  Request& q = requests_[r];
  q.status = RequestStatus::IMPOSSIBLE;
  q.finish = time;
  q.reason = std::move(reason);
  q.work.clear();
  if (auto it = std::find(open_.begin(), open_.end(), r); it != open_.end()) open_.erase(it);
  finished_now(r);
  if (current_ == static_cast<int>(r)) current_ = -1;
  drop_from_agenda(r);
  add_log(time, LogKind::IMPOSSIBLE, static_cast<int>(r), text(q.task) + " impossible: " + q.reason);
}

// Segments that serve the request alone go; shared ones are replanned.
void Executive::drop_from_agenda(uint32_t r) {
  for (auto it = agenda_.begin(); it != agenda_.end();) {
    if (std::find(it->requests.begin(), it->requests.end(), r) == it->requests.end()) {
      ++it;
    } else if (it->requests.size() == 1) {
      it = agenda_.erase(it);
    } else {
      dirty_ = true;
      ++it;
    }
  }
}

bool Executive::cancel(uint32_t r, double time) {
  if (r >= requests_.issued()) throw std::out_of_range("no request " + std::to_string(r));
  if (requests_.retired(r)) return false;  // it finished
  Request& q = requests_[r];
  if (is_finished(q.status)) return false;
  now_ = std::max(now_, time);
  q.status = RequestStatus::CANCELLED;
  q.finish = time;
  q.work.clear();
  if (auto it = std::find(open_.begin(), open_.end(), r); it != open_.end()) open_.erase(it);
  finished_now(r);
  if (current_ == static_cast<int>(r)) current_ = -1;
  // The segment of a running action stays until the action is reported (action_done()
  // advances it); the replan at the next boundary leaves the request out.
  if (!(running_ && running_->request == r)) drop_from_agenda(r);
  dirty_ = true;
  add_log(time, LogKind::CANCEL, static_cast<int>(r), text(q.task) + " cancelled");
  retire_finished();
  return true;
}

std::vector<Executive::PlannedStep> Executive::planned_steps() const {
  std::vector<PlannedStep> out;
  for (const Segment& s : agenda_)
    for (uint32_t k = s.executed; k < s.plan.steps.size(); ++k) {
      uint32_t r = s.step_request[k];
      if (is_finished(requests_[r].status) && !(running_ && &s == &agenda_.front() && k == s.executed)) continue;
      out.push_back({s.plan.steps[k].action, s.plan.steps[k].cost, r, running_.has_value() && &s == &agenda_.front() && k == s.executed});
    }
  return out;
}

bool Executive::before(const Request& a, const Request& b) const {
  if (options_.policy == Policy::PRIORITY) {
    int ra = rank_key(a), rb = rank_key(b);
    if (ra != rb) return ra < rb;
    if (a.table_time != b.table_time) return a.table_time < b.table_time;
  }
  if (a.arrival != b.arrival) return a.arrival < b.arrival;
  return a.id < b.id;
}

std::vector<TermId> Executive::remaining_work(uint32_t r) const {
  for (const Segment& s : agenda_) {
    auto pos = std::find(s.requests.begin(), s.requests.end(), r);
    if (pos != s.requests.end()) return exec::remaining_work(s, static_cast<std::size_t>(pos - s.requests.begin()), s.executed);
  }
  return requests_[r].work;
}

std::optional<search::Plan> Executive::plan_tasks(const std::vector<TermId>& atoms, const lang::TaskTree& tasks, std::string& why) {
  ++stats_.planner_calls;
  search::SearchResult res;
  try {
    res = planner_.plan_part(atoms, tasks, options_.limits);
  } catch (const search::PlanningError& e) {
    why = std::string("planning error: ") + e.what();
    return std::nullopt;
  }
  stats_.nodes += res.stats.nodes;
  if (!res.plans.empty()) return std::move(res.plans.front());
  switch (res.status) {
    case search::SearchStatus::NODE_LIMIT: why = "the search gave up at its node limit (" + std::to_string(res.stats.nodes) + " nodes)"; break;
    case search::SearchStatus::TIME_LIMIT: why = "the search gave up at its time limit"; break;
    case search::SearchStatus::DEPTH_LIMIT: why = "the search gave up at its depth limit"; break;
    case search::SearchStatus::MEMORY_LIMIT: why = "the search gave up at its memory limit"; break;
    case search::SearchStatus::INCOMPLETE: why = "no decomposition found, but the search pruned with rules that can lose plans (docs/search.md)"; break;
    case search::SearchStatus::COMPLETE: why = "no decomposition exists from the current state (" + std::to_string(res.stats.nodes) + " search nodes)"; break;
  }
  return std::nullopt;
}

bool Executive::plan_alone(uint32_t r, World& projected, std::string& why) {
  Request& q = requests_[r];
  const lang::TermStore& ts = *model_.terms;
  auto tree_of = [&](const std::vector<TermId>& work) {
    lang::TaskTree t = list_tree(true);
    for (TermId w : work) t.children.push_back(atom_tree(ts, w, false));
    return t;
  };
  std::optional<search::Plan> plan;
  std::string search_why;
  const bool partial = !(q.work.size() == 1 && q.work[0] == q.task);
  // OPTIMAL: the ordering has planned most requests from the states they start in; the
  // key is theirs (see order_optimally()).
  uint32_t memo_state = 0, memo_work = 0;
  const bool memo = options_.policy == Policy::PRIORITY && options_.order == Order::OPTIMAL && !q.work.empty();
  if (memo) {
    lang::TaskTree alone = list_tree(true), whole = list_tree(true);
    alone.children.push_back(tree_of(q.work));
    whole.children.push_back(atom_tree(ts, q.task, false));
    memo_state = memo_.state_id(projected.atoms());
    memo_work = memo_.work_id(alone, partial ? &whole.children.front() : nullptr);
    if (const priority::TimerMemo::Run* run = memo_.find(memo_state, memo_work); run && run->ok) {
      plan = run->plan;
      if (run->fell_back) q.work = {q.task};
      ++memo_.hits;
    }
  }
  bool planned_here = !plan;
  if (!plan && !q.work.empty()) plan = plan_tasks(projected.atoms(), tree_of(q.work), search_why);
  if (!plan && partial) {
    plan = plan_tasks(projected.atoms(), tree_of({q.task}), search_why);
    if (plan) q.work = {q.task};
  }
  if (!plan) {
    why = explain_failure(model_, functions_, projected, q.task, search_why);
    return false;
  }
  Segment s;
  s.requests = {r};
  s.roots = {plan->tree.roots};
  s.last_step = {static_cast<int>(plan->steps.size()) - 1};
  s.step_request.assign(plan->steps.size(), r);
  double length = 0;
  for (const auto& step : plan->steps) {
    std::optional<ActionEffects> fx = action_effects(model_, functions_, projected, step.action, nullptr);
    if (fx) projected.apply(fx->changes);
    length += duration_of(step.action, step.cost);
  }
  if (memo && planned_here) {
    priority::TimerMemo::Run run;
    run.ok = true;
    run.fell_back = q.work.size() == 1 && q.work[0] == q.task && partial;
    run.duration = length;
    run.next = memo_.state_id(projected.atoms());
    run.plan = *plan;
    memo_.runs.emplace((static_cast<uint64_t>(memo_state) << 24) | memo_work, std::move(run));
  }
  s.plan = std::move(*plan);
  agenda_.push_back(std::move(s));
  return true;
}

void Executive::plan_in_order(const std::vector<uint32_t>& order, double time) {
  World projected = world_;
  bool ahead = false;  // some planned request ahead has steps: the world will have moved
  for (uint32_t r : order) {
    std::string why;
    if (plan_alone(r, projected, why)) {
      if (!agenda_.back().plan.steps.empty()) ahead = true;
      continue;
    }
    if (!ahead) mark_impossible(r, time, why);
  }
}

bool Executive::plan_together(const std::vector<uint32_t>& order, double) {
  const lang::TermStore& ts = *model_.terms;
  lang::TaskTree all = list_tree(false);
  std::vector<std::size_t> counts;
  for (uint32_t r : order) {
    const Request& q = requests_[r];
    if (q.work.size() == 1) {
      all.children.push_back(atom_tree(ts, q.work[0], q.preempts));
    } else {
      lang::TaskTree sub = list_tree(true);
      for (TermId w : q.work) sub.children.push_back(atom_tree(ts, w, q.preempts));
      all.children.push_back(std::move(sub));
    }
    counts.push_back(q.work.size());
  }
  std::string why;
  std::optional<search::Plan> plan = plan_tasks(world_.atoms(), all, why);
  if (!plan) return false;
  Segment s;
  s.requests = order;
  s.step_request.assign(plan->steps.size(), UINT32_MAX);
  std::size_t next_root = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::vector<uint32_t> roots(plan->tree.roots.begin() + static_cast<std::ptrdiff_t>(next_root),
                                plan->tree.roots.begin() + static_cast<std::ptrdiff_t>(next_root + counts[i]));
    next_root += counts[i];
    int last = -1;
    std::vector<uint32_t> stack = roots;
    while (!stack.empty()) {
      const search::TreeNode& n = plan->tree.nodes[stack.back()];
      stack.pop_back();
      if (n.primitive && n.step != UINT32_MAX) {
        s.step_request[n.step] = order[i];
        last = std::max(last, static_cast<int>(n.step));
      }
      for (uint32_t c : n.children) stack.push_back(c);
    }
    s.roots.push_back(std::move(roots));
    s.last_step.push_back(last);
  }
  s.plan = std::move(*plan);
  agenda_.push_back(std::move(s));
  return true;
}

void Executive::replan(double time) {
  auto t0 = std::chrono::steady_clock::now();
  ++stats_.replans;
  // The plans remembered for the optimal order: kept across replans, but bounded (a
  // count, so that the decisions stay the same under any load).
  if (!options_.remember_plans || memo_.runs.size() > kMemoRuns || memo_.states.size() > kMemoRuns || memo_.works.size() > kMemoRuns)
    memo_.clear();
  for (uint32_t r : open_) requests_[r].work = remaining_work(r);
  agenda_.clear();
  std::vector<uint32_t> order = open_;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return before(requests_[a], requests_[b]); });
  bool kept = false;  // the front of `order` keeps the robot
  if (options_.policy != Policy::JSHOP2 && current_ >= 0) {
    Request& cur = requests_[static_cast<uint32_t>(current_)];
    int cur_rank = rank_key(cur);
    const Request* by = nullptr;
    // The first emergency that plans from the world as it is takes the robot; one that
    // does not is reported impossible here (it would run first, from this same world).
    if (options_.policy == Policy::PRIORITY)
      for (uint32_t r : order) {
        if (!requests_[r].preempts || requests_[r].rank >= cur_rank) continue;
        World here = world_;
        std::string why;
        if (plan_alone(r, here, why)) {
          agenda_.clear();
          by = &requests_[r];
          break;
        }
        mark_impossible(r, time, why);
      }
    order.erase(std::remove_if(order.begin(), order.end(), [&](uint32_t r) { return requests_[r].status == RequestStatus::IMPOSSIBLE; }), order.end());
    if (by) {
      ++cur.preemptions;
      add_log(time, LogKind::PREEMPT, static_cast<int>(by->id), text(by->task) + " preempts " + text(cur.task));
      current_ = -1;
    } else {
      order.erase(std::find(order.begin(), order.end(), cur.id));
      order.insert(order.begin(), cur.id);
      kept = true;
    }
  }
  std::string ordered;  // how the optimal order was found, for the log
  if (options_.policy == Policy::PRIORITY) {
    if (options_.choose && !kept) take_choice(order, time);
    else if (options_.order == Order::OPTIMAL) ordered = order_optimally(order, kept ? 1 : 0, time);
  }
  bool together = options_.policy == Policy::JSHOP2 && !order.empty() && plan_together(order, time);
  if (!together) plan_in_order(order, time);
  if (options_.log || options_.on_log) {
    std::string t = std::string("replan (") + policy_name(options_.policy) + "):";
    if (order.empty()) t += " nothing to do";
    const char* sep = " ";
    for (uint32_t r : order) {
      const Request& q = requests_[r];
      t += sep;
      sep = "; ";
      t += text(q.task);
      if (q.status == RequestStatus::IMPOSSIBLE) {
        t += " impossible";
        continue;
      }
      std::size_t steps = 0;
      bool planned = false;
      for (const Segment& s : agenda_)
        for (std::size_t k = 0; k < s.step_request.size(); ++k)
          if (s.step_request[k] == r) ++steps;
      for (const Segment& s : agenda_)
        if (std::find(s.requests.begin(), s.requests.end(), r) != s.requests.end()) planned = true;
      if (!planned) t += " waits (does not plan after the others)";
      else t += " " + std::to_string(steps) + (steps == 1 ? " action" : " actions");
    }
    if (together) t += " [one task list]";
    if (!ordered.empty()) t += " [" + ordered + "]";
    add_log(time, LogKind::REPLAN, -1, std::move(t));
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.replan_seconds += secs;
  stats_.max_replan_seconds = std::max(stats_.max_replan_seconds, secs);
}

void Executive::take_choice(std::vector<uint32_t>& order, double time) {
  if (order.size() < 2) return;
  auto key = [&](uint32_t r) { return rank_key(requests_[r]); };
  std::vector<uint32_t> candidates;
  for (uint32_t r : order) {
    if (key(r) != key(order[0])) break;
    candidates.push_back(r);
  }
  if (candidates.size() < 2) return;
  uint32_t pick = options_.choose(*this, candidates, time);
  auto it = std::find(order.begin(), order.end(), pick);
  if (it == order.end() || key(pick) != key(order[0])) return;  // not a candidate: keep the order
  order.erase(it);
  order.insert(order.begin(), pick);
}

std::string Executive::order_optimally(std::vector<uint32_t>& order, std::size_t fixed, double time) {
  if (order.size() < fixed + 2) return "";
  const lang::TermStore& ts = *model_.terms;
  // Where and when the robot is once the request that keeps it is done.
  World projected = world_;
  double start = time;
  for (std::size_t i = 0; i < fixed; ++i) {
    std::string why;
    if (!plan_alone(order[i], projected, why)) continue;
    for (const search::PlanStep& step : agenda_.back().plan.steps) start += duration_of(step.action, step.cost);
    agenda_.pop_back();
  }
  // The rest as requested tasks, each its remaining work, timed from there.
  std::size_t n = order.size() - fixed;
  std::vector<lang::TaskTree> trees(n, list_tree(true));
  std::vector<lang::TaskTree> whole(n);  // a preempted request's whole task, as plan_alone() falls back to it
  std::vector<priority::RequestedTask> tasks(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Request& q = requests_[order[fixed + k]];
    for (TermId w : q.work.empty() ? std::vector<TermId>{q.task} : q.work) trees[k].children.push_back(atom_tree(ts, w, false));
    priority::RequestedTask& t = tasks[k];
    t.request_index = static_cast<uint32_t>(k);
    t.tree = &trees[k];
    if (!q.work.empty() && !(q.work.size() == 1 && q.work[0] == q.task)) {
      whole[k] = atom_tree(ts, q.task, false);
      t.fallback = &whole[k];
    }
    t.task = q.task;
    t.label = text(q.task);
    t.listed = q.rank > 0;
    t.category = q.category;
    t.rank = q.rank;
    t.time = q.table_time;
    t.atoms = static_cast<uint32_t>(trees[k].children.size());
    if (q.deadline >= 0) t.due = q.deadline - start;
    // An emergency is never served later than the table order would serve it.
    t.keep_reference_finish = q.preempts;
  }
  priority::OrderOptions oo;
  oo.task_search = options_.limits;
  oo.exact_max_tasks = options_.optimal_exact_max;
  oo.node_limit = options_.optimal_node_limit;
  oo.reference.resize(n);  // the table order: `order` came sorted by it
  std::iota(oo.reference.begin(), oo.reference.end(), 0u);
  oo.duration = [this](TermId a, double cost) { return duration_of(a, cost); };
  oo.memo = &memo_;
  lang::ProblemPart part;
  part.atoms = projected.atoms();
  priority::OptimalOrder best = priority::optimal_order(planner_, part, tasks, oo);
  stats_.planner_calls += best.stats.task_plans;
  stats_.nodes += best.stats.search.nodes;
  bool exact = best.method == "branch and bound";
  ++(exact ? stats_.optimal_exact : stats_.optimal_heuristic);
  // Without the table order's times there is nothing to hold the emergencies to.
  if (!best.reference.feasible) return "optimal order: the table order does not plan alone request by request, table order kept";
  if (!best.best.feasible) return "optimal order: no order of the open requests plans, table order kept";
  std::vector<uint32_t> tail;
  for (uint32_t k : best.best.order) tail.push_back(order[fixed + k]);
  std::copy(tail.begin(), tail.end(), order.begin() + static_cast<std::ptrdiff_t>(fixed));
  std::string how = "optimal order by " + best.method;
  if (best.proven_optimal) how += ", proven";
  else if (exact) how += ", stopped at its node limit: best found";
  else how += " (a category has more than " + std::to_string(options_.optimal_exact_max) + " open requests): not proven";
  return how;
}

ExecSchedule Executive::schedule() const {
  ExecSchedule out;
  out.policy = options_.policy;
  out.retired = finished_.retired();
  for (const Request& q : requests_) out.entries.push_back(entry_of(q));
  // Entries are in id order: a request of the agenda (always held) is found by bisection.
  auto entry = [&out](uint32_t id) -> ScheduleEntry& {
    return *std::lower_bound(out.entries.begin(), out.entries.end(), id, [](const ScheduleEntry& e, uint32_t v) { return e.request < v; });
  };
  // Forecast the unfinished ones from the agenda.
  double t = running_ ? running_start_ + duration_of(running_->action, running_->cost) : now_;
  for (const Segment& s : agenda_) {
    for (std::size_t i = 0; i < s.requests.size(); ++i) {
      ScheduleEntry& e = entry(s.requests[i]);
      if (is_finished(e.status)) continue;
      e.projected = true;
      if (e.start < 0) e.start = t;
      if (s.last_step[i] < static_cast<int>(s.executed)) e.finish = t;
    }
    for (uint32_t k = s.executed + (running_ && &s == &agenda_.front() ? 1u : 0u); k < s.plan.steps.size(); ++k) {
      ScheduleEntry& e = entry(s.step_request[k]);
      if (is_finished(e.status)) continue;  // a cancelled request's steps, until the next replan drops them
      if (e.start < 0 || (e.projected && e.actions == 0 && e.start > t)) e.start = t;
      t += duration_of(s.plan.steps[k].action, s.plan.steps[k].cost);
      for (std::size_t i = 0; i < s.requests.size(); ++i)
        if (s.last_step[i] == static_cast<int>(k) && !is_finished(entry(s.requests[i]).status)) entry(s.requests[i]).finish = t;
    }
  }
  finish_schedule(out, finished_.retired_totals(), requests_.issued(), now_);
  return out;
}

}  // namespace chop::exec
