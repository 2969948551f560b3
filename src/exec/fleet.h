// The executive for several robots sharing one world (a care home's, a ward's): the
// requests are shared out among the robots by priority, every robot runs its own actions
// at the same time as the others, under the concurrency rule of exec/shared_world.h.
//
// Planning for a robot. When the fleet plans a request for robot R, the planner's state
// is the world R's next work starts from (shared_world.h), holding `(self R)` and no other
// `self` atom: one method serves every robot. A robot for which the request does not
// plan (no method applies for it: it cannot lift, it is not holding the cup) is not a
// candidate for it. Each action is run by the robot its request was planned for.
//
// Allocation (FleetPolicy::PRIORITY), at each replan:
//  1. The open requests are ordered as the one-robot executive orders them: category
//     rank, then shorter table time, then arrival.
//  2. A robot's current request (it has run an action of it and it is unfinished) keeps
//     the robot, unless a request of a preempting category needs it: each such request,
//     in order, goes to the robot that would finish it first, counting for each robot
//     what it must finish before (its running action; a current request of a preempting
//     category too). A robot that takes it drops its lower-category request at its next
//     action boundary: the request goes back to the pool and may continue on any robot.
//  3. Every other request, in order, goes to the robot that would finish it soonest
//     from where that robot will be and what it will hold after the work it has been
//     given so far: its queue. So a higher-category request always gets its robot before
//     any lower one does, and no robot starts a lower-category request while a higher
//     one that it can do has no robot; a higher one may wait for the robot that finishes
//     it sooner while another robot starts lower work.
// A request that plans for no robot from where the robots are, with nothing queued that
// could change that, is impossible, with the reason.
//
// FleetPolicy::QUICKEST_FINISH is the baseline of fleet managers such as Open-RMF's
// quickest-finish dispatcher: each request, in arrival order, goes once to the robot that
// would finish it first after what it already has, and stays there; no categories, no
// preemption. (It moves only when its robot can no longer do it.)
//
// Replanning. Whenever something changed (a request arrived or finished, an action
// failed, the world changed, a robot's next action no longer applies), the next robot to
// ask replans for every robot. A robot running an action keeps its current request's
// plan until it reaches its next boundary; the others are planned again.
//
// Time and threads as for exec::Executive: every call takes its time, the decisions
// depend only on the calls and their times; not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "exec/executive.h"
#include "exec/requests.h"
#include "exec/robots.h"
#include "exec/segment.h"
#include "exec/shared_world.h"

namespace chop::exec {

enum class FleetPolicy : uint8_t {
  PRIORITY,         // categories, soonest finish, preemption (chop's)
  QUICKEST_FINISH,  // arrival order, each request kept by the robot that would finish it first
};
const char* fleet_policy_name(FleetPolicy p);  // "priority", "quickest-finish"

struct FleetOptions {
  // Of these: preempt_rank, log, on_log, keep_finished, replan_every_action, limits,
  // duration. The policy field is not used (see `policy`); the order inside each category
  // is the table's.
  ExecutiveOptions base;
  FleetPolicy policy = FleetPolicy::PRIORITY;
};

// One robot's part of the current plan.
struct RobotQueue {
  std::optional<NextAction> running;  // the action it runs now
  double running_start = 0.0;
  std::vector<uint32_t> requests;     // the requests it is to serve, in order; the first is
                                      // the one it works on (or will start next)
  int current = -1;                   // the request that holds it: started and unfinished
};

class Fleet {
public:
  // `roster` names at least one robot. `table` may be null; it must outlive the fleet.
  Fleet(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table, Roster roster,
        std::vector<lang::TermId> initial_world, FleetOptions options = {});

  // `pinned` (a roster index, -1: none): only that robot may serve the request.
  uint32_t submit(lang::TermId task, double time, double deadline = -1.0, int pinned = -1);
  // The world changed on its own; `robot` (or -1) is the robot the change concerns, for the log.
  void change_world(const WorldChange& change, double time, int robot = -1);
  // At robot `robot`'s action boundary: replans if needed and starts its next action;
  // nullopt when it has nothing to do. Throws std::logic_error while it runs an action.
  std::optional<NextAction> next_action(std::size_t robot, double time);
  void action_done(std::size_t robot, double time);
  void action_failed(std::size_t robot, const WorldChange& change, double time, const std::string& why = "");
  bool cancel(uint32_t request, double time);
  void note(double time, std::string text) { add_log(time, LogKind::NOTE, -1, std::move(text)); }

