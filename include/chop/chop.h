// chop's public library API: load JSHOP2 domains and problems, plan, read the plans
// and their decomposition trees. The library never prints and never exits; bad input
// is reported by throwing chop::Error.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "chop/plugin.h"

namespace chop {

struct Diagnostic {
  std::string severity;  // "error", "warning" or "note"
  std::string file;
  uint32_t line = 0, column = 0;
  std::string message;
  std::vector<std::string> context;  // innermost first, e.g. "in method 2 of task 'send_water'"
  std::string rendered;              // compiler-style text with the source line and a caret
};

// Thrown for malformed or inconsistent input, and for errors met while planning.
class Error : public std::runtime_error {
public:
  explicit Error(Diagnostic d) : std::runtime_error(d.rendered), diagnostic_(std::move(d)) {}
  const Diagnostic& diagnostic() const { return diagnostic_; }

private:
  Diagnostic diagnostic_;
};

// Where chop deliberately differs from JSHOP2 1.0.3 (README "Where chop differs from
// JSHOP2", docs/jshop2-compat.md), which semantics to plan with.
enum class Compat {
  CHOP,    // a method's top-level :unordered list is unordered; a forall effect finds
           // every satisfier before it changes any atom
  JSHOP2,  // as JSHOP2 1.0.3: that list stays ordered, and a forall effect changes
           // atoms while it enumerates (deleting skips atoms)
};

struct PlanOptions {
  uint64_t max_plans = 1;          // 0: all plans
  double time_limit_seconds = 0;   // 0: none
  uint64_t node_limit = 0;         // 0: none
  uint64_t max_depth = 1'000'000;  // 0: none
  // Branch and bound for the cheapest plans: the max_plans cheapest distinct plans,
  // cheapest first (operator costs must be non-negative). With a limit, the best so far.
  bool optimize_cost = false;
  Compat compat = Compat::CHOP;
  // The search additions for recursive domains (docs/search.md). AUTO: off for JSHOP2
  // input, which keeps JSHOP2's exact search; for HDDL input all on (loop detection of
  // nodes seen before and of repeated tasks, unreachable-branch pruning), depth-first.
  enum class Toggle { AUTO, ON, OFF };
  enum class Search { AUTO, DEPTH_FIRST, ITERATIVE_DEEPENING };
  Toggle loop_detection = Toggle::AUTO;     // prune a node repeating one on its own path
  Toggle prune_visited = Toggle::AUTO;      // with it, and one plan asked for: any node seen before
  Toggle prune_task_repeats = Toggle::AUTO; // with it: a task met again, same state, inside its own decomposition
  Toggle prune_unreachable = Toggle::AUTO;  // skip branches that can never complete
  Search search = Search::AUTO;             // ITERATIVE_DEEPENING: depth bound 64, doubling
  // Stop (MEMORY_LIMIT) once the process's resident memory passes this; 0: none.
  uint64_t memory_limit_bytes = 0;
};

// INCOMPLETE: no plan was found, but a rule that can lose plans cut part of the search
// (Stats::task_repeats_pruned, scope_limited), so that is no proof that none exists.
enum class Status { COMPLETE, TIME_LIMIT, NODE_LIMIT, DEPTH_LIMIT, INCOMPLETE, MEMORY_LIMIT };

struct TreeNode {
  std::string task;    // e.g. "(send_water person1)" or "(!move dock kitchen)"
  bool primitive = false;
  std::string method;  // compound: the method's task name; empty for primitive tasks
  std::string branch;  // compound: the branch label, or "branch N" when unnamed
  int step = -1;       // primitive: index of its action in Plan::actions
  std::vector<int> children;
};

struct Plan {
  std::vector<std::string> actions;  // JSHOP2's printed form, e.g. "(!move dock kitchen)"
  std::vector<double> costs;
  // actions[i] in parts: the operator's name ("!move") and each argument as printed.
  struct Step {
    std::string name;
    std::vector<std::string> args;
  };
  std::vector<Step> steps;
  double cost = 0;
  std::vector<TreeNode> tree;        // the decomposition tree
  std::vector<int> roots;            // the requested tasks, in request order
  // The chain from action `i` up to its requested task: "(!move a b)", then
  // "(goto b) by goto/drive", ... ending at the requested task.
  std::vector<std::string> chain(std::size_t action) const;
};

struct Stats {
  uint64_t nodes = 0, backtracks = 0, satisfier_checks = 0, max_depth = 0;
  double seconds = 0;
  uint64_t pruned = 0, bound_improvements = 0;  // optimize_cost: branches cut by the bound; plans kept
  uint64_t loops_pruned = 0, unreachable_pruned = 0, iterations = 0;  // search additions
  uint64_t task_repeats_pruned = 0, scope_limited = 0, researches = 0;  // what can lose plans (docs/search.md)
};

struct PlanResult {
  Status status = Status::COMPLETE;
  std::vector<Plan> plans;
  Stats stats;
  bool optimal = false;  // optimize_cost: the plans are proven the cheapest
};

// The plans as `chop plan` prints them: JSHOP2's text, without its "Time Used" line.
std::string jshop2_text(const std::vector<Plan>& plans);

// The labels of a time axis from 0 to `end`: 0, step, 2 step, ... up to `end`, the step
// being the smallest of 1, 2 and 5 times a power of ten that gives at most `at_most`
// intervals: the axis of `chop run --format html` (and of `chop serve`'s page).
std::vector<double> axis_ticks(double end, int at_most);

// The priority layer: the requested tasks planned one after another, by category rank,
// then shorter execution time (or, with OPTIMAL, the order that keeps each category
// waiting least), as `chop plan --priorities F [--order optimal] [--schedule]` does.
struct PriorityOptions {
  PlanOptions plan;                 // limits of each search (max_plans and optimize_cost are ignored)
  std::string table_file;           // '(defpriorities name (:category c rank (task time)...)...)'
  std::string table_text;           // or the table's text (used when table_file is empty)
  std::string table_name = "priorities";  // names table_text in error messages
  enum class Order { TABLE, OPTIMAL } order = Order::TABLE;
  bool cost_durations = false;      // time tasks by their actions' costs, not the table's times
  bool compare = false;             // also schedule the request order and plain JSHOP2's plan
  std::size_t max_orders = 1000;    // orders tried when the priority order has no plan
};

struct ScheduledTask {
  uint32_t request = 0;             // position in the problem's task list, 0-based
  std::string task;                 // "(send_water person1)"
  std::string category;             // empty when the table does not list the task
  int rank = 0;                     // 1 highest; 0 unlisted
  uint32_t position = 0;            // 1-based place in execution order
  double duration = 0, start = 0, finish = 0;
  double waiting = 0;               // from the request (time 0) until the task is done
  std::vector<uint32_t> steps;      // its actions' indices in the plan
};

struct TaskSchedule {
  std::string order;                // "priority", "optimal", "spt", "request" or "jshop2"
  bool planned = true;              // false: that order has no plan (times are the table's)
  std::vector<ScheduledTask> tasks; // in execution order
  struct Total {
    std::string category;
    int rank = 0;
    std::size_t tasks = 0;
    double waiting = 0;
  };
  std::vector<Total> totals;        // per category, by rank
  double total_waiting = 0, makespan = 0;
};

struct PriorityResult {
  PlanResult result;                // one plan per problem part that has one
  // Per plan, its schedules: the order planned first, then the others asked for.
  std::vector<std::vector<TaskSchedule>> schedules;
  std::string schedule_text;        // compare: the table `chop plan --schedule` prints
  std::vector<std::string> notes;   // e.g. "moved (x) after (y): ..." or the optimal order's figures
  std::vector<std::string> failures;  // parts with no order that has a plan, and why
  std::vector<Diagnostic> warnings;   // tasks the table does not list, names the domain lacks
};

class Session {
public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void load_domain_file(const std::string& path);
  void load_domain_text(const std::string& name, const std::string& text);
  void load_problem_file(const std::string& path);
  void load_problem_text(const std::string& name, const std::string& text);
  std::size_t problem_count() const;

  // Where user functions and comparators are registered before planning.
  FunctionRegistry& functions();

  // Both planning calls first run the static checks `chop check` runs, on the domain and
  // every problem loaded (once until the next load), and throw chop::Error with the first
  // error: a task that no operator or method takes, an unbound effect variable, ... With
  // PlanOptions::compat = Compat::JSHOP2 a task use JSHOP2 1.0.3 plans as a task that
  // always fails is planned so, and is only a warning.
  PlanResult plan(const PlanOptions& options = {}, std::size_t problem = 0);
  // Plans the problem's requested tasks by priority. Throws chop::Error for a bad table.
  PriorityResult plan_by_priority(const PriorityOptions& options, std::size_t problem = 0);

  // Warnings collected while loading, those of the static checks (`chop check`), and one
  // at each construct JSHOP2 1.0.3 plans differently (which PlanOptions::compat =
  // Compat::JSHOP2 plans as JSHOP2 does).
  std::vector<Diagnostic> warnings() const;

  struct Impl;
  Impl& impl() { return *impl_; }

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace chop
