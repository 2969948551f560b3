// The order of the requested tasks that keeps people waiting least: a scenario with
// every waiting time computed by hand, where table order, shortest-first order and the
// optimal order all differ; the heuristic; and a brute-force check on random requests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "home_requests.h"
#include "lang/loader.h"
#include "priority/optimal_order.h"
#include "priority/table.h"
#include "priority/timing.h"

namespace chop::priority {
namespace {

const std::string kData = CHOP_OPTIMIZE_DATA;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Scenario {
  lang::Model model;
  logic::FunctionTable functions;
  diag::DiagnosticSink sink;
  PriorityTable table;
  std::vector<RequestedTask> tasks;
  std::unique_ptr<search::Planner> planner;

  const lang::ProblemPart& part() const { return model.problems.front().parts.front(); }
  std::vector<std::string> labels(const std::vector<uint32_t>& order) const {
    std::vector<std::string> out;
    for (uint32_t i : order) out.push_back(tasks[i].label);
    return out;
  }
};

std::unique_ptr<Scenario> load(const std::string& problem_text) {
  auto s = std::make_unique<Scenario>();
  lang::load_domain_text(s->model, "home.jshop", read_text(kData + "/home.jshop"), s->sink);
  lang::load_problem_text(s->model, "p.jshop", problem_text, s->sink);
  s->table = read_priorities_text("home.priorities", read_text(kData + "/home.priorities"));
  s->tasks = requested_tasks(s->model, s->part(), s->table, s->sink);
  s->planner = std::make_unique<search::Planner>(s->model, s->functions);
  return s;
}

using Labels = std::vector<std::string>;
using Times = std::vector<double>;

// Corridor (data/corridor.jshop): balcony -7, bedroom -6, livingroom -5, hall -1, dock 0,
// study 9. A task costs the distance to its place plus 1.
//   emergency: help_up from the dock: 6 + 1 = 7, done at 7.
//   real-time, from the bedroom (time 7), by hand:
//     table order  tv 2, lamp 5, curtain 11, plant 17 -> done at 9, 14, 25, 42: waiting 90
//     shortest     tv 2, plant 3, lamp 7, curtain 11  -> done at 9, 12, 19, 30: waiting 70
//     optimal      plant 2, tv 3, lamp 5, curtain 11  -> done at 9, 12, 17, 28: waiting 66
//   daily: vacuum hall, from the balcony 6 + 1 (table) or from the study 10 + 1.
TEST(OptimalOrder, CorridorByHand) {
  auto s = load(read_text(kData + "/corridor.jshop"));
  ASSERT_EQ(s->tasks.size(), 6u);
  auto groups = category_groups(s->tasks);
  ASSERT_EQ(groups.size(), 3u);

  TimedOrder table = time_order(*s->planner, s->part(), s->tasks, priority_order(s->tasks));
  ASSERT_TRUE(table.feasible);
  EXPECT_EQ(s->labels(table.order), (Labels{"(help_up person2)", "(switch_on tv)", "(switch_on lamp)", "(open_curtain curtain)",
                                            "(water_plant plant)", "(vacuum hall)"}));
  EXPECT_EQ(table.durations, (Times{7, 2, 5, 11, 17, 7}));
  EXPECT_EQ(table.finish, (Times{7, 9, 14, 25, 42, 49}));
  EXPECT_EQ(table.group_waiting, (Times{7, 90, 49}));
  EXPECT_EQ(table.total_waiting, 146.0);

  TimedOrder spt = spt_order(*s->planner, s->part(), s->tasks);
  ASSERT_TRUE(spt.feasible);
  EXPECT_EQ(s->labels(spt.order), (Labels{"(help_up person2)", "(switch_on tv)", "(water_plant plant)", "(switch_on lamp)",
                                          "(open_curtain curtain)", "(vacuum hall)"}));
  EXPECT_EQ(spt.finish, (Times{7, 9, 12, 19, 30, 41}));
  EXPECT_EQ(spt.group_waiting, (Times{7, 70, 41}));
  EXPECT_EQ(spt.total_waiting, 118.0);

  OptimalOrder best = optimal_order(*s->planner, s->part(), s->tasks);
  ASSERT_TRUE(best.best.feasible);
  EXPECT_TRUE(best.proven_optimal);
  EXPECT_EQ(best.method, "branch and bound");
  EXPECT_EQ(s->labels(best.best.order), (Labels{"(help_up person2)", "(water_plant plant)", "(switch_on tv)", "(switch_on lamp)",
                                                "(open_curtain curtain)", "(vacuum hall)"}));
  EXPECT_EQ(best.best.durations, (Times{7, 2, 3, 5, 11, 11}));
  EXPECT_EQ(best.best.finish, (Times{7, 9, 12, 17, 28, 39}));
  EXPECT_EQ(best.best.group_waiting, (Times{7, 66, 39}));
  EXPECT_EQ(best.best.total_waiting, 112.0);
  EXPECT_EQ(best.lower_bound, best.best.group_waiting);
  EXPECT_GT(best.stats.task_plans, 0u);
  EXPECT_GT(best.stats.nodes, 0u);

  // The durations are what the real plan of the ordered task list costs, task by task.
  search::SearchLimits one;
  search::SearchResult r = s->planner->plan_part(s->part().atoms, ordered_task_list(s->tasks, best.best.order), one);
  ASSERT_EQ(r.plans.size(), 1u);
  Schedule sched = sequential_schedule("optimal", s->tasks, best.best.order, &r.plans.front(), DurationSource::COST);
  ASSERT_EQ(sched.tasks.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(sched.tasks[i].finish, best.best.finish[i]) << i;
  EXPECT_EQ(sched.total_waiting, 112.0);
}

TEST(OptimalOrder, HeuristicSaysNotProven) {
  auto s = load(read_text(kData + "/corridor.jshop"));
  OrderOptions options;
  options.exact_max_tasks = 2;  // the real-time category has 4: heuristic
  OptimalOrder h = optimal_order(*s->planner, s->part(), s->tasks, options);
  ASSERT_TRUE(h.best.feasible);
  EXPECT_FALSE(h.proven_optimal);
  EXPECT_EQ(h.method, "best insertion + pairwise swaps");
  EXPECT_EQ(h.best.group_waiting, (Times{7, 66, 39}));  // found here; not proven
  ASSERT_EQ(h.lower_bound.size(), 3u);
  for (std::size_t g = 0; g < 3; ++g) EXPECT_LE(h.lower_bound[g], h.best.group_waiting[g]);
  EXPECT_GT(h.stats.heuristic_moves, 0u);
}

TEST(OptimalOrder, SeenMinimumBound) {
  auto s = load(read_text(kData + "/corridor.jshop"));
  OrderOptions options;
  options.seen_minimum_bound = true;
  OptimalOrder b = optimal_order(*s->planner, s->part(), s->tasks, options);
  EXPECT_TRUE(b.proven_optimal);
  EXPECT_EQ(b.best.group_waiting, (Times{7, 66, 39}));
}

bool lex_differs(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return true;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-9) return true;
  return false;
}

// Every order that keeps the categories, tried one by one.
std::vector<double> brute_force(Scenario& s, std::vector<uint32_t>* best_order) {
  auto groups = category_groups(s.tasks);
  TaskTimer timer(*s.planner, s.tasks, {});
  uint32_t s0 = timer.state_id(s.part().atoms);
  std::vector<std::vector<uint32_t>> perms = groups;
  for (auto& p : perms) std::sort(p.begin(), p.end());
  std::vector<double> best;
  for (;;) {
    std::vector<uint32_t> order;
    for (const auto& p : perms) order.insert(order.end(), p.begin(), p.end());
    TimedOrder t = timer.time_order(order, s0, groups);
    bool better = best.empty();
    if (!better && t.feasible) {
      for (std::size_t g = 0; g < best.size(); ++g) {
        if (t.group_waiting[g] < best[g] - 1e-9) {
          better = true;
          break;
        }
        if (t.group_waiting[g] > best[g] + 1e-9) break;
      }
    }
    if (t.feasible && better) {
      best = t.group_waiting;
      *best_order = order;
    }
    // The next combination: the last group's next permutation, carrying leftwards.
    std::size_t g = perms.size();
    while (g > 0 && !std::next_permutation(perms[g - 1].begin(), perms[g - 1].end())) --g;
    if (g == 0) break;
  }
  return best;
}

TEST(OptimalOrder, MatchesBruteForceOnRandomRequests) {
  std::size_t checked = 0, differing_from_table = 0, seen_minimum_misses = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    chop::test::HomeRequestSpec spec;
    spec.tasks = 2 + seed % 6;  // 2..7
    spec.places = 4 + seed % 4;
    auto s = load(chop::test::home_request(seed, spec));
    ASSERT_EQ(s->tasks.size(), spec.tasks);
    std::vector<uint32_t> brute_order;
    std::vector<double> brute = brute_force(*s, &brute_order);
    OptimalOrder o = optimal_order(*s->planner, s->part(), s->tasks);
    ASSERT_TRUE(o.best.feasible) << "seed " << seed;
    ASSERT_TRUE(o.proven_optimal) << "seed " << seed;
    ASSERT_EQ(o.best.group_waiting.size(), brute.size());
    for (std::size_t g = 0; g < brute.size(); ++g)
      ASSERT_NEAR(o.best.group_waiting[g], brute[g], 1e-9) << "seed " << seed << " group " << g;
    // The heuristic is never better than the optimum, and its bound never above it.
    OrderOptions h;
    h.exact_max_tasks = 0;
    OptimalOrder ho = optimal_order(*s->planner, s->part(), s->tasks, h);
    ASSERT_TRUE(ho.best.feasible);
    ASSERT_FALSE(ho.lower_bound.empty());
    EXPECT_LE(ho.lower_bound[0], brute[0] + 1e-9) << "seed " << seed;
    bool heuristic_not_better = true;
    for (std::size_t g = 0; g < brute.size(); ++g) {
      if (ho.best.group_waiting[g] > brute[g] + 1e-9) break;
      if (ho.best.group_waiting[g] < brute[g] - 1e-9) heuristic_not_better = false;
    }
    EXPECT_TRUE(heuristic_not_better) << "seed " << seed;
    OrderOptions seen;
    seen.seen_minimum_bound = true;
    OptimalOrder so = optimal_order(*s->planner, s->part(), s->tasks, seen);
    if (lex_differs(so.best.group_waiting, brute)) ++seen_minimum_misses;
    TimedOrder table = time_order(*s->planner, s->part(), s->tasks, priority_order(s->tasks));
    if (table.feasible && std::abs(table.total_waiting - o.best.total_waiting) > 1e-9) ++differing_from_table;
    ++checked;
  }
  EXPECT_EQ(checked, 300u);
  EXPECT_GT(differing_from_table, 50u);  // the check is not vacuous
  // The seen-minimum bound is not admissible in general; how often it loses the optimum.
  std::printf("orders differing from table order: %zu of %zu; seen-minimum bound missed the optimum: %zu\n", differing_from_table,
              checked, seen_minimum_misses);
}

}  // namespace
}  // namespace chop::priority
