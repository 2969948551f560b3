#include "priority/ordering.h"

#include <algorithm>
#include <chrono>
#include <functional>

#include "lang/printer.h"

namespace chop::priority {

namespace {

uint32_t count_atoms(const lang::TaskTree& t) {
  if (t.is_atom) return 1;
  uint32_t n = 0;
  for (const auto& c : t.children) n += count_atoms(c);
  return n;
}

std::string tree_label(const lang::TermStore& terms, const lang::TaskTree& t) {
  if (t.is_atom) return lang::term_text(terms, t.task);
  std::string s = t.ordered ? "(" : "(:unordered";
  for (const auto& c : t.children) {
    if (s.size() > 1) s += ' ';
    s += tree_label(terms, c);
  }
  return s + ")";
}

void for_each_atom(const lang::TaskTree& t, const std::function<void(const lang::TaskTree&)>& f) {
  if (t.is_atom) {
    f(t);
    return;
  }
  for (const auto& c : t.children) for_each_atom(c, f);
}

void add_stats(search::SearchStats& total, const search::SearchStats& s) {
  total.nodes += s.nodes;
  total.backtracks += s.backtracks;
  total.satisfier_checks += s.satisfier_checks;
  total.max_depth = std::max(total.max_depth, s.max_depth);
  total.seconds += s.seconds;
}

// A prefix of an order that has no plan: `task` cannot follow `previous` (the last task
// before it; UINT32_MAX when it is first).
struct Failure {
  uint32_t task = 0;
  uint32_t previous = UINT32_MAX;
};

}  // namespace

std::vector<RequestedTask> requested_tasks(const lang::Model& model, const lang::ProblemPart& part, const PriorityTable& table,
                                           diag::DiagnosticSink& sink) {
  std::vector<const lang::TaskTree*> members;
  if (part.tasks.is_atom) {
    members.push_back(&part.tasks);
  } else {
    for (const auto& c : part.tasks.children) members.push_back(&c);
  }
  const lang::TermStore& terms = *model.terms;
  std::vector<RequestedTask> out;
  for (uint32_t i = 0; i < members.size(); ++i) {
    const lang::TaskTree& m = *members[i];
    RequestedTask r;
    r.request_index = i;
    r.tree = &m;
    r.task = m.is_atom ? m.task : 0;
    r.label = tree_label(terms, m);
    r.immediate = m.is_atom && m.immediate;
    r.atoms = count_atoms(m);
    for_each_atom(m, [&](const lang::TaskTree& atom) {
      TaskPriority p = table.find(model.name(atom.name));
      if (!p.category) return;
      if (!r.listed || p.category->rank < r.rank) {
        r.rank = p.category->rank;
        r.category = p.category->name;
      }
      r.listed = true;
      r.time += p.entry->time;
    });
    if (!r.listed)
      sink.warn(m.pos, "task " + r.label + " is not in priority table '" + table.name + "'; it is planned after the listed tasks, in request order");
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<uint32_t> request_order(const std::vector<RequestedTask>& tasks) {
  std::vector<uint32_t> order(tasks.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  return order;
}

std::vector<uint32_t> priority_order(const std::vector<RequestedTask>& tasks) {
  std::vector<uint32_t> order = request_order(tasks);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const RequestedTask& x = tasks[a];
    const RequestedTask& y = tasks[b];
    if (x.immediate != y.immediate) return x.immediate;
    if (x.listed != y.listed) return x.listed;
    if (!x.listed) return false;  // unlisted: request order
    if (x.rank != y.rank) return x.rank < y.rank;
    return x.time < y.time;
  });
  return order;
}

lang::TaskTree ordered_task_list(const std::vector<RequestedTask>& tasks, const std::vector<uint32_t>& order) {
  lang::TaskTree list;
  list.ordered = true;
  for (uint32_t i : order) {
    lang::TaskTree t = *tasks[i].tree;
    t.immediate = false;
    list.children.push_back(std::move(t));
  }
  return list;
}

PriorityPlan plan_by_priority(search::Planner& planner, const lang::Model& model, const lang::ProblemPart& part,
                              const std::vector<RequestedTask>& tasks, const OrderLimits& limits) {
  (void)model;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  PriorityPlan r;
  r.preferred = priority_order(tasks);
  const std::size_t n = tasks.size();
  std::vector<uint32_t> perm(n);  // positions in the preferred order
  for (uint32_t i = 0; i < n; ++i) perm[i] = i;
  std::vector<Failure> failures;

  auto order_of = [&](std::size_t length) {
    std::vector<uint32_t> order;
    for (std::size_t i = 0; i < length; ++i) order.push_back(r.preferred[perm[i]]);
    return order;
  };
  bool limited = false;
  auto plan_order = [&](const std::vector<uint32_t>& order, search::Plan* out) {
    search::SearchLimits l = limits.search;
    l.max_plans = 1;
    if (l.time_limit_seconds > 0) {
      double used = std::chrono::duration<double>(Clock::now() - start).count();
      l.time_limit_seconds = std::max(1e-9, limits.search.time_limit_seconds - used);
    }
    search::SearchResult res = planner.plan_part(part.atoms, ordered_task_list(tasks, order), l);
    add_stats(r.stats, res.stats);
    if (!res.plans.empty()) {
      if (out) *out = std::move(res.plans.front());
      return true;
    }
    if (res.status != search::SearchStatus::COMPLETE) {
      limited = true;
      r.search_status = res.status;
    }
    return false;
  };
  auto reason = [&](const Failure& f) {
    if (f.previous == UINT32_MAX) return tasks[f.task].label + " has no plan from the initial state";
    return tasks[f.task].label + " has no plan from the state " + tasks[f.previous].label + " leaves";
  };
  auto stop_on_limit = [&] {
    r.status = OrderStatus::SEARCH_LIMIT;
    r.message = "a search limit was reached while looking for an order of the requested tasks that has a plan (" +
                std::to_string(r.orders_tried) + " orders tried)";
    return r;
  };

  for (;;) {
    if (r.orders_tried >= limits.max_orders) {
      r.status = OrderStatus::ORDER_LIMIT;
      r.message = "gave up after " + std::to_string(r.orders_tried) + " orders of the requested tasks, none of which has a plan";
      if (!failures.empty()) r.message += "; last: " + reason(failures.back());
      return r;
    }
    ++r.orders_tried;
    std::vector<uint32_t> order = order_of(n);
    if (plan_order(order, &r.plan)) {
      r.status = OrderStatus::FOUND;
      r.order = order;
      break;
    }
    if (limited) return stop_on_limit();
    // The shortest prefix without a plan: prefixes with plans come first (a plan for a
    // longer prefix starts with a plan for the shorter one).
    std::size_t lo = 0, hi = n;
    while (hi - lo > 1) {
      std::size_t mid = lo + (hi - lo) / 2;
      if (plan_order(order_of(mid), nullptr)) {
        lo = mid;
      } else {
        if (limited) return stop_on_limit();
        hi = mid;
      }
    }
    failures.push_back({order[hi - 1], hi >= 2 ? order[hi - 2] : UINT32_MAX});
    // Skip every order that starts with that prefix.
    std::sort(perm.begin() + static_cast<std::ptrdiff_t>(hi), perm.end(), std::greater<>());
    if (!std::next_permutation(perm.begin(), perm.end())) {
      r.status = OrderStatus::NO_ORDER;
      r.message = "no order of the " + std::to_string(n) + " requested tasks has a plan (" + std::to_string(r.orders_tried) +
                  " orders tried); last: " + reason(failures.back());
      return r;
    }
  }

  // Moves: each task that now follows a task ranked below it.
  std::vector<std::size_t> rank_pos(n);
  for (std::size_t i = 0; i < n; ++i) rank_pos[r.preferred[i]] = i;
  for (std::size_t i = 0; i < n; ++i) {
    uint32_t x = r.order[i];
    // The nearest task before x that ranks below it.
    std::size_t j = i;
    while (j > 0 && rank_pos[r.order[j - 1]] < rank_pos[x]) --j;
    if (j == 0) continue;
    uint32_t y = r.order[j - 1];
    const Failure* why = nullptr;
    for (const auto& f : failures)
      if (f.task == x) why = &f;
    if (!why)
      for (const auto& f : failures)
        if (f.previous == x) why = &f;
    if (!why && !failures.empty()) why = &failures.back();
    Move m;
    m.task = x;
    m.after = y;
    m.message = "moved " + tasks[x].label + " after " + tasks[y].label;
    if (why) m.message += ": " + reason(*why);
    r.moves.push_back(std::move(m));
  }
  return r;
}

std::vector<std::vector<uint32_t>> task_steps(const search::Plan& plan, const std::vector<RequestedTask>& tasks,
                                              const std::vector<uint32_t>& roots_order) {
  std::vector<std::vector<uint32_t>> out(tasks.size());
  const auto& tree = plan.tree;
  std::size_t root = 0;
  for (uint32_t t : roots_order) {
    for (uint32_t a = 0; a < tasks[t].atoms && root < tree.roots.size(); ++a, ++root) {
      std::vector<uint32_t> stack{tree.roots[root]};
      while (!stack.empty()) {
        const search::TreeNode& node = tree.nodes[stack.back()];
        stack.pop_back();
        if (node.primitive && node.step != UINT32_MAX) out[t].push_back(node.step);
        for (uint32_t c : node.children) stack.push_back(c);
      }
    }
    std::sort(out[t].begin(), out[t].end());
  }
  return out;
}

}  // namespace chop::priority
