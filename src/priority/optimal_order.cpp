#include "priority/optimal_order.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace chop::priority {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

// Lexicographic comparison of waiting vectors, equal within kEps.
bool lex_less(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] < b[i] - kEps) return true;
    if (a[i] > b[i] + kEps) return false;
  }
  return false;
}

// Sum of completion times of jobs with these durations done shortest first, from time 0.
double spt_sum(std::vector<double>& d) {
  std::sort(d.begin(), d.end());
  double t = 0, sum = 0;
  for (double x : d) {
    t += x;
    sum += t;
  }
  return sum;
}

double lateness(const RequestedTask& t, double finish) { return finish > t.due ? finish - t.due : 0.0; }

// The objective of a timed order: per group, highest first, its lateness then its waiting.
std::vector<double> objective(const TimedOrder& o) {
  std::vector<double> v;
  for (std::size_t g = 0; g < o.group_waiting.size(); ++g) {
    v.push_back(o.group_lateness[g]);
    v.push_back(o.group_waiting[g]);
  }
  return v;
}

// A group's cost in the heuristic: lateness, then waiting.
struct Cost {
  double late = 0, wait = 0;
  bool infinite() const { return wait == kInf; }
  bool operator<(const Cost& o) const {
    if (late < o.late - kEps) return true;
    if (late > o.late + kEps) return false;
    return wait < o.wait - kEps;
  }
};
const Cost kNoCost{kInf, kInf};

void add_search_stats(search::SearchStats& total, const search::SearchStats& s) {
  total.nodes += s.nodes;
  total.backtracks += s.backtracks;
  total.satisfier_checks += s.satisfier_checks;
  total.max_depth = std::max(total.max_depth, s.max_depth);
  total.seconds += s.seconds;
}

}  // namespace

std::vector<std::vector<uint32_t>> category_groups(const std::vector<RequestedTask>& tasks) {
  std::vector<std::vector<uint32_t>> groups;
  int last_key = INT32_MIN;
  for (uint32_t t : priority_order(tasks)) {
    const RequestedTask& r = tasks[t];
    int key = r.immediate ? 0 : (r.listed ? r.rank : INT32_MAX);
    if (groups.empty() || key != last_key || key == INT32_MAX) groups.emplace_back();
    groups.back().push_back(t);
    last_key = key;
  }
  return groups;
}

// ---------------------------------------------------------------- TaskTimer

