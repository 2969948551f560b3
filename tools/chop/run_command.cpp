// chop run: the executive over a list of events in simulated time, with the schedule it
// produces and two baselines under the same events; or, with --journal, the calls a
// `chop serve` journal recorded, replayed at their times. Built on the public executive
// API (chop/executive.h) and the journal reader of src/serve.
#include <cstdio>
#include <memory>

#include "chop/executive.h"
#include "commands.h"
#include "exit_codes.h"
#include "serve/journal.h"

namespace chop::tool {

namespace {

struct RunArgs {
  std::string domain, problem, priorities, events, durations, journal;
  std::string format = "text";
  std::string order = "table";
  std::string output;
  int preempt_rank = 1;
  std::string robot_predicate = "robot";
  std::vector<std::string> plugins;
  CLI::App* app = nullptr;
};

bool write_output(const std::string& path, const std::string& text) {
  if (path.empty()) return std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  bool ok = f && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (f) ok = std::fclose(f) == 0 && ok;
  if (!ok) std::fprintf(stderr, "chop: error: cannot write '%s'\n", path.c_str());
  return ok;
}

// The journal's calls, at their times, into a live executive loaded as the server was.
int replay(const RunArgs& a) {
  Executive ex;
  try {
    ex.load_domain_file(a.domain);
    ex.load_problem_file(a.problem);
    ex.load_priorities_file(a.priorities);
    if (!a.durations.empty()) ex.load_durations_file(a.durations);
    if (!load_plugins(a.plugins, ex.functions())) return USAGE_ERROR;
    ExecutiveOptions options;
    options.preempt_rank = a.preempt_rank;
    options.robot_predicate = a.robot_predicate;
    ex.start(options);
    serve::JournalContents journal = serve::read_journal(a.journal);
    if (journal.torn_tail) std::fprintf(stderr, "%s: warning: the last line was written only in part; it is left out\n", a.journal.c_str());
    serve::replay_journal(ex, a.journal, journal);
  } catch (const Error& e) {
    print_diagnostics(ex.warnings());
    print_diagnostics({e.diagnostic()});
    return INPUT_ERROR;
  }
  print_diagnostics(ex.warnings());
  if (!write_output(a.output, ex.report(a.format, a.journal))) return INPUT_ERROR;
  return ex.schedule().impossible ? NO_PLAN : SUCCESS;
}

}  // namespace

Command run_command() {
  auto a = std::make_shared<RunArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("run", "Simulate the executive over events: requests arriving while the robot works, failures, world changes");
    a->app->add_option("domain", a->domain, "JSHOP2 domain file")->required();
    a->app->add_option("problem", a->problem, "JSHOP2 problem file: the initial world, and its tasks are the requests at time 0")->required();
    a->app->add_option("--priorities", a->priorities, "Priority table '(defpriorities ...)'")->required();
    auto* events = a->app->add_option("--events", a->events, "Events '(defevents name domain (at time what)...)'");
    auto* journal = a->app->add_option("--journal", a->journal, "Replay a `chop serve` journal instead of simulating events: prints the log and schedule the server had");
    events->excludes(journal);
    journal->excludes(events);
    a->app->add_option("--durations", a->durations, "Action durations '(defdurations name (!operator time)...)'; others last their cost");
    a->app->add_option("--format", a->format, "Output: text, json, or html (a page with each policy's time axis: arrivals, actions, preemptions, replans)")
        ->check(CLI::IsMember({"text", "json", "html"}))
        ->default_str("text");
    a->app->add_option("-o,--output", a->output, "Write the output to this file instead of standard output");
    a->app->add_option("--order", a->order,
                       "Inside each category, table: shorter table time first; optimal: at each replan, least total lateness past "
                       "the deadlines, then least total waiting, from where the robot is (exact up to 8 open requests a category, "
                       "a heuristic beyond; the log says which), no emergency finishing later than under table from the same state")
        ->check(CLI::IsMember({"table", "optimal"}))
        ->default_str("table");
    a->app->add_option("--preempt-rank", a->preempt_rank, "Categories with this rank or better preempt the running task (0: none)")->default_str("1");
    a->app->add_option("--robot-predicate", a->robot_predicate,
                       "The robots are the objects named by (PREDICATE NAME) atoms of the initial state; with them, the requests are "
                       "shared among the robots (docs/fleet.md) and the baselines are one robot and quickest-finish, with a lower bound")
        ->default_str("robot");
    a->app->add_option("--plugin", a->plugins, "Shared library exporting chop_register() with user functions and comparators");
    a->app->footer("Exit codes: 0 every request done, 1 some request impossible (the priority run), 20 input error, 21 planning error.");
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a]() -> int {
    if (!a->journal.empty()) return replay(*a);
    if (a->events.empty()) {
      std::fprintf(stderr, "chop run: error: give --events FILE (a simulation) or --journal FILE (a replay)\n");
      return USAGE_ERROR;
    }
    Simulation sim;
    try {
      sim.load_domain_file(a->domain);
      sim.load_problem_file(a->problem);
      sim.load_priorities_file(a->priorities);
      sim.load_events_file(a->events);
      if (!a->durations.empty()) sim.load_durations_file(a->durations);
    } catch (const Error& e) {
      print_diagnostics(sim.warnings());
      print_diagnostics({e.diagnostic()});
      return INPUT_ERROR;
    }
    if (!load_plugins(a->plugins, sim.functions())) return USAGE_ERROR;
    ExecutiveOptions options;
    options.preempt_rank = a->preempt_rank;
    options.robot_predicate = a->robot_predicate;
    options.order = a->order == "optimal" ? RequestOrder::OPTIMAL : RequestOrder::TABLE;
    std::vector<Simulation::Result> runs;
    try {
      runs = sim.run(options);
    } catch (const Error& e) {
      print_diagnostics(sim.warnings());
      print_diagnostics({e.diagnostic()});
      return INPUT_ERROR;
    }
    print_diagnostics(sim.warnings());
    if (!write_output(a->output, sim.report(a->format))) return INPUT_ERROR;
    return runs[0].schedule.impossible ? NO_PLAN : SUCCESS;
  };
  return c;
}

}  // namespace chop::tool
