#include <sys/resource.h>

#include <cstdio>
#include <functional>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "exit_codes.h"
#include "io/dot_writer.h"
#include "io/html_writer.h"
#include "io/ipc_writer.h"
#include "io/json_writer.h"
#include "io/text_writer.h"
#include "io/tree_writer.h"
#include "priority_options.h"
#include "search/memory_use.h"
#include "search/planner.h"

namespace chop::tool {

namespace {

// Where the text of the plans waits for the header: in memory while it is short (a
// first plan, a handful of plans), in a temporary file once it grows, so that
// printing millions of plans does not hold them all.
class Spool {
public:
  void write(const std::string& text) {
    if (!file_ && memory_.size() + text.size() > kInMemory) file_.reset(std::tmpfile());  // stays in memory if that fails
    if (file_) std::fwrite(text.data(), 1, text.size(), file_.get());
    else memory_ += text;
  }
  void copy_to(std::FILE* out) {
    std::fwrite(memory_.data(), 1, memory_.size(), out);
    if (!file_) return;
    std::rewind(file_.get());
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file_.get())) > 0;) std::fwrite(buf, 1, n, out);
  }

private:
  static constexpr std::size_t kInMemory = std::size_t{1} << 20;
  std::string memory_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, std::fclose};
};

struct PlanArgs {
  std::string domain, problem;
  std::string plans = "1";
  bool stats = false;
  double time_limit = 0;
  uint64_t node_limit = 0;
  uint64_t max_depth = 1'000'000;
  std::optional<double> memory_limit_mib;  // unset: search::default_memory_limit_bytes()
  std::vector<std::string> plugins;
  std::string output;
  std::string format = "text";  // text, tree, json, dot, html or ipc
  std::string optimize;  // "cost": branch and bound for the cheapest plans
  std::string compat = "chop";
  std::string search = "auto", loop_detection = "auto", prune_unreachable = "auto";
  PriorityOptions priorities;
  CLI::App* app = nullptr;
};

// The plans in the chosen --format.
std::string render_plans(const std::string& format, const io::PlanReport& report) {
  if (format == "tree") return io::tree_text(report);
  if (format == "json") return io::json_text(report);
  if (format == "dot") return io::dot_text(report);
  if (format == "html") return io::html_page(report);
  if (format == "ipc") return io::ipc_text(report.model, report.result.plans);
  return io::jshop2_text(*report.model.terms, report.result.plans);
}

// Writes through `write` to the file, or to stdout when the name is empty.
bool write_output(const std::string& path, const std::function<void(std::FILE*)>& write) {
  if (path.empty()) {
    write(stdout);
    return std::fflush(stdout) == 0;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::fprintf(stderr, "chop: error: cannot write '%s'\n", path.c_str());
    return false;
  }
  write(f);
  bool ok = std::ferror(f) == 0;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) std::fprintf(stderr, "chop: error: cannot write '%s'\n", path.c_str());
  return ok;
}

// No plan, and no proof that none exists: says which rules cut what (docs/search.md).
void report_incomplete(const search::SearchStats& s) {
  std::fputs("chop: no plan found, but the search was not complete, so a plan may exist:\n", stderr);
  if (s.task_repeats_pruned)
    std::fprintf(stderr,
                 "  the task-repeat rule of --loop-detection tasks cut %llu decomposition%s (it can lose plans); "
                 "--loop-detection visited searches without it, and a --time-limit makes chop do so itself\n",
                 static_cast<unsigned long long>(s.task_repeats_pruned), s.task_repeats_pruned == 1 ? "" : "s");
  if (s.scope_limited)
    std::fprintf(stderr,
                 "  %llu choice%s after a decomposition %s limited to its subtasks (SHOP2's order), while a partially ordered network "
                 "may have had other tasks ready; HDDL allows them in between\n",
                 static_cast<unsigned long long>(s.scope_limited), s.scope_limited == 1 ? "" : "s", s.scope_limited == 1 ? "was" : "were");
}

double peak_memory_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

}  // namespace

