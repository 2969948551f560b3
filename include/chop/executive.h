// chop's executive, the public API a robot's control loop (or a server, a ROS node, a
// Python program) drives while the robot works.
//
// Requests (task terms such as "(emergency_fall grandma)") arrive at any time. The
// loop asks for the action to run now, runs it, and reports it done or failed, with
// what the failure changed in the world; sensors report changes of their own. Between
// actions the executive replans from the world as it is, with every unfinished
// request's remaining work, ordered by the priority table: category rank, then shorter
// execution time, then arrival. The running request keeps the robot until it is done,
// except that a request of a preempting category (the emergencies) takes it at the next
// action boundary. A request that cannot be planned when its turn comes is reported
// impossible, with the reason.
//
//   chop::Executive ex;
//   ex.load_domain_file("domain.jshop");
//   ex.load_problem_file("problem.jshop");        // the initial world (and requests at time 0)
//   ex.load_priorities_file("home.priorities");
//   ex.start();
//   ex.submit("(emergency_fall grandma)");
//   while (auto action = ex.next_action()) {
//     bool ok = robot.run(action->name, action->args);
//     if (ok) ex.done(action->id);
//     else ex.failed(action->id, {{"(blocked kitchen)"}, {}});
//   }
//
// Time. Every call that changes the executive takes the time it happens at, in seconds.
// Left out, it is the executive's clock: seconds on a steady clock since start(). Give
// times explicitly to replay or simulate (chop::Simulation does); the decisions depend
// only on the calls and their times, so the same calls at the same times give the same
// log, the same actions and the same schedule.
//
// Several robots. The robots are the objects named by `(robot NAME)` atoms of the problem's
// initial state (ExecutiveOptions::robot_predicate names another predicate). Without such
// atoms there is one implicit robot and nothing names a robot. With them, each robot's
// control loop asks next_action(robot) and reports its actions done or failed, all at the
// same time, on one shared world; the executive shares the requests out among the robots
// by priority, each to the robot that would finish it soonest, and plans for robot R with
// `(self R)` in the state. The rule that keeps the robots from getting in each other's
// way (docs/fleet.md): an action starts only when its precondition holds in the current
// world; its deletions apply when it starts, its additions when it is reported done; a
// failed action's deletions are restored, then the failure's change applies; a robot's
// next work is planned from the world as its own running action will leave it, the other
// robots' running actions counted by their deletions. When a robot's next action no
// longer applies (another robot took the cup), its work is replanned, never dispatched
// blindly. A request of a preempting category goes to the robot that would finish it
// first, which drops its lower-category request at its next action boundary.
//
// Threads. An Executive is not thread-safe: call it from one thread at a time (a server
// holds a mutex around it). Event handlers run inside the call that caused the event.
//
// Errors. Malformed or unknown input (a task that is not ground, names no task of the
// domain, or has the wrong number of arguments; an atom that is not ground) throws
// chop::Error with the position in the text, as `chop check` prints it; the executive is
// left unchanged. A call that does not fit the executive's state (an unknown request or
// action id, done() for an action that is not running) throws chop::StateError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "chop/chop.h"
#include "chop/plugin.h"

