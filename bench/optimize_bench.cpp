// The optimal order of the requested tasks (src/priority/optimal_order.h) on random
// one-category requests of the optimisation tests' home domain: time to the proven
// optimum for 6, 8, 10 and 12 tasks, and the heuristic's gap (to the optimum where it is
// known, else to the SPT lower bound) for 12, 20 and 50 tasks.
//   optimize_bench [seeds]     (default 5 seeds per size)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "home_requests.h"
#include "lang/loader.h"
#include "priority/optimal_order.h"
#include "priority/table.h"

using namespace chop;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Figures {
  double seconds = 0, max_seconds = 0, gap = 0, max_gap = 0;
  uint64_t nodes = 0, plans = 0;
  int proven = 0, runs = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 5;
  const std::string data = std::string(CHOP_SOURCE_DIR) + "/tests/optimize/data";
  const std::string domain = read_text(data + "/home.jshop");
  const auto table = priority::read_priorities_text("home.priorities", read_text(data + "/home.priorities"));
  std::printf("%-6s %-34s %6s %10s %10s %12s %10s %9s\n", "tasks", "method", "proven", "mean s", "max s", "nodes", "tasks timed", "gap");
  for (std::size_t n : {6, 8, 10, 12, 20, 50}) {
    for (int variant = 0; variant < 3; ++variant) {
      // 0: exact, safe bound; 1: exact, seen-minimum bound; 2: heuristic.
      if (n > 12 && variant < 2) continue;
      Figures f;
      for (int seed = 1; seed <= seeds; ++seed) {
        lang::Model model;
        diag::DiagnosticSink sink;
        logic::FunctionTable functions;
        test::HomeRequestSpec spec;
        spec.tasks = n;
        spec.places = 10;
        spec.one_category = true;
        spec.grid = 20;
        lang::load_domain_text(model, "home.jshop", domain, sink);
        lang::load_problem_text(model, "p.jshop", test::home_request(1000 * n + static_cast<uint64_t>(seed), spec), sink);
        sink.clear();
        const auto& part = model.problems.front().parts.front();
        auto tasks = priority::requested_tasks(model, part, table, sink);
        search::Planner planner(model, functions);
        priority::OrderOptions o;
        o.seen_minimum_bound = variant == 1;
        if (variant == 2) o.exact_max_tasks = 0;
        auto t0 = std::chrono::steady_clock::now();
        priority::OptimalOrder r = priority::optimal_order(planner, part, tasks, o);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double reference = r.lower_bound.front();
        if (variant == 2 && n <= 12) {
          priority::OrderOptions exact;
          reference = priority::optimal_order(planner, part, tasks, exact).best.group_waiting.front();
        }
        double gap = reference > 0 ? 100.0 * (r.best.group_waiting.front() - reference) / reference : 0.0;
        f.seconds += s;
        f.max_seconds = std::max(f.max_seconds, s);
        f.nodes += r.stats.nodes;
        f.plans += r.stats.task_plans;
        f.gap += gap;
        f.max_gap = std::max(f.max_gap, gap);
        f.proven += r.proven_optimal ? 1 : 0;
        ++f.runs;
      }
      const char* method = variant == 0 ? "branch and bound" : variant == 1 ? "branch and bound, seen-minimum bound" : "insertion + swaps";
      char gap[64] = "-";
      if (variant == 2) std::snprintf(gap, sizeof gap, "%.2f%%%s", f.gap / f.runs, n <= 12 ? " opt" : " lb");
      if (variant == 1) std::snprintf(gap, sizeof gap, "-");
      std::printf("%-6zu %-34s %3d/%-2d %10.4f %10.4f %12llu %10llu %9s\n", n, method, f.proven, f.runs, f.seconds / f.runs, f.max_seconds,
                  static_cast<unsigned long long>(f.nodes / static_cast<uint64_t>(f.runs)),
                  static_cast<unsigned long long>(f.plans / static_cast<uint64_t>(f.runs)), gap);
    }
  }
  return 0;
}
