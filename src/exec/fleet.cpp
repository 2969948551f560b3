#include "exec/fleet.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;

const char* fleet_policy_name(FleetPolicy p) { return p == FleetPolicy::QUICKEST_FINISH ? "quickest-finish" : "priority"; }

namespace {

bool all_steps_done(const Segment& s) { return s.last_step[0] < static_cast<int>(s.executed); }

}  // namespace

Fleet::Fleet(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table, Roster roster,
             std::vector<TermId> initial_world, FleetOptions options)
    : model_(model),
      functions_(functions),
      table_(table),
      roster_(std::move(roster)),
      options_(std::move(options)),
      planner_(model, functions),
      world_(std::move(initial_world), roster_.robots.size()),
      queues_(roster_.robots.size()),
      out_of_service_(roster_.robots.size(), 0) {
  if (roster_.robots.empty()) throw std::logic_error("a fleet needs at least one robot");
  finished_.set_categories(table_);
  options_.base.limits.keep_final_states = true;
}

std::string Fleet::text(TermId t) const { return lang::term_text(*model_.terms, t); }

double Fleet::duration_of(TermId action, double cost) const { return options_.base.duration ? options_.base.duration(action, cost) : cost; }

void Fleet::add_log(double time, LogKind kind, int request, std::string text, int robot) {
  LogEntry e{time, kind, request, std::move(text), robot};
  if (options_.base.on_log) options_.base.on_log(e);
  if (options_.base.log) log_.push_back(std::move(e));
}

bool Fleet::idle() const {
  if (!open_.empty()) return false;
  return std::none_of(queues_.begin(), queues_.end(), [](const RobotQueue& q) { return q.running.has_value(); });
}

bool Fleet::waiting_without_robot() const {
  return std::any_of(open_.begin(), open_.end(), [&](uint32_t r) { return requests_[r].robot < 0 && !locked(r); });
}

bool Fleet::locked(uint32_t r) const {
  return std::any_of(queues_.begin(), queues_.end(), [r](const RobotQueue& q) { return q.running && q.running->request == r; });
}

void Fleet::finished_now(uint32_t r) {
  if (options_.base.keep_finished > 0) finished_.add(r);
}

void Fleet::retire_finished() {
  if (!finished_.over(options_.base.keep_finished)) return;
  std::vector<uint32_t> named;
  for (const RobotQueue& q : queues_) {
    if (q.running) named.push_back(q.running->request);
    named.insert(named.end(), q.requests.begin(), q.requests.end());
  }
  finished_.retire(requests_, options_.base.keep_finished, std::move(named), now_);
}

bool Fleet::before(const Request& a, const Request& b) const {
  if (options_.policy == FleetPolicy::PRIORITY) {
    if (rank_key(a) != rank_key(b)) return rank_key(a) < rank_key(b);
    if (a.table_time != b.table_time) return a.table_time < b.table_time;
  }
  if (a.arrival != b.arrival) return a.arrival < b.arrival;
  return a.id < b.id;
}

uint32_t Fleet::submit(TermId task, double time, double deadline, int pinned) {
  now_ = std::max(now_, time);
  Request r;
  r.task = task;
  r.pinned = pinned;
  r.arrival = time;
  r.deadline = deadline;
  r.work = {task};
  const lang::TermStore& ts = *model_.terms;
  std::string detail = classify_request(r, model_, table_, options_.base.preempt_rank);
  if (pinned >= 0) detail += ", for " + roster_.robots[static_cast<std::size_t>(pinned)].text + " only";
  uint32_t id = requests_.add(std::move(r)).id;
  add_log(time, LogKind::ARRIVE, static_cast<int>(id), text(task) + " arrives" + detail);
  if (!is_task_term(ts, task)) {
    mark_impossible(id, time, text(task) + " is not a ground task (name args...)");
  } else {
    open_.push_back(id);
    dirty_ = true;
  }
  retire_finished();
  return id;
}

void Fleet::change_world(const WorldChange& change, double time, int robot) {
  now_ = std::max(now_, time);
  world_.change(change);
  std::string t = "world:";
  for (TermId a : change.del) t += " -" + text(a);
  for (TermId a : change.add) t += " +" + text(a);
  add_log(time, LogKind::CHANGE, -1, std::move(t), robot);
  dirty_ = true;
  retire_finished();
}

const Segment* Fleet::plan_of(uint32_t r) const {
  auto it = plans_.find(r);
  return it == plans_.end() ? nullptr : &it->second;
}