namespace chop {

// How the executive orders the requests it has.
enum class ExecPolicy {
  PRIORITY,  // by the priority table; emergencies preempt at the next action boundary
  ARRIVAL,   // arrival order, never preempting (a baseline; one robot only)
  JSHOP2,    // every unfinished request in one :unordered task list, as JSHOP2 would (a baseline; one robot only)
  // Baselines with several robots (Simulation only):
  QUICKEST_FINISH,  // each request, in arrival order, kept by the robot that would finish it first; no categories, no preemption
  ONE_ROBOT,        // PRIORITY with the first robot alone
};
const char* to_string(ExecPolicy p);  // "priority", "arrival", "jshop2", "quickest-finish", "one-robot"

// Inside one category (PRIORITY policy): the table's execution times, or the order with
// the least total waiting from where the robot is, travel included.
enum class RequestOrder { TABLE, OPTIMAL };
const char* to_string(RequestOrder o);  // "table", "optimal"

enum class RequestState {
  WAITING,     // not started yet, or preempted and waiting to resume
  RUNNING,     // one of its actions has run and it is not finished
  DONE,
  IMPOSSIBLE,  // could not be planned when its turn came; see `reason`
  CANCELLED,
};
const char* to_string(RequestState s);  // "waiting", "running", "done", "impossible", "cancelled"

struct ExecutiveOptions {
  ExecPolicy policy = ExecPolicy::PRIORITY;
  RequestOrder order = RequestOrder::TABLE;
  int preempt_rank = 1;               // categories with rank <= this preempt; 0: none do
  bool submit_problem_tasks = true;   // the problem's task list becomes requests at time 0
  bool keep_log = true;               // keep every event for log(); handlers get them either way
  // Finished requests (done, impossible, cancelled) kept beyond this many, oldest finished
  // first, are retired: requests() and schedule().rows leave them out, request(id) throws
  // StateError RETIRED, and the schedule's totals still count them. For a long-running
  // executive (chop serve keeps 1,000); 0 keeps every request, as a finite run wants.
  std::size_t keep_finished = 0;
  bool replan_every_action = false;   // replan at every action boundary, not only after a change
  // Limits of each planner call.
  uint64_t node_limit = 200'000;
  double time_limit_seconds = 0;      // 0: none
  uint64_t max_depth = 1'000'000;
  // The predicate whose `(PREDICATE NAME)` atoms in the initial state name the robots.
  std::string robot_predicate = "robot";
};

// Atoms that appear in and disappear from the world, as text: "(blocked kitchen)".
struct WorldChange {
  std::vector<std::string> add;
  std::vector<std::string> del;
};

// The action the robot is to run now.
struct Action {
  uint64_t id = 0;                // unique over the executive's life: 1, 2, 3, ...
  std::string text;               // "(!move dock bedroom)"
  std::string name;               // "!move"
  std::vector<std::string> args;  // {"dock", "bedroom"}
  double cost = 0;
  double duration = 0;            // expected: from the durations table, else the cost
  uint32_t request = 0;           // the request it serves
  double start = 0;               // when next_action() gave it out
  std::string robot;              // the robot that runs it; empty with one implicit robot
};

struct RequestInfo {
  uint32_t id = 0;       // 0, 1, 2, ... in arrival order
  std::string task;      // "(emergency_fall grandma)"
  std::string category;  // empty when the priority table does not list the task
  int rank = 0;          // 0 when unlisted
  double table_time = 0; // execution time from the table
  RequestState state = RequestState::WAITING;
  double arrival = 0;
  double deadline = -1;  // when it should be done by; -1: no deadline
  double start = -1;     // its first action started; -1: not yet
  double finish = -1;    // done, impossible or cancelled; -1: not yet
  std::string reason;    // IMPOSSIBLE: why
  uint32_t actions = 0, failures = 0, preemptions = 0;
  std::string robot;                // with several robots: the one it is given to now, if any
  std::vector<std::string> robots;  // with several robots: those that ran its actions
  std::string pinned;               // with several robots: the only one that may serve it, if submitted so
};

// One line of the executive's log.
struct Event {
  uint64_t seq = 0;      // 1, 2, 3, ... over the executive's life
  double time = 0;
  std::string kind;      // arrive, replan, preempt, start, finish, fail, change, done,
                         // impossible, cancel, note
  int request = -1;      // the request concerned, or -1
  std::string text;      // e.g. "start (!move dock bedroom) for (emergency_fall grandma)"
  std::string robot;     // with several robots: the robot concerned, if any
};

// The schedule: every request with its times; unfinished ones forecast from the plan.
struct ScheduleRow {
  uint32_t request = 0;
  std::string task, category;
  int rank = 0;
  RequestState state = RequestState::WAITING;
  double arrival = 0, start = -1, finish = -1;
  double response = -1;   // finish - arrival, for requests done
  bool projected = false; // start/finish are a forecast from the current plan
  double deadline = -1;   // -1: none
  // With a deadline: done by it (`met`), or done after it or still open past it (`missed`,
  // forecast when `projected`); neither while it may still be met, or when impossible or
  // cancelled. `lateness` is finish - deadline (negative: done that much early).
  bool met = false, missed = false;
  double lateness = 0;
  std::string reason;
  uint32_t actions = 0, failures = 0, preemptions = 0;
  std::vector<std::string> robots;  // with several robots: those that worked on it
  std::string robot;                // with several robots: the one it is given to, while unfinished
};

// The totals count every request the executive was given, retired ones included.
struct Schedule {
  ExecPolicy policy = ExecPolicy::PRIORITY;
  std::vector<ScheduleRow> rows;  // the requests held (not retired), in arrival order
  std::size_t requests = 0, done = 0, impossible = 0, cancelled = 0, unfinished = 0;
  double total_response = 0, mean_response = 0, max_response = 0;
  double makespan = 0;  // the last finish of a request done
  std::size_t deadlines = 0, met = 0, missed = 0;  // requests with a deadline; met; missed
  double total_lateness = 0;                       // past the deadlines missed
  struct Category {
    std::string name;
    int rank = 0;
    std::size_t done = 0;
    double total_response = 0;
    std::size_t missed = 0;  // deadlines missed
    double lateness = 0;
  };
  std::vector<Category> categories;  // by rank
  std::size_t retired = 0;  // finished requests left out of `rows` (keep_finished)
};

// One step of the current plan, in the order the robot will run them.
struct PlannedStep {
  std::string action;  // "(!move dock bedroom)"
  uint32_t request = 0;
  double cost = 0;
  double duration = 0;
  bool running = false;  // the action the robot is running now
  std::string robot;     // with several robots: the robot that will run it
};

// A task the robot can be asked to do: a task of the domain, with its category.
struct TaskKind {
  std::string name;   // "emergency_fall"
  uint32_t arity = 0;
  std::string category;
  int rank = 0;
  double table_time = 0;
};

// Thrown by a call that does not fit the executive's state.
class StateError : public std::logic_error {
public:
  enum class Kind {
    NOT_STARTED,      // start() has not been called, or loading after start()
    UNKNOWN_REQUEST,  // no request has this id
    UNKNOWN_ACTION,   // no action has this id
    NOT_RUNNING,      // the action is not the one running (already reported, or superseded)
    RETIRED,          // the request finished and was retired (ExecutiveOptions::keep_finished)
    UNKNOWN_ROBOT,    // no robot has this name
    ROBOT_NEEDED,     // several robots: the call must say which
  };
  StateError(Kind kind, const std::string& what) : std::logic_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

private:
  Kind kind_;
};

class Executive {
public:
  Executive();
  ~Executive();
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;

