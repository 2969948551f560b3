// The executive a robot's control loop drives: requests (task terms) arrive at any
// time; the loop asks for the next action, runs it, and reports it done or failed
// (with what changed in the world). Between actions the executive replans from the
// current world, whenever something changed since the last plan (a request arrived,
// an action failed, the world changed), with every unfinished request's remaining
// work, ordered by the policy:
//
//  - PRIORITY: category rank, then inside each category by the order option: TABLE,
//    shorter execution time (from the priority table), then arrival; OPTIMAL, least
//    total lateness past the deadlines, then least total waiting, each request timed by
//    planning its remaining work alone from the state the ones before it leave (travel
//    included), as `chop plan --order optimal` does; in a preempting category only among
//    the orders where, projected, no request finishes later than in the TABLE order
//    (an emergency is never served later for the others' sake). The running request keeps the robot until it is done,
//    except that a request of a preempting category (rank <= preempt_rank, the
//    emergencies) takes it at the next action boundary; the preempted request is
//    resumed later, replanned from the world it is then in.
//  - ARRIVAL: arrival order, never preempting (a baseline).
//  - JSHOP2: every unfinished request in arrival order in one `:unordered` task list,
//    emergencies `:immediate`, planned as a whole as JSHOP2 would (a baseline); the
//    actions of different requests may interleave.
//
// A request's remaining work is what its decomposition tree has not done yet: the
// unexecuted subtrees, in order. When that no longer plans (the world moved under
// it), the request's task is planned again from scratch; when that fails too and the
// request is next to run, it is reported impossible, with the reason. Requests that
// do not plan behind others are kept waiting and tried again when their turn comes.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "exec/events.h"
#include "exec/requests.h"
#include "exec/segment.h"
#include "exec/world.h"
#include "lang/model.h"
#include "logic/functions.h"
#include "priority/optimal_order.h"
#include "priority/table.h"
#include "search/plan.h"
#include "search/planner.h"

namespace chop::exec {

// How the PRIORITY policy orders the open requests inside a category.
enum class Order : uint8_t { TABLE, OPTIMAL };
const char* order_name(Order o);  // "table", "optimal"
bool parse_order(std::string_view name, Order& out);

class Executive;

struct ExecutiveOptions {
  Policy policy = Policy::PRIORITY;
  Order order = Order::TABLE;     // PRIORITY: the order inside each category
  // OPTIMAL: every category with at most this many open requests is ordered exactly by
  // branch and bound (at most `optimal_node_limit` nodes, then the best found); a larger
  // one makes the replan use best insertion and pairwise swaps. The log says which. Both
  // limits are counts, never a clock: the same events give the same decisions on any
  // machine under any load.
  std::size_t optimal_exact_max = 8;
  uint64_t optimal_node_limit = 20'000;
  // OPTIMAL: remember each request's plan from each state from one replan to the next
  // (off: plan everything again at every replan, as a baseline for bench/morning_bench).
  bool remember_plans = true;
  int preempt_rank = 1;           // categories with rank <= this preempt (0: none do)
  bool log = true;                // keep the log (off for long runs)
  // Finished requests (done, impossible, cancelled) held beyond this many, oldest
  // finished first, leave the request table; the schedule's totals still count them.
  // 0: every request is held (a finite run reports them all).
  std::size_t keep_finished = 0;
  bool replan_every_action = false;  // replan at every boundary, not only after a change
  search::SearchLimits limits{1, 0.0, 200'000, 1'000'000};
  // How long an action lasts, for the projected schedule; default: its cost.
  std::function<double(lang::TermId action, double cost)> duration;
  // PRIORITY, when set: each time the robot is free to take a request (nothing running
  // that keeps it), it takes the one this returns among `candidates`, the open requests
  // of the best category present, in the order's preference. With it the executive also
  // replans whenever a request finishes, so every such moment is a choice. The
  // clairvoyant yardstick (exec/clairvoyant.h) searches over these choices.
  std::function<uint32_t(const Executive& executive, const std::vector<uint32_t>& candidates, double time)> choose;
  // Called for every log entry as it is made, whether or not `log` keeps them.
  std::function<void(const LogEntry&)> on_log;
};


class Executive {
public:
  // `table` may be null (every request unlisted); it must outlive the executive.
  Executive(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
            std::vector<lang::TermId> initial_world, ExecutiveOptions options = {});