// The requests at the front of the robot's queue whose steps are all done.
void Fleet::finish_requests(std::size_t robot, double time) {
  RobotQueue& rq = queues_[robot];
  while (!rq.requests.empty()) {
    uint32_t r = rq.requests.front();
    auto it = plans_.find(r);
    if (it == plans_.end() || !all_steps_done(it->second)) break;
    Request& q = requests_[r];
    rq.requests.erase(rq.requests.begin());
    plans_.erase(it);
    planned_for_.erase(r);
    if (is_finished(q.status)) continue;
    q.status = RequestStatus::DONE;
    if (q.start < 0) q.start = time;
    q.finish = time;
    q.work.clear();
    q.robot = -1;
    open_.erase(std::find(open_.begin(), open_.end(), r));
    finished_now(r);
    if (rq.current == static_cast<int>(r)) rq.current = -1;
    dirty_ = true;  // the robot is free: the requests may be shared out better now
    add_log(time, LogKind::DONE, static_cast<int>(r), text(q.task) + " done, response " + fmt_time(q.finish - q.arrival), static_cast<int>(robot));
  }
}

std::optional<NextAction> Fleet::next_action(std::size_t robot, double time) {
  RobotQueue& rq = queues_.at(robot);
  if (rq.running) throw std::logic_error("next_action() while the robot runs an action");
  now_ = std::max(now_, time);
  if (options_.base.replan_every_action) dirty_ = true;
  const Robot& self = roster_.robots[robot];
  bool fresh = false;  // the plan was made in this call, from the world as it is
  for (int guard = 0; guard < 100000; ++guard) {
    finish_requests(robot, time);
    if (dirty_) {
      replan(time);
      dirty_ = false;
      fresh = true;
      finish_requests(robot, time);
      if (dirty_) continue;  // a request needed no action: its robot is free, share again
    }
    if (rq.requests.empty() || out_of_service_[robot]) {
      retire_finished();
      return std::nullopt;
    }
    uint32_t r = rq.requests.front();
    Segment& s = plans_.at(r);
    const search::PlanStep& step = s.plan.steps[s.executed];
    std::string why;
    std::optional<ActionEffects> fx =
        action_effects(model_, functions_, with_self(*model_.terms, world_.current().atoms(), &self), step.action, &why);
    if (!fx) {
      // Another robot took what this one needed, or the world changed: replan, never
      // dispatch blindly. A plan made just now from this same world that does not apply
      // is the request's own problem.
      if (fresh) {
        mark_impossible(r, time, "its planned action " + text(step.action) + " does not apply: " + why);
      } else {
        add_log(time, LogKind::NOTE, static_cast<int>(r), text(step.action) + " no longer applies (" + why + "): replanning", static_cast<int>(robot));
      }
      dirty_ = true;
      continue;
    }
    Request& q = requests_[r];
    if (q.start < 0) q.start = time;
    q.status = RequestStatus::RUNNING;
    if (std::find(q.robots.begin(), q.robots.end(), robot) == q.robots.end()) q.robots.push_back(static_cast<uint32_t>(robot));
    rq.current = static_cast<int>(r);
    world_.start(robot, *fx);
    rq.running = NextAction{step.action, step.cost, r};
    rq.running_start = time;
    add_log(time, LogKind::START, static_cast<int>(r), "start " + text(step.action) + " for " + text(q.task), static_cast<int>(robot));
    retire_finished();
    return rq.running;
  }
  throw std::logic_error("the fleet made no progress");
}

void Fleet::action_done(std::size_t robot, double time) {
  RobotQueue& rq = queues_.at(robot);
  if (!rq.running) throw std::logic_error("action_done() with no action running");
  now_ = std::max(now_, time);
  world_.finish(robot);
  uint32_t r = rq.running->request;
  Request& q = requests_[r];
  ++q.actions;
  add_log(time, LogKind::FINISH, static_cast<int>(r), "finish " + text(rq.running->action), static_cast<int>(robot));
  rq.running.reset();
  auto it = plans_.find(r);
  if (it != plans_.end() && is_finished(q.status)) {
    plans_.erase(it);  // cancelled while its action ran
    planned_for_.erase(r);
  } else if (it != plans_.end()) {
    ++it->second.executed;
    if (all_steps_done(it->second) && rq.current != static_cast<int>(r)) {
      // Preempted at its last step: it is done all the same.
      rq.requests.insert(rq.requests.begin(), r);
    }
  }
  // A request taken from this robot (preempted, cancelled) waited for this action to end;
  // one that planned for no robot may plan in the world this action leaves.
  if (rq.current != static_cast<int>(r) || waiting_without_robot()) dirty_ = true;
  finish_requests(robot, time);
  retire_finished();
}

void Fleet::action_failed(std::size_t robot, const WorldChange& change, double time, const std::string& why) {
  RobotQueue& rq = queues_.at(robot);
  if (!rq.running) throw std::logic_error("action_failed() with no action running");
  now_ = std::max(now_, time);
  world_.fail(robot, change);
  Request& q = requests_[rq.running->request];
  ++q.actions;
  ++q.failures;
  std::string t = text(rq.running->action) + " failed";
  if (!why.empty()) t += " (" + why + ")";
  for (TermId a : change.del) t += " -" + text(a);
  for (TermId a : change.add) t += " +" + text(a);
  add_log(time, LogKind::FAIL, static_cast<int>(q.id), std::move(t), static_cast<int>(robot));
  rq.running.reset();
  dirty_ = true;
  retire_finished();
}