  const Roster& roster() const { return roster_; }
  std::size_t robots() const { return roster_.robots.size(); }
  const RobotQueue& queue(std::size_t robot) const { return queues_[robot]; }
  bool running(std::size_t robot) const { return queues_[robot].running.has_value(); }
  // No action running and no request unfinished.
  bool idle() const;

  const RequestTable& requests() const { return requests_; }
  const std::vector<LogEntry>& log() const { return log_; }
  // What holds now: the running actions' deletions applied, not yet their additions.
  const std::vector<lang::TermId>& world() const { return world_.current().atoms(); }
  ExecSchedule schedule() const;

  struct PlannedStep {
    lang::TermId action = 0;
    double cost = 0.0;
    uint32_t request = 0;
    uint32_t robot = 0;
    bool running = false;
  };
  // Each robot's remaining steps, robot by robot, each robot's running one first.
  std::vector<PlannedStep> planned_steps() const;
  // The plan of a request, with how far it has run (null when it has none).
  const Segment* plan_of(uint32_t request) const;

  const Executive::Stats& stats() const { return stats_; }

private:
  struct Projection;  // where a robot will be, and when, after the work given to it so far
  struct Candidate;   // a request planned for one robot from its projection

  void replan(double time);
  void allocate_priority(std::vector<uint32_t> order, std::vector<Projection>& lanes, double time);
  void allocate_quickest_finish(std::vector<uint32_t> order, std::vector<Projection>& lanes, double time);
  void keep_current(std::size_t robot, Projection& lane);
  bool keep_running_plan(std::size_t robot, Projection& lane);
  std::optional<Candidate> plan_for(uint32_t request, std::size_t robot, const Projection& lane);
  void give(uint32_t request, std::size_t robot, Candidate c, Projection& lane);
  std::optional<std::size_t> soonest(uint32_t request, const std::vector<Projection>& lanes, std::vector<std::optional<Candidate>>& found);
  std::string failure_reason(uint32_t request, const std::vector<Projection>& lanes);
  bool could_change(const std::vector<Projection>& lanes) const;
  void preempt(std::size_t robot, uint32_t by, double time);
  void finish_requests(std::size_t robot, double time);
  void mark_impossible(uint32_t request, double time, std::string reason);
  void drop(uint32_t request);  // from every queue and the plans (unless its action is running)
  void add_log(double time, LogKind kind, int request, std::string text, int robot = -1);
  void finished_now(uint32_t request);
  void retire_finished();
  bool before(const Request& a, const Request& b) const;
  bool locked(uint32_t request) const;  // an action of it is running
  bool waiting_without_robot() const;   // an open request planned for no robot at the last replan
  double duration_of(lang::TermId action, double cost) const;
  std::string text(lang::TermId t) const;
  std::string replan_summary(const std::vector<uint32_t>& order) const;

  const lang::Model& model_;
  const logic::FunctionTable& functions_;
  const priority::PriorityTable* table_;
  Roster roster_;
  FleetOptions options_;
  search::Planner planner_;
  SharedWorld world_;
  RequestTable requests_;
  FinishedWindow finished_;
  std::vector<uint32_t> open_;                       // unfinished requests, in arrival order
  std::vector<RobotQueue> queues_;                   // per robot
  std::unordered_map<uint32_t, Segment> plans_;      // request -> its current plan
  std::unordered_map<uint32_t, uint32_t> planned_for_;  // request -> the robot its plan is for
  double now_ = 0.0;
  bool dirty_ = true;
  std::vector<LogEntry> log_;
  Executive::Stats stats_;
  // Each request's plan from each state, kept from replan to replan: between two replans
  // most robots stand where they stood, so most plans are found here again.
  priority::TimerMemo memo_;
  static constexpr std::size_t kMemoRuns = 20'000;
  std::string planning_error_;  // the last one a planner call threw, for failure_reason()
};

}  // namespace chop::exec