std::size_t TimerMemo::VecHash::operator()(const std::vector<uint32_t>& v) const {
  uint64_t h = 1469598103934665603ull;
  for (uint32_t x : v) h = (h ^ x) * 1099511628211ull;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

uint32_t TimerMemo::state_id(const std::vector<lang::TermId>& atoms) {
  std::vector<lang::TermId> key = atoms;
  std::sort(key.begin(), key.end());
  auto [it, added] = ids.try_emplace(std::move(key), static_cast<uint32_t>(states.size()));
  if (added) states.push_back(atoms);
  return it->second;
}

namespace {

// A task list's content as numbers: atoms by term and mark, lists by kind and size.
void tree_key(const lang::TaskTree& t, std::vector<uint32_t>& out) {
  if (t.is_atom) {
    out.push_back(t.immediate ? 1u : 0u);
    out.push_back(t.task);
    return;
  }
  out.push_back(t.ordered ? 2u : 3u);
  out.push_back(static_cast<uint32_t>(t.children.size()));
  for (const auto& c : t.children) tree_key(c, out);
  for (const auto& p : t.predecessors) {
    out.push_back(static_cast<uint32_t>(p.size()));
    out.insert(out.end(), p.begin(), p.end());
  }
}

}  // namespace

uint32_t TimerMemo::work_id(const lang::TaskTree& tree, const lang::TaskTree* fallback) {
  std::vector<uint32_t> key;
  tree_key(tree, key);
  if (fallback) {
    key.push_back(4u);
    tree_key(*fallback, key);
  }
  return works.try_emplace(std::move(key), static_cast<uint32_t>(works.size())).first->second;
}

const TimerMemo::Run* TimerMemo::find(uint32_t state, uint32_t work) const {
  auto it = runs.find((static_cast<uint64_t>(state) << 24) | work);
  return it == runs.end() ? nullptr : &it->second;
}

void TimerMemo::clear() {
  states.clear();
  ids.clear();
  works.clear();
  runs.clear();
}

TaskTimer::TaskTimer(search::Planner& planner, const std::vector<RequestedTask>& tasks, const search::SearchLimits& limits,
                     Duration duration, TimerMemo* memo)
    : planner_(planner),
      tasks_(tasks),
      limits_(limits),
      duration_(std::move(duration)),
      memo_(memo ? *memo : own_memo_),
      cheapest_(tasks.size(), -1.0) {
  limits_.max_plans = 1;
  limits_.keep_final_states = true;
  for (uint32_t i = 0; i < tasks.size(); ++i) {
    alone_.push_back(ordered_task_list(tasks, {i}));
    fallback_.emplace_back();
    if (tasks[i].fallback) {
      fallback_.back().ordered = true;
      fallback_.back().children.push_back(*tasks[i].fallback);
      fallback_.back().children.back().immediate = false;
    }
    work_.push_back(memo_.work_id(alone_.back(), tasks[i].fallback ? &fallback_.back() : nullptr));
  }
}

uint32_t TaskTimer::state_id(const std::vector<lang::TermId>& atoms) { return memo_.state_id(atoms); }

const TaskTimer::Run& TaskTimer::run(uint32_t task, uint32_t state) {
  uint64_t key = (static_cast<uint64_t>(state) << 24) | work_[task];
  auto it = memo_.runs.find(key);
  if (it != memo_.runs.end()) {
    ++memo_.hits;
  } else {
    Run run;
    bool limited = false;
    auto attempt = [&](const lang::TaskTree& list) {
      search::SearchResult r = planner_.plan_part(memo_.states[state], list, limits_);
      ++stats_.task_plans;
      ++memo_.plans;
      add_search_stats(stats_.search, r.stats);
      if (r.plans.empty()) {
        limited = limited || r.status != search::SearchStatus::COMPLETE;
        return false;
      }
      run.ok = true;
      run.duration = r.plans.front().cost;
      if (duration_) {
        run.duration = 0;
        for (const search::PlanStep& step : r.plans.front().steps) run.duration += duration_(step.action, step.cost);
      }
      run.next = memo_.state_id(r.final_states.front());
      run.plan = std::move(r.plans.front());
      return true;
    };
    if (!attempt(alone_[task]) && !fallback_[task].children.empty()) run.fell_back = attempt(fallback_[task]);
    run.cut = limited && !run.ok;
    it = memo_.runs.emplace(key, std::move(run)).first;
  }
  const Run& r = it->second;
  if (r.cut) limited_ = true;
  if (r.ok && (cheapest_[task] < 0 || r.duration < cheapest_[task])) cheapest_[task] = r.duration;
  return r;
}

TimedOrder TaskTimer::time_order(const std::vector<uint32_t>& order, uint32_t state, const std::vector<std::vector<uint32_t>>& groups) {
  std::vector<uint32_t> group_of(tasks_.size(), 0);
  for (uint32_t g = 0; g < groups.size(); ++g)
    for (uint32_t t : groups[g]) group_of[t] = g;
  TimedOrder out;
  out.order = order;
  out.group_waiting.assign(groups.size(), 0.0);
  out.group_lateness.assign(groups.size(), 0.0);
  out.feasible = true;
  double now = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Run& r = run(order[i], state);
    if (!r.ok) {
      out.feasible = false;
      out.message = tasks_[order[i]].label + " has no plan " +
                    (i == 0 ? std::string("from the initial state") : "after " + tasks_[order[i - 1]].label);
      return out;
    }
    now += r.duration;
    if (now > tasks_[order[i]].latest + kEps) {
      out.feasible = false;
      out.message = tasks_[order[i]].label + " would finish later than it may";
      return out;
    }
    state = r.next;
    out.durations.push_back(r.duration);
    out.finish.push_back(now);
    out.group_waiting[group_of[order[i]]] += now;
    out.total_waiting += now;
    double late = lateness(tasks_[order[i]], now);
    out.group_lateness[group_of[order[i]]] += late;
    out.total_lateness += late;
  }
  out.makespan = now;
  return out;
}

// ---------------------------------------------------------------- the search

namespace {

class OrderSearch {
public:
  OrderSearch(TaskTimer& timer, const std::vector<std::vector<uint32_t>>& groups, const OrderOptions& options, OrderStats& stats,
              std::size_t task_count)
      : timer_(timer), groups_(groups), options_(options), stats_(stats) {
    (void)task_count;
    for (const auto& group : groups) {
      group_start_.push_back(n_);
      n_ += group.size();
    }
    start_ = Clock::now();
  }

