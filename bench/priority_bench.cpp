// Priority planning: the paper's four-task request (planning time in the library, and the
// whole `chop plan ... --priorities` process), and 1,000 requested tasks as a whole process.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lang/loader.h"
#include "priority/ordering.h"
#include "priority/table.h"

namespace {

namespace fs = std::filesystem;

const fs::path kExample = fs::path(CHOP_SOURCE_DIR) / "examples" / "home";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The example's morning with the request cut to the paper's four tasks.
std::string four_task_problem() {
  std::string text = read_text(kExample / "problem.jshop");
  std::size_t at = text.find("(:unordered");
  return text.substr(0, at) + "(:unordered (cleanhouse flat) (send_water visitor) (open_tv tv) (emergency_fall grandma)))\n";
}

// A block of flats' worth of requests: `n` tasks over many people, devices and glasses.
std::string many_task_problem(int n) {
  std::string atoms = "(at-robot hall) (gripper-free) (sink kitchen) (part-of lounge flat) (part-of study flat) (dusty lounge) (dusty study)\n";
  const char* rooms[] = {"hall", "lounge", "kitchen", "bedroom", "study"};
  std::string text = read_text(kExample / "problem.jshop");
  std::size_t p = text.find("(path hall lounge");
  std::size_t e = text.find(")\n  (:unordered", p);
  atoms += text.substr(p, e - p) + "\n";
  std::string tasks;
  for (int i = 0; i < n; ++i) {
    std::string id = std::to_string(i);
    std::string room = rooms[(i * 7) % 5];
    switch (i % 5) {
      case 0: atoms += "(in tv" + id + " " + room + ")"; tasks += " (open_tv tv" + id + ")"; break;
      case 1: atoms += "(in c" + id + " " + room + ")"; tasks += " (open_curtain c" + id + ")"; break;
      case 2: atoms += "(in p" + id + " " + room + ")"; tasks += " (emergency_help p" + id + ")"; break;
      case 3: atoms += "(in f" + id + " " + room + ") (on-floor f" + id + ")"; tasks += " (emergency_fall f" + id + ")"; break;
      case 4:
        atoms += "(in g" + id + " kitchen) (glass g" + id + ") (empty g" + id + ") (in v" + id + " " + room + ")";
        tasks += " (send_water v" + id + ")";
        break;
    }
    atoms += '\n';
  }
  return "(defproblem many flat (" + atoms + ") (:unordered (cleanhouse flat)" + tasks + "))\n";
}

fs::path write_temp(const std::string& name, const std::string& text) {
  fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

void BM_FourTaskPlanning(benchmark::State& state) {
  chop::lang::Model model;
  chop::diag::DiagnosticSink sink;
  chop::lang::load_domain_text(model, "domain.jshop", read_text(kExample / "domain.jshop"), sink);
  chop::lang::load_problem_text(model, "four.jshop", four_task_problem(), sink);
  auto table = chop::priority::read_priorities_file((kExample / "home.priorities").string());
  chop::logic::FunctionTable functions;
  chop::search::Planner planner(model, functions);
  const auto& part = model.problems.front().parts.front();
  for (auto _ : state) {
    sink.clear();
    auto tasks = chop::priority::requested_tasks(model, part, table, sink);
    auto r = chop::priority::plan_by_priority(planner, model, part, tasks, {});
    benchmark::DoNotOptimize(r.plan.steps.size());
  }
}
BENCHMARK(BM_FourTaskPlanning)->Unit(benchmark::kMicrosecond);

void run_tool(benchmark::State& state, const fs::path& problem) {
  std::string cmd = std::string(CHOP_TOOL) + " plan " + (kExample / "domain.jshop").string() + " " + problem.string() + " --priorities " +
                    (kExample / "home.priorities").string() + " >/dev/null 2>&1";
  for (auto _ : state) {
    int rc = std::system(cmd.c_str());
    if (rc != 0) state.SkipWithError("chop plan failed");
  }
}

void BM_FourTaskWholeProcess(benchmark::State& state) { run_tool(state, write_temp("chop_bench_four.jshop", four_task_problem())); }
BENCHMARK(BM_FourTaskWholeProcess)->Unit(benchmark::kMillisecond);

void BM_ThousandTasksWholeProcess(benchmark::State& state) { run_tool(state, write_temp("chop_bench_1000.jshop", many_task_problem(999))); }
BENCHMARK(BM_ThousandTasksWholeProcess)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