  // Loading, before start(). Each throws chop::Error with the diagnostic.
  void load_domain_file(const std::string& path);
  void load_domain_text(const std::string& name, const std::string& text);
  // The problem's first (state, task list) pair: the initial world, and requests at time 0.
  void load_problem_file(const std::string& path);
  void load_problem_text(const std::string& name, const std::string& text);
  // '(defpriorities name (:category emergency 1 (emergency_fall 5) ...) ...)'; without
  // one, every request is unlisted and served in arrival order.
  void load_priorities_file(const std::string& path);
  void load_priorities_text(const std::string& name, const std::string& text);
  // '(defdurations name (!operator time)...)'; actions of other operators last their cost.
  void load_durations_file(const std::string& path);
  void load_durations_text(const std::string& name, const std::string& text);
  // User functions and comparators, registered before start().
  FunctionRegistry& functions();

  // Checks what was loaded (a domain and a problem are needed) and starts the clock.
  void start(const ExecutiveOptions& options = {});
  bool started() const;
  const ExecutiveOptions& options() const;
  // Warnings from loading and checking (unknown tasks in the priority table, ...).
  std::vector<Diagnostic> warnings() const;

  // A request arrives; returns its id. `source` names the text in error messages.
  // `deadline` (the executive's clock, like `time`) is when it should be done by: the
  // schedule says whether it was met and by how much, and RequestOrder::OPTIMAL orders
  // by least lateness first. A deadline that is negative or not a number throws chop::Error.
  // With several robots, `robot` pins the request to that robot: only it may serve it.
  uint32_t submit(const std::string& task, std::optional<double> time = std::nullopt, const std::string& source = "request",
                  std::optional<double> deadline = std::nullopt, const std::string& robot = "");
  // Cancels a request that has not finished; returns false when it had (done, impossible
  // or cancelled, retired or not). An action of it that is running goes on until it is reported; nothing
  // more is done for it.
  bool cancel(uint32_t request, std::optional<double> time = std::nullopt);

  // The action to run now, or nothing when there is nothing to do. While an action is
  // running (given out and not yet reported), returns that same action again. With
  // several robots, name the robot (StateError ROBOT_NEEDED otherwise, UNKNOWN_ROBOT for
  // a name that is none of them); with one implicit robot, an empty name.
  std::optional<Action> next_action(std::optional<double> time = std::nullopt);
  std::optional<Action> next_action(const std::string& robot, std::optional<double> time = std::nullopt);
  // The running action finished as planned: its effects now hold. (With several robots,
  // the action's id says whose it is.)
  void done(uint64_t action, std::optional<double> time = std::nullopt);
  // The running action failed: its effects do not hold, `changes` do. `why` goes into the log.
  void failed(uint64_t action, const WorldChange& changes = {}, std::optional<double> time = std::nullopt, const std::string& why = "");
  // The robot's sensors saw the world change; the next action boundary replans. `robot`
  // (several robots) names the robot whose sensors saw it, for the log; empty: none.
  void update_world(const WorldChange& changes, std::optional<double> time = std::nullopt, const std::string& source = "world",
                    const std::string& robot = "");