  bool out_of_time() const {
    return options_.time_limit_seconds > 0 &&
           std::chrono::duration<double>(Clock::now() - start_).count() > options_.time_limit_seconds;
  }

  // Best insertion then pairwise swaps, one group at a time. Returns false when some
  // group has no order with a plan from the state the earlier groups leave.
  bool heuristic(uint32_t state0, TimedOrder& out) {
    std::vector<uint32_t> order;
    uint32_t state = state0;
    double now = 0;
    for (const auto& group : groups_) {
      std::vector<uint32_t> seq;
      if (!order_group(group, state, now, seq)) {
        out.feasible = false;
        return false;
      }
      for (uint32_t t : seq) {
        const TaskTimer::Run& r = timer_.run(t, state);
        now += r.duration;
        state = r.next;
        order.push_back(t);
      }
    }
    out = timer_.time_order(order, state0, groups_);
    return out.feasible;
  }

  // Exact branch and bound over every order; `best` holds the incumbent (may be
  // infeasible). Returns true when the search ran to the end.
  bool exact(uint32_t state0, TimedOrder& best) {
    best_ = best.feasible ? objective(best) : std::vector<double>(2 * groups_.size(), kInf);
    order_.clear();
    cost_.assign(2 * groups_.size(), 0.0);
    complete_ = true;
    dfs(state0, 0, 0.0);
    if (!best_order_.empty()) best = timer_.time_order(best_order_, state0, groups_);
    return complete_;
  }

  // A lower bound on each group's waiting from the start (time 0, nothing done).
  std::vector<double> root_bound() {
    std::vector<double> lb(groups_.size(), 0.0);
    double start = 0;
    for (uint32_t g = 0; g < groups_.size(); ++g) {
      std::vector<double> d;
      for (uint32_t t : groups_[g]) d.push_back(timer_.cheapest(t));
      double total = std::accumulate(d.begin(), d.end(), 0.0);
      lb[g] = static_cast<double>(d.size()) * start + spt_sum(d);
      start += total;
    }
    return lb;
  }

private:
  double lower(uint32_t t) const { return options_.seen_minimum_bound ? timer_.cheapest(t) : 0.0; }

  // Lateness and waiting of `seq` (one group) started at `now` from `state`; kNoCost when
  // some task has no plan, or once it passes `cutoff` (both only grow along the sequence).
  Cost group_cost(const std::vector<uint32_t>& seq, uint32_t state, double now, Cost cutoff) {
    ++stats_.heuristic_moves;
    Cost sum;
    for (uint32_t t : seq) {
      const TaskTimer::Run& r = timer_.run(t, state);
      if (!r.ok) return kNoCost;
      now += r.duration;
      if (now > timer_.task(t).latest + kEps) return kNoCost;
      state = r.next;
      sum.wait += now;
      sum.late += lateness(timer_.task(t), now);
      if (cutoff < sum) return kNoCost;
    }
    return sum;
  }

  bool order_group(const std::vector<uint32_t>& group, uint32_t state, double now, std::vector<uint32_t>& seq) {
    // Insert the tasks shortest first (from the group's start state), each where it
    // adds least waiting.
    std::vector<uint32_t> pending = group;
    std::stable_sort(pending.begin(), pending.end(), [&](uint32_t a, uint32_t b) {
      const auto& ra = timer_.run(a, state);
      const auto& rb = timer_.run(b, state);
      double da = ra.ok ? ra.duration : kInf, db = rb.ok ? rb.duration : kInf;
      return da < db;
    });
    seq.clear();
    Cost cost;
    for (uint32_t t : pending) {
      if (out_of_time()) {  // out of time: the rest go last, quickest first
        seq.push_back(t);
        cost = kNoCost;
        continue;
      }
      Cost best = kNoCost;
      std::size_t at = seq.size();
      std::vector<uint32_t> trial;
      for (std::size_t p = 0; p <= seq.size(); ++p) {
        trial = seq;
        trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(p), t);
        Cost c = group_cost(trial, state, now, best);
        if (c < best) {
          best = c;
          at = p;
        }
      }
      if (best.infinite()) {
        // No place works with the tasks inserted so far; put it last and let the swaps
        // look for a feasible order.
        at = seq.size();
      }
      seq.insert(seq.begin() + static_cast<std::ptrdiff_t>(at), t);
      cost = best;
    }
    if (cost.infinite()) cost = group_cost(seq, state, now, kNoCost);
    // Pairwise swaps, first improvement, until none improves.
    for (bool improved = true; improved && !out_of_time();) {
      improved = false;
      for (std::size_t i = 0; i < seq.size() && !improved; ++i)
        for (std::size_t j = i + 1; j < seq.size() && !improved; ++j) {
          std::swap(seq[i], seq[j]);
          Cost c = group_cost(seq, state, now, cost);
          if (c < cost) {
            cost = c;
            improved = true;
          } else {
            std::swap(seq[i], seq[j]);
          }
        }
    }
    return !cost.infinite();
  }