  // A request arrives; returns its id. It is planned at the next action boundary.
  // `deadline` (absolute time, -1: none) is when it should be done by.
  uint32_t submit(lang::TermId task, double time, double deadline = -1.0);
  // The world changed on its own (not through an action).
  void change_world(const WorldChange& change, double time);

  // At an action boundary: replans if needed and starts the next action; nullopt when
  // there is nothing to do. Throws std::logic_error while an action is running.
  std::optional<NextAction> next_action(double time);
  // The running action finished as planned: its effects now hold.
  void action_done(double time);
  // The running action failed: its effects do not hold, `change` does. `why`, when
  // given, goes into the log line.
  void action_failed(const WorldChange& change, double time, const std::string& why = "");
  // Cancels an unfinished request; false when it had finished. A running action of it
  // goes on until it is reported, and nothing more is planned for it.
  bool cancel(uint32_t request, double time);

  // Adds a line to the log (the driver's own events).
  void note(double time, std::string text) { add_log(time, LogKind::NOTE, -1, std::move(text)); }

  bool running() const { return running_.has_value(); }
  const std::optional<NextAction>& running_action() const { return running_; }
  // No action running and no request unfinished.
  bool idle() const;

  const RequestTable& requests() const { return requests_; }
  const std::vector<LogEntry>& log() const { return log_; }
  const std::vector<lang::TermId>& world() const { return world_.atoms(); }
  ExecSchedule schedule() const;

  // The steps of the current plan not yet done, in order; the running one first.
  struct PlannedStep {
    lang::TermId action = 0;
    double cost = 0.0;
    uint32_t request = 0;
    bool running = false;
  };
  std::vector<PlannedStep> planned_steps() const;

  using Segment = exec::Segment;

  const std::vector<Segment>& agenda() const { return agenda_; }

  struct Stats {
    uint64_t replans = 0, planner_calls = 0, nodes = 0;
    double replan_seconds = 0.0, max_replan_seconds = 0.0;
    uint64_t optimal_exact = 0, optimal_heuristic = 0;  // OPTIMAL replans proven / by the heuristic
  };
  const Stats& stats() const { return stats_; }

private:
  void replan(double time);
  std::string order_optimally(std::vector<uint32_t>& order, std::size_t fixed, double time);
  void take_choice(std::vector<uint32_t>& order, double time);
  bool plan_alone(uint32_t r, World& projected, std::string& why);
  bool plan_together(const std::vector<uint32_t>& order, double time);
  void plan_in_order(const std::vector<uint32_t>& order, double time);
  std::vector<lang::TermId> remaining_work(uint32_t r) const;
  void finish_requests(double time);
  void mark_impossible(uint32_t r, double time, std::string reason);
  void drop_from_agenda(uint32_t r);
  void add_log(double time, LogKind kind, int request, std::string text);
  void finished_now(uint32_t r);  // r just finished: a candidate for retiring
  void retire_finished();         // drops the finished requests beyond keep_finished
  std::optional<search::Plan> plan_tasks(const std::vector<lang::TermId>& atoms, const lang::TaskTree& tasks, std::string& why);
  double duration_of(lang::TermId action, double cost) const;
  std::string text(lang::TermId t) const;
  bool before(const Request& a, const Request& b) const;  // the ordering policy

  const lang::Model& model_;
  const logic::FunctionTable& functions_;
  const priority::PriorityTable* table_;
  ExecutiveOptions options_;
  search::Planner planner_;
  World world_;
  RequestTable requests_;
  FinishedWindow finished_;             // with keep_finished: the finished requests held, and the retired ones' totals
  std::vector<uint32_t> open_;          // unfinished requests, in arrival order
  std::vector<Segment> agenda_;         // the current plan, segment by segment
  std::optional<NextAction> running_;
  std::optional<ActionEffects> running_effects_;
  double now_ = 0.0;                    // time of the latest call
  double running_start_ = 0.0;
  int current_ = -1;                    // request that had the robot last, while unfinished
  bool dirty_ = true;
  std::vector<LogEntry> log_;
  Stats stats_;
  // OPTIMAL: every request planned alone from a state, kept from replan to replan (the
  // state a request leaves is where the next one starts once it has run as planned).
  priority::TimerMemo memo_;
  static constexpr std::size_t kMemoRuns = 20'000;  // more remembered: start again
};

}  // namespace chop::exec