void Fleet::mark_impossible(uint32_t r, double time, std::string reason) {
  Request& q = requests_[r];
  q.status = RequestStatus::IMPOSSIBLE;
  q.finish = time;
  q.reason = std::move(reason);
  q.work.clear();
  q.robot = -1;
  if (auto it = std::find(open_.begin(), open_.end(), r); it != open_.end()) open_.erase(it);
  finished_now(r);
  drop(r);
  add_log(time, LogKind::IMPOSSIBLE, static_cast<int>(r), text(q.task) + " impossible: " + q.reason);
}

void Fleet::drop(uint32_t r) {
  for (RobotQueue& rq : queues_) {
    rq.requests.erase(std::remove(rq.requests.begin(), rq.requests.end(), r), rq.requests.end());
    if (rq.current == static_cast<int>(r)) rq.current = -1;
  }
  if (!locked(r)) {
    plans_.erase(r);
    planned_for_.erase(r);
  }
}

void Fleet::set_in_service(std::size_t robot, bool in_service, double time) {
  if (in_service == !out_of_service_.at(robot)) return;
  now_ = std::max(now_, time);
  out_of_service_[robot] = in_service ? 0 : 1;
  const std::string& name = roster_.robots[robot].text;
  if (in_service) {
    add_log(time, LogKind::NOTE, -1, name + " back in service", static_cast<int>(robot));
  } else {
    RobotQueue& rq = queues_[robot];
    // Its current request goes back to the pool now, unless an action of it is running:
    // then at that action's end (the replan after it releases it).
    if (!(rq.running && rq.running->request == static_cast<uint32_t>(rq.current))) release_current(robot);
    add_log(time, LogKind::NOTE, -1, name + " out of service: the other robots share its requests", static_cast<int>(robot));
  }
  dirty_ = true;
}

bool Fleet::cancel(uint32_t r, double time) {
  if (r >= requests_.issued()) throw std::out_of_range("no request " + std::to_string(r));
  if (requests_.retired(r)) return false;
  Request& q = requests_[r];
  if (is_finished(q.status)) return false;
  now_ = std::max(now_, time);
  q.status = RequestStatus::CANCELLED;
  q.finish = time;
  q.work.clear();
  q.robot = -1;
  if (auto it = std::find(open_.begin(), open_.end(), r); it != open_.end()) open_.erase(it);
  finished_now(r);
  drop(r);
  dirty_ = true;
  add_log(time, LogKind::CANCEL, static_cast<int>(r), text(q.task) + " cancelled");
  retire_finished();
  return true;
}

// ---------------------------------------------------------------------------------
// What the fleet shows.

std::vector<Fleet::PlannedStep> Fleet::planned_steps() const {
  std::vector<PlannedStep> out;
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    const RobotQueue& rq = queues_[i];
    if (rq.running) out.push_back({rq.running->action, rq.running->cost, rq.running->request, static_cast<uint32_t>(i), true});
    for (uint32_t r : rq.requests) {
      if (is_finished(requests_[r].status)) continue;
      const Segment& s = plans_.at(r);
      uint32_t from = s.executed + (rq.running && rq.running->request == r ? 1u : 0u);
      for (uint32_t k = from; k < s.plan.steps.size(); ++k) out.push_back({s.plan.steps[k].action, s.plan.steps[k].cost, r, static_cast<uint32_t>(i), false});
    }
  }
  return out;
}

ExecSchedule Fleet::schedule() const {
  ExecSchedule out;
  out.policy = Policy::PRIORITY;
  out.retired = finished_.retired();
  for (const Request& q : requests_) {
    ScheduleEntry e = entry_of(q);
    e.robots = q.robots;
    e.robot = is_finished(q.status) ? -1 : q.robot;
    out.entries.push_back(std::move(e));
  }
  auto entry = [&out](uint32_t id) -> ScheduleEntry& {
    return *std::lower_bound(out.entries.begin(), out.entries.end(), id, [](const ScheduleEntry& e, uint32_t v) { return e.request < v; });
  };
  // Each robot's queue forecast from when its running action ends.
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    const RobotQueue& rq = queues_[i];
    double t = rq.running ? std::max(now_, rq.running_start + duration_of(rq.running->action, rq.running->cost)) : now_;
    for (uint32_t r : rq.requests) {
      ScheduleEntry& e = entry(r);
      if (is_finished(e.status)) continue;
      const Segment& s = plans_.at(r);
      uint32_t from = s.executed + (rq.running && rq.running->request == r ? 1u : 0u);
      e.projected = true;
      if (e.start < 0) e.start = t;
      for (uint32_t k = from; k < s.plan.steps.size(); ++k) t += duration_of(s.plan.steps[k].action, s.plan.steps[k].cost);
      e.finish = t;
    }
  }
  finish_schedule(out, finished_.retired_totals(), requests_.issued(), now_);
  return out;
}

}  // namespace chop::exec