  struct Seen {
    std::vector<double> value;
  };

  void dfs(uint32_t state, uint64_t done, double now) {
    const std::size_t pos = order_.size();
    if (pos == n_) {
      if (lex_less(cost_, best_)) {
        best_ = cost_;
        best_order_ = order_;
        ++stats_.bound_improvements;
      }
      return;
    }
    ++stats_.nodes;
    if ((options_.node_limit && stats_.nodes > options_.node_limit) || ((stats_.nodes & 255) == 0 && out_of_time())) {
      complete_ = false;
      return;
    }
    if (!complete_) return;
    uint32_t g = group_at(pos);
    const auto& group = groups_[g];
    std::size_t left = group_start_[g] + group.size() - pos;  // tasks of this group still to do
    // Dominance: another prefix reached this state with these tasks left, no later and
    // with no more waiting, category by category.
    std::vector<double> v(cost_.begin(), cost_.begin() + 2 * g + 2);
    v[2 * g + 1] += static_cast<double>(left) * now;
    v.push_back(now);
    auto [it, added] = seen_.try_emplace(std::make_pair(state, done), Seen{v});
    if (!added) {
      if (!lex_less(v, it->second.value)) {
        ++stats_.dominated;
        return;
      }
      it->second.value = v;
    }
    // Children: the tasks of this group not done yet, quickest first.
    struct Child {
      uint32_t task;
      double duration;
      uint32_t next;
    };
    std::vector<Child> children;
    for (uint32_t t : group) {
      if (done & (uint64_t{1} << t)) continue;
      const TaskTimer::Run& r = timer_.run(t, state);
      if (r.ok && now + r.duration <= timer_.task(t).latest + kEps) children.push_back({t, r.duration, r.next});
    }
    std::stable_sort(children.begin(), children.end(), [](const Child& a, const Child& b) { return a.duration < b.duration; });
    if (children.empty()) return;
    // Whatever comes next takes at least the quickest child's time, and every request
    // still waiting is done no earlier than that.
    if (!best_.empty() && best_[0] != kInf) {
      double first_done = now + children.front().duration;
      std::vector<double> lb = cost_;
      lb[2 * g + 1] += static_cast<double>(left) * first_done;
      for (uint32_t h = g + 1; h < groups_.size(); ++h) lb[2 * h + 1] += static_cast<double>(groups_[h].size()) * first_done;
      if (!lex_less(lb, best_)) {
        ++stats_.pruned;
        return;
      }
    }
    for (const Child& c : children) {
      double then = now + c.duration;
      uint64_t done2 = done | (uint64_t{1} << c.task);
      double late = lateness(timer_.task(c.task), then);
      cost_[2 * g] += late;
      cost_[2 * g + 1] += then;
      if (bound_reaches_best(g, done2, then)) {
        ++stats_.pruned;
      } else {
        order_.push_back(c.task);
        dfs(c.next, done2, then);
        order_.pop_back();
      }
      cost_[2 * g] -= late;
      cost_[2 * g + 1] -= then;
      if (!complete_) return;
    }
  }

  // The group holding position `pos` of the order.
  uint32_t group_at(std::size_t pos) const {
    uint32_t g = 0;
    while (g + 1 < groups_.size() && group_start_[g + 1] <= pos) ++g;
    return g;
  }

  // Whether every completion of the current prefix is no better than the best order:
  // the lower bound (waiting so far, then the SPT bound of what is left, group by
  // group) does not come lexicographically below it.
  bool bound_reaches_best(uint32_t g, uint64_t done, double now) {
    if (best_.empty() || best_[0] == kInf) return false;
    std::vector<double> lb(cost_.begin(), cost_.end());
    double start = now;
    for (uint32_t h = g; h < groups_.size(); ++h) {
      std::vector<double> d;
      for (uint32_t t : groups_[h])
        if (!(done & (uint64_t{1} << t))) d.push_back(lower(t));
      double total = std::accumulate(d.begin(), d.end(), 0.0);
      lb[2 * h + 1] += static_cast<double>(d.size()) * start + spt_sum(d);
      start += total;
    }
    return !lex_less(lb, best_);
  }