Command plan_command() {
  auto a = std::make_shared<PlanArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("plan", "Find plans for a problem (JSHOP2 or HDDL), printed as JSHOP2 prints them");
    a->app->add_option("domain", a->domain, "Domain file, JSHOP2 or HDDL (told by its text)")->required();
    a->app->add_option("problem", a->problem, "Problem file, JSHOP2 or HDDL")->required();
    a->app->add_option("--plans", a->plans, "How many plans: a number, or 'all'")->default_str("1");
    a->app->add_flag("--stats", a->stats, "Print search statistics to stderr: nodes, backtracks, time, peak memory");
    a->app->add_option("--time-limit", a->time_limit, "Stop after this many seconds (exit code 10)")->check(CLI::NonNegativeNumber);
    a->app->add_option("--node-limit", a->node_limit, "Stop after this many search nodes (exit code 11)");
    a->app->add_option("--max-depth", a->max_depth, "Cut search branches deeper than this (exit code 12 if that loses every plan); 0 for none")
        ->default_str("1000000");
    a->app->add_option("--memory-limit", a->memory_limit_mib,
                       "Stop the search once chop's resident memory passes this many MiB (exit code 14), with the plans found so far and "
                       "the statistics; default half the machine's memory (or of its container's limit); 0 for none")
        ->check(CLI::NonNegativeNumber);
    a->app->add_option("--plugin", a->plugins, "Shared library exporting chop_register() with user functions and comparators");
    a->app->add_option("--optimize", a->optimize,
                       "'cost': search on past the first plan for the cheapest (with --plans N, the N cheapest, cheapest first); "
                       "with --time-limit, prints the best found so far")
        ->check(CLI::IsMember({"cost"}));
    a->app->add_option("--search", a->search,
                       "dfs: depth-first in JSHOP2's order; iterative: depth-first passes under a depth bound that doubles (64, 128, ...) "
                       "until a plan is found, complete where recursion is unbounded; auto: dfs")
        ->check(CLI::IsMember({"auto", "dfs", "iterative"}))
        ->default_str("auto");
    a->app->add_option("--loop-detection", a->loop_detection,
                       "on: prune a search node whose state and remaining tasks repeat a node on its own path; "
                       "visited: also one that repeats any node seen before (with --plans 1, no --optimize; else as on); "
                       "tasks: visited, and a compound task met again in the same state inside its own decomposition is not decomposed "
                       "(ends left recursion), nor, for HDDL, a recursive method with the same values inside its own recursive call (can lose "
                       "plans: a search that finds none then ends with exit code 13); "
                       "auto: off for JSHOP2 input (its exact search), tasks for HDDL input")
        ->check(CLI::IsMember({"auto", "on", "visited", "tasks", "off"}))
        ->default_str("auto");
    a->app->add_option("--prune-unreachable", a->prune_unreachable,
                       "on: skip operators and method branches that can never complete (a precondition on a predicate nothing adds and the "
                       "initial state lacks, a subtask with no completable method); auto: off for JSHOP2 input, on for HDDL input")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->default_str("auto");
    a->app->add_option("-o,--output", a->output, "Write the plans to this file instead of standard output");
    a->app->add_option("--format", a->format,
                       "text: as JSHOP2 prints plans; tree: the decomposition, indented; json: one document (docs/json-format.md); "
                       "dot: a Graphviz graph of the decomposition; html: a self-contained page with the tree, the plan and the schedule; "
                       "ipc: the HTN competition's plan format, actions and decompositions (docs/hddl.md)")
        ->check(CLI::IsMember({"text", "tree", "json", "dot", "html", "ipc"}))
        ->default_str("text");
    add_compat_option(*a->app, a->compat);
    add_priority_options(*a->app, a->priorities);
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a]() -> int {
    search::SearchLimits limits;
    if (a->plans == "all") {
      limits.max_plans = 0;
    } else {
      try {
        std::size_t used = 0;
        long long n = std::stoll(a->plans, &used);
        if (used != a->plans.size() || n < 1) throw std::invalid_argument("bad");
        limits.max_plans = static_cast<uint64_t>(n);
      } catch (const std::exception&) {
        std::fprintf(stderr, "chop: error: --plans takes a positive number or 'all', found '%s'\n", a->plans.c_str());
        return USAGE_ERROR;
      }
    }
    limits.time_limit_seconds = a->time_limit;
    limits.node_limit = a->node_limit;
    limits.max_depth = a->max_depth;
    limits.memory_limit_bytes = a->memory_limit_mib ? static_cast<uint64_t>(*a->memory_limit_mib * 1024.0 * 1024.0) : search::default_memory_limit_bytes();
    limits.optimize_cost = a->optimize == "cost";
    limits.compat = compat_of(a->compat);
    if (a->search != "auto") limits.strategy = a->search == "iterative" ? search::SearchStrategy::ITERATIVE_DEEPENING : search::SearchStrategy::DEPTH_FIRST;
    if (a->loop_detection != "auto") {
      limits.loop_detection = a->loop_detection != "off";
      limits.prune_visited = a->loop_detection == "visited" || a->loop_detection == "tasks";
      limits.prune_task_repeats = a->loop_detection == "tasks";
    }
    if (a->prune_unreachable != "auto") limits.prune_unreachable = a->prune_unreachable == "on";
    lang::Model model;
    diag::DiagnosticSink sink;
    if (!load_model(model, a->domain, {a->problem}, sink)) return INPUT_ERROR;
    if (!check_before_planning(model, sink, limits.compat)) return INPUT_ERROR;
    limits = search::resolve_search_defaults(limits, model);
    logic::FunctionTable functions;
    if (!load_plugins(a->plugins, functions)) return USAGE_ERROR;
    search::Planner planner(model, functions);
    search::SearchResult result;
    PriorityRun by_priority;
    // Plain text is written out as plans are found (the header needs the count, so it
    // waits in a spool), and enumerating every plan takes memory for one plan only.
    std::optional<Spool> spool;
    if (a->format == "text" && !a->priorities.active() && !limits.optimize_cost) {
      spool.emplace();
      limits.keep_plans = false;
      auto count = std::make_shared<uint64_t>(0);
      planner.on_plan = [&spool, &model, count](const search::Plan& p) {
        spool->write(io::jshop2_plan(*model.terms, p, ++*count));
        return true;
      };
    }
    try {
      if (a->priorities.active()) {
        int code = SUCCESS;
        if (!run_priorities(a->priorities, model, planner, limits, by_priority, code)) return code;
        result = by_priority.result;
      } else {
        result = planner.plan(model.problems.front(), limits);
      }
    } catch (const search::PlanningError& e) {
      std::fprintf(stderr, "chop: error while planning: %s\n", e.what());
      return PLANNING_ERROR;
    }
    const priority::Schedule* schedule = by_priority.schedules.empty() ? nullptr : &by_priority.schedules.front();  // the schedule of the first plan, when one was asked for
    if (!write_output(a->output, [&](std::FILE* out) {
          if (!spool) {
            std::string text = render_plans(a->format, io::PlanReport{model, result, model.problems.front().name, schedule});
            std::fwrite(text.data(), 1, text.size(), out);
            return;
          }
          std::string header = io::jshop2_header(result.plans_found), footer = io::jshop2_footer();
          std::fwrite(header.data(), 1, header.size(), out);
          spool->copy_to(out);
          std::fwrite(footer.data(), 1, footer.size(), out);
        }))
      return INPUT_ERROR;
    // The schedule table follows the plan on stdout (machine formats carry it in the report).
    if (!(a->output.empty() && (a->format == "json" || a->format == "dot" || a->format == "html")))
      std::fwrite(by_priority.schedule_text.data(), 1, by_priority.schedule_text.size(), stdout);
    if (a->stats) {
      const auto& s = result.stats;
      std::fprintf(stderr, "nodes: %llu\nbacktracks: %llu\nsatisfier checks: %llu\nmax depth: %llu\ntime: %.6f s\npeak memory: %.1f MiB\n",
                   static_cast<unsigned long long>(s.nodes), static_cast<unsigned long long>(s.backtracks),
                   static_cast<unsigned long long>(s.satisfier_checks), static_cast<unsigned long long>(s.max_depth), s.seconds, peak_memory_mib());
      if (*limits.loop_detection) std::fprintf(stderr, "loops pruned: %llu\n", static_cast<unsigned long long>(s.loops_pruned));
      if (*limits.prune_task_repeats) std::fprintf(stderr, "task repeats pruned: %llu\n", static_cast<unsigned long long>(s.task_repeats_pruned));
      if (s.scope_limited) std::fprintf(stderr, "scope-limited choices: %llu\n", static_cast<unsigned long long>(s.scope_limited));
      if (s.researches) std::fprintf(stderr, "searches again without the task-repeat rule: %llu\n", static_cast<unsigned long long>(s.researches));
      if (*limits.prune_unreachable) std::fprintf(stderr, "unreachable pruned: %llu\n", static_cast<unsigned long long>(s.unreachable_pruned));
      if (*limits.strategy == search::SearchStrategy::ITERATIVE_DEEPENING)
        std::fprintf(stderr, "iterations: %llu\n", static_cast<unsigned long long>(s.iterations));
      if (limits.optimize_cost)
        std::fprintf(stderr, "pruned branches: %llu\nbound improvements: %llu\n", static_cast<unsigned long long>(s.pruned),
                     static_cast<unsigned long long>(s.bound_improvements));
    }
    if (limits.optimize_cost && !result.plans.empty())
      std::fprintf(stderr, result.optimal ? "chop: optimal: no cheaper plan exists\n" : "chop: best plan found so far, not proven optimal\n");
    if (result.stats.researches)
      std::fprintf(stderr, "chop: the first search found no plan after the task-repeat rule of loop detection cut %llu decomposition%s; searched again without it\n",
                   static_cast<unsigned long long>(result.stats.task_repeats_pruned), result.stats.task_repeats_pruned == 1 ? "" : "s");
    switch (result.status) {
      case search::SearchStatus::TIME_LIMIT: std::fputs("chop: time limit reached\n", stderr); return TIME_LIMIT;
      case search::SearchStatus::MEMORY_LIMIT:
        std::fprintf(stderr, "chop: memory limit reached (%.0f MiB; --memory-limit)\n", static_cast<double>(limits.memory_limit_bytes) / (1024.0 * 1024.0));
        return MEMORY_LIMIT;
      case search::SearchStatus::INCOMPLETE: report_incomplete(result.stats); return INCOMPLETE;
      case search::SearchStatus::NODE_LIMIT: std::fputs("chop: node limit reached\n", stderr); return NODE_LIMIT;
      case search::SearchStatus::DEPTH_LIMIT:
        std::fprintf(stderr, "chop: search depth limit %llu reached (raise --max-depth)\n", static_cast<unsigned long long>(limits.max_depth));
        return DEPTH_LIMIT;
      case search::SearchStatus::COMPLETE: break;
    }
    return result.plans.empty() && result.plans_found == 0 ? NO_PLAN : SUCCESS;
  };
  return c;
}

}  // namespace chop::tool