  // A line of the caller's own in the log.
  void note(const std::string& text, std::optional<double> time = std::nullopt);

  // What the executive knows now.
  // The robots' names, in the order the problem names them; empty with one implicit robot.
  std::vector<std::string> robots() const;
  // The running action; with several robots, the one given out first of those running.
  std::optional<Action> running() const;
  std::optional<Action> running(const std::string& robot) const;  // that robot's
  std::vector<Action> running_actions() const;                    // every robot's, by robot
  std::vector<RequestInfo> requests() const;  // those held: every unfinished one, the recent finished
  RequestInfo request(uint32_t id) const;  // throws StateError for an unknown or retired id
  Schedule schedule() const;
  std::vector<PlannedStep> plan() const;   // the remaining actions of the current plan
  // The current plan with its decomposition, as a JSON array, one element per part of the
  // plan in the order the robot runs them (with several robots: robot by robot, each
  // element with "robot": NAME first): {"requests": [ids], "roots": [[node ids] per
  // request], "executed": steps of it done, "plan": {...}}, where "plan" is a plan as
  // `chop plan --format json` writes it (docs/json-format.md: steps, and the tree with
  // "roots" and "nodes"). The leaves whose step is past "executed" are plan()'s steps
  // (but for those of a request cancelled meanwhile, until the next replan drops them).
  std::string plan_json() const;
  // The atoms that hold, in insertion order; with several robots, the running actions'
  // deletions applied and not yet their additions.
  std::vector<std::string> world() const;
  std::vector<Event> log() const;          // with keep_log; empty otherwise
  std::vector<TaskKind> task_kinds() const;  // the domain's tasks with their categories
  bool idle() const;                       // no action running (on any robot) and no request unfinished
  // The log, the actions run and the schedule as `chop run` prints them: "text", "json"
  // or "html" (the log needs keep_log). `title` names the run (the journal, say).
  std::string report(const std::string& format, const std::string& title = "") const;
  double now() const;                      // the executive's clock

  // Event handlers, called for each event as it happens, in order.
  using EventHandler = std::function<void(const Event&)>;
  uint64_t subscribe(EventHandler handler);
  void unsubscribe(uint64_t subscription);

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

private:
  std::unique_ptr<Impl> impl_;
};

// `chop run`: the executive over a list of events in simulated time. Actions last their
// duration; events that come while an action runs take effect at once (a failure of
// the running action ends it there); the executive sees them at the next boundary. The
// same requests and events are run under each policy asked for, for comparison. With
// several robots, every robot acts at once (docs/fleet.md), and the report ends with a
// lower bound on the response any schedule could give.
class Simulation {
public:
  Simulation();
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void load_domain_file(const std::string& path);
  void load_problem_file(const std::string& path);
  void load_priorities_file(const std::string& path);
  void load_durations_file(const std::string& path);
  // '(defevents name domain (at time what)...)'
  void load_events_file(const std::string& path);
  FunctionRegistry& functions();
  std::vector<Diagnostic> warnings() const;

  struct Result {
    ExecPolicy policy = ExecPolicy::PRIORITY;
    std::vector<Event> log;  // with several robots, each event names its robot
    Schedule schedule;
    uint64_t replans = 0;
    bool stopped = false;  // hit the safety stop on the number of actions
  };
  // Runs every policy in `policies`, the first one being the one reported in detail.
  // Empty: PRIORITY, ARRIVAL, JSHOP2 with one implicit robot; PRIORITY, ONE_ROBOT,
  // QUICKEST_FINISH with several robots (a policy that does not fit the problem's robots
  // throws chop::Error).
  std::vector<Result> run(const ExecutiveOptions& options, const std::vector<ExecPolicy>& policies = {});
  // The problem's robots (after load_problem_file()); empty with one implicit robot.
  std::vector<std::string> robots() const;
  // The last run as `chop run` prints it: "text", "json" or "html".
  std::string report(const std::string& format) const;

  struct Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace chop