  struct PairHash {
    std::size_t operator()(const std::pair<uint32_t, uint64_t>& p) const {
      return std::hash<uint64_t>()(p.second * 0x9E3779B97F4A7C15ull ^ p.first);
    }
  };

  TaskTimer& timer_;
  const std::vector<std::vector<uint32_t>>& groups_;
  const OrderOptions& options_;
  OrderStats& stats_;
  std::vector<std::size_t> group_start_;  // group -> first position
  std::size_t n_ = 0;
  Clock::time_point start_;
  std::vector<uint32_t> order_, best_order_;
  std::vector<double> cost_, best_;  // per group: lateness, waiting
  bool complete_ = true;
  std::unordered_map<std::pair<uint32_t, uint64_t>, Seen, PairHash> seen_;
};

void merge_timer_stats(OrderStats& stats, const TaskTimer& timer) {
  stats.task_plans = timer.stats().task_plans;
  stats.search = timer.stats().search;
}

}  // namespace

OptimalOrder optimal_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                           const OrderOptions& options) {
  const auto start = Clock::now();
  OptimalOrder out;
  auto groups = category_groups(tasks);
  // The reference order's finish times become the limits of the tasks that keep them.
  std::vector<RequestedTask> limited = tasks;
  TaskTimer timer(planner, limited, options.task_search, options.duration, options.memo);
  uint32_t s0 = timer.state_id(part.atoms);
  if (!options.reference.empty()) {
    out.reference = timer.time_order(options.reference, s0, groups);
    if (out.reference.feasible)
      for (std::size_t i = 0; i < options.reference.size(); ++i)
        if (limited[options.reference[i]].keep_reference_finish)
          limited[options.reference[i]].latest = std::min(limited[options.reference[i]].latest, out.reference.finish[i]);
  }
  OrderSearch search(timer, groups, options, out.stats, tasks.size());
  bool small = tasks.size() <= 64;
  for (const auto& g : groups) small = small && g.size() <= options.exact_max_tasks;
  if (search.heuristic(s0, out.best)) ++out.stats.bound_improvements;
  if (small) {
    out.method = "branch and bound";
    bool complete = search.exact(s0, out.best);
    out.proven_optimal = complete && !timer.limited();
  } else {
    out.method = "best insertion + pairwise swaps";
  }
  if (!out.best.feasible && out.best.message.empty()) out.best.message = "no order of the requested tasks, categories kept, has a plan";
  out.lower_bound = out.proven_optimal ? out.best.group_waiting : search.root_bound();
  merge_timer_stats(out.stats, timer);
  out.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

TimedOrder spt_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                     const search::SearchLimits& task_search) {
  auto groups = category_groups(tasks);
  TaskTimer timer(planner, tasks, task_search);
  uint32_t state0 = timer.state_id(part.atoms);
  uint32_t state = state0;
  std::vector<uint32_t> order;
  for (const auto& group : groups) {
    std::vector<uint32_t> left = group;
    while (!left.empty()) {
      std::size_t pick = 0;
      double best = kInf;
      for (std::size_t i = 0; i < left.size(); ++i) {
        const auto& r = timer.run(left[i], state);
        if (r.ok && r.duration < best - kEps) {
          best = r.duration;
          pick = i;
        }
      }
      const auto& r = timer.run(left[pick], state);
      order.push_back(left[pick]);
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
      if (!r.ok) {
        for (uint32_t t : left) order.push_back(t);
        for (std::size_t k = 0; k < groups.size(); ++k)
          if (&groups[k] == &group)
            for (std::size_t m = k + 1; m < groups.size(); ++m) order.insert(order.end(), groups[m].begin(), groups[m].end());
        return timer.time_order(order, state0, groups);
      }
      state = r.next;
    }
  }
  return timer.time_order(order, state0, groups);
}

TimedOrder time_order(search::Planner& planner, const lang::ProblemPart& part, const std::vector<RequestedTask>& tasks,
                      const std::vector<uint32_t>& order, const search::SearchLimits& task_search) {
  auto groups = category_groups(tasks);
  TaskTimer timer(planner, tasks, task_search);
  return timer.time_order(order, timer.state_id(part.atoms), groups);
}

}  // namespace chop::priority
