#include "exec/fleet.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;

const char* fleet_policy_name(FleetPolicy p) { return p == FleetPolicy::QUICKEST_FINISH ? "quickest-finish" : "priority"; }

// Where a robot will be, and when, after the work given to it so far in this replan. The
// world holds the robot's `(self R)`, as every state planned for it does.
struct Fleet::Projection {
  World world{{}};
  double free_at = 0.0;
  bool has_steps = false;    // work with steps is queued: the world will have moved
  int kept_rank = INT_MAX;   // rank of the current request it keeps (INT_MAX: none)
};

// A request planned for one robot from that robot's projection.
struct Fleet::Candidate {
  Segment segment;
  double duration = 0.0;
  std::vector<TermId> after;  // the projection's world once it is done
  bool whole = false;         // planned from its whole task, not from its remaining work
};

namespace {

bool is_task_term(const lang::TermStore& ts, TermId t) {
  return ts.kind(t) == lang::TermKind::CONS && ts.kind(ts.head(t)) == lang::TermKind::SYMBOL && ts.ground(t);
}

int rank_key(const Request& q) { return q.rank > 0 ? q.rank : INT_MAX; }

Segment segment_for(uint32_t request, search::Plan plan) {
  Segment s;
  s.requests = {request};
  s.roots = {plan.tree.roots};
  s.last_step = {static_cast<int>(plan.steps.size()) - 1};
  s.step_request.assign(plan.steps.size(), request);
  s.plan = std::move(plan);
  return s;
}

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
      queues_(roster_.robots.size()) {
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

uint32_t Fleet::submit(TermId task, double time, double deadline) {
  now_ = std::max(now_, time);
  Request r;
  r.task = task;
  r.arrival = time;
  r.deadline = deadline;
  r.work = {task};
  const lang::TermStore& ts = *model_.terms;
  std::string detail;
  if (table_ && is_task_term(ts, task)) {
    priority::TaskPriority p = table_->find(model_.name(ts.symbol_of(ts.head(task))));
    if (p.category) {
      r.category = p.category->name;
      r.rank = p.category->rank;
      r.table_time = p.entry->time;
      r.preempts = options_.base.preempt_rank > 0 && r.rank <= options_.base.preempt_rank;
      detail = " [" + r.category + ", rank " + std::to_string(r.rank) + ", time " + fmt_time(r.table_time) + "]";
    }
  }
  if (detail.empty()) detail = " [not in the priority table]";
  if (deadline >= 0) detail += ", deadline " + fmt_time(deadline);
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
    if (rq.requests.empty()) {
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
// Replanning: the open requests shared out among the robots.

void Fleet::replan(double time) {
  auto t0 = std::chrono::steady_clock::now();
  ++stats_.replans;
  if (memo_.runs.size() > kMemoRuns || memo_.states.size() > kMemoRuns || memo_.works.size() > kMemoRuns) memo_.clear();
  // Each request's remaining work, as its plan stands.
  for (uint32_t r : open_) {
    auto it = plans_.find(r);
    if (it != plans_.end()) requests_[r].work = remaining_work(it->second, 0, it->second.executed);
  }
  std::vector<Projection> lanes(queues_.size());
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    RobotQueue& rq = queues_[i];
    lanes[i].world = World(with_self(*model_.terms, world_.planning_view(i).atoms(), &roster_.robots[i]));
    lanes[i].free_at = time;
    if (rq.running) lanes[i].free_at = std::max(time, rq.running_start + duration_of(rq.running->action, rq.running->cost));
    rq.requests.clear();
  }
  std::vector<uint32_t> order = open_;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return before(requests_[a], requests_[b]); });
  if (options_.policy == FleetPolicy::PRIORITY) allocate_priority(std::move(order), lanes, time);
  else allocate_quickest_finish(std::move(order), lanes, time);
  if (options_.base.log || options_.base.on_log) {
    std::vector<uint32_t> shown = open_;
    std::stable_sort(shown.begin(), shown.end(), [&](uint32_t a, uint32_t b) { return before(requests_[a], requests_[b]); });
    add_log(time, LogKind::REPLAN, -1, replan_summary(shown));
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.replan_seconds += secs;
  stats_.max_replan_seconds = std::max(stats_.max_replan_seconds, secs);
}

std::optional<Fleet::Candidate> Fleet::plan_for(uint32_t r, std::size_t robot, const Projection& lane) {
  Request& q = requests_[r];
  const lang::TermStore& ts = *model_.terms;
  std::vector<TermId> work = q.work.empty() ? std::vector<TermId>{q.task} : q.work;
  bool partial = !(work.size() == 1 && work[0] == q.task);
  const bool was_partial = partial;
  // Remaining work planned for another robot names that robot ((pickup r2 cup)): another
  // robot carries on from the whole task.
  auto pf = planned_for_.find(r);
  if (partial && pf != planned_for_.end() && pf->second != robot &&
      std::any_of(work.begin(), work.end(), [&](TermId w) { return mentions_robot(ts, roster_, w); })) {
    work = {q.task};
    partial = false;
  }
  lang::TaskTree alone = list_tree(true), whole = list_tree(true);
  alone.children.push_back(work_tree(ts, work));
  whole.children.push_back(atom_tree(ts, q.task, false));
  uint32_t state = memo_.state_id(lane.world.atoms());
  uint32_t work_id = memo_.work_id(alone, partial ? &whole.children.front() : nullptr);
  const priority::TimerMemo::Run* run = memo_.find(state, work_id);
  if (run) {
    ++memo_.hits;
  } else {
    ++memo_.plans;
    priority::TimerMemo::Run fresh;
    auto attempt = [&](const lang::TaskTree& tasks) {
      ++stats_.planner_calls;
      search::SearchResult res;
      try {
        res = planner_.plan_part(lane.world.atoms(), tasks, options_.base.limits);
      } catch (const search::PlanningError& e) {
        planning_error_ = std::string("planning error: ") + e.what();
        return false;
      }
      stats_.nodes += res.stats.nodes;
      if (res.plans.empty()) {
        fresh.cut = res.status != search::SearchStatus::COMPLETE;
        return false;
      }
      fresh.ok = true;
      fresh.plan = std::move(res.plans.front());
      fresh.next = memo_.state_id(res.final_states.front());
      for (const auto& step : fresh.plan.steps) fresh.duration += duration_of(step.action, step.cost);
      return true;
    };
    if (!attempt(alone) && partial) fresh.fell_back = attempt(whole);
    run = &memo_.runs.emplace((static_cast<uint64_t>(state) << 24) | work_id, std::move(fresh)).first->second;
  }
  if (!run->ok) return std::nullopt;
  Candidate c;
  c.segment = segment_for(r, run->plan);
  c.duration = run->duration;
  c.after = memo_.states[run->next];
  c.whole = run->fell_back || (was_partial && !partial);
  return c;
}

// A request that plans for no robot may plan later when something queued or running
// changes the world; else it never will.
bool Fleet::could_change(const std::vector<Projection>& lanes) const {
  return std::any_of(lanes.begin(), lanes.end(), [](const Projection& l) { return l.has_steps; }) ||
         std::any_of(queues_.begin(), queues_.end(), [](const RobotQueue& q) { return q.running.has_value(); });
}

void Fleet::give(uint32_t r, std::size_t robot, Candidate c, Projection& lane) {
  Request& q = requests_[r];
  if (c.whole) q.work = {q.task};
  lane.world = World(std::move(c.after));
  lane.free_at += c.duration;
  if (!c.segment.plan.steps.empty()) lane.has_steps = true;
  plans_[r] = std::move(c.segment);
  planned_for_[r] = static_cast<uint32_t>(robot);
  q.robot = static_cast<int>(robot);
  queues_[robot].requests.push_back(r);
}

// Why no robot can do the request where it stands: the first robot's reason (they share
// the methods, so mostly the reason is the same for all), or the last planning error.
std::string Fleet::failure_reason(uint32_t r, const std::vector<Projection>& lanes) {
  const Request& q = requests_[r];
  std::string search_why = planning_error_.empty() ? "no decomposition exists from the current state" : planning_error_;
  std::string why = explain_failure(model_, functions_, lanes.front().world.atoms(), q.task, search_why);
  if (lanes.size() > 1) why += " (for each of the " + std::to_string(lanes.size()) + " robots)";
  return why;
}

std::optional<std::size_t> Fleet::soonest(uint32_t r, const std::vector<Projection>& lanes, std::vector<std::optional<Candidate>>& found) {
  found.assign(lanes.size(), std::nullopt);
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    found[i] = plan_for(r, i, lanes[i]);
    if (!found[i]) continue;
    if (!best || lanes[i].free_at + found[i]->duration < lanes[*best].free_at + found[*best]->duration - 1e-9) best = i;
  }
  return best;
}

// A robot running an action of its current request keeps that request's plan until its
// next boundary (replanning it now would lose the running step, should it fail); the
// projection runs the plan's remaining steps. False when a step does not apply there:
// the robot replans it at its boundary.
bool Fleet::keep_running_plan(std::size_t robot, Projection& lane) {
  RobotQueue& rq = queues_[robot];
  uint32_t r = static_cast<uint32_t>(rq.current);
  Segment& s = plans_.at(r);
  for (uint32_t k = s.executed + 1; k < s.plan.steps.size(); ++k) {
    const search::PlanStep& step = s.plan.steps[k];
    std::optional<ActionEffects> fx = action_effects(model_, functions_, lane.world.atoms(), step.action, nullptr);
    if (fx) lane.world.apply(fx->changes);
    lane.free_at += duration_of(step.action, step.cost);
  }
  if (s.plan.steps.size() > s.executed + 1) lane.has_steps = true;
  lane.kept_rank = rank_key(requests_[r]);
  rq.requests.push_back(r);
  requests_[r].robot = static_cast<int>(robot);
  return true;
}

// The robot's current request stays with it: its running plan, or its remaining work
// planned again from where the robot is.
void Fleet::keep_current(std::size_t robot, Projection& lane) {
  RobotQueue& rq = queues_[robot];
  uint32_t r = static_cast<uint32_t>(rq.current);
  if (rq.running && rq.running->request == r) {
    keep_running_plan(robot, lane);
    return;
  }
  std::optional<Candidate> c = plan_for(r, robot, lane);
  if (!c) {
    // Not for this robot any more (it failed, the world moved): back to the pool.
    rq.current = -1;
    requests_[r].robot = -1;
    return;
  }
  lane.kept_rank = rank_key(requests_[r]);
  give(r, robot, std::move(*c), lane);
}

void Fleet::preempt(std::size_t robot, uint32_t by, double time) {
  RobotQueue& rq = queues_[robot];
  Request& cur = requests_[static_cast<uint32_t>(rq.current)];
  ++cur.preemptions;
  cur.robot = -1;
  add_log(time, LogKind::PREEMPT, static_cast<int>(by), text(requests_[by].task) + " preempts " + text(cur.task) + " on " + roster_.robots[robot].text,
          static_cast<int>(robot));
  rq.current = -1;
}

void Fleet::allocate_priority(std::vector<uint32_t> order, std::vector<Projection>& lanes, double time) {
  std::vector<uint8_t> placed(requests_.issued(), 0);
  auto is_current = [&](uint32_t r) {
    return std::any_of(queues_.begin(), queues_.end(), [r](const RobotQueue& q) { return q.current == static_cast<int>(r); });
  };
  // 1. Current requests of a preempting category keep their robots.
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    int c = queues_[i].current;
    if (c >= 0 && requests_[static_cast<uint32_t>(c)].preempts) {
      keep_current(i, lanes[i]);
      if (queues_[i].current >= 0) placed[static_cast<uint32_t>(c)] = 1;
    }
  }
  // 2. Each other request of a preempting category to the robot that finishes it first;
  // a robot whose current request is of a lower category could drop it to take it.
  for (uint32_t r : order) {
    const Request& q = requests_[r];
    if (!q.preempts || placed[r] || is_current(r) || locked(r)) continue;
    std::vector<std::optional<Candidate>> found;
    std::optional<std::size_t> best = soonest(r, lanes, found);
    if (!best) {
      if (!could_change(lanes)) mark_impossible(r, time, failure_reason(r, lanes));
      continue;
    }
    int held = queues_[*best].current;
    if (held >= 0 && !requests_[static_cast<uint32_t>(held)].preempts && rank_key(requests_[static_cast<uint32_t>(held)]) > rank_key(q)) preempt(*best, r, time);
    give(r, *best, std::move(*found[*best]), lanes[*best]);
    placed[r] = 1;
  }
  // 3. The other current requests keep their robots.
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    int c = queues_[i].current;
    if (c < 0 || placed[static_cast<uint32_t>(c)]) continue;
    keep_current(i, lanes[i]);
    if (queues_[i].current >= 0) placed[static_cast<uint32_t>(c)] = 1;
  }
  // 4. The rest, in order, each to the robot that would finish it soonest.
  for (uint32_t r : order) {
    if (placed[r] || is_finished(requests_[r].status) || locked(r)) continue;
    std::vector<std::optional<Candidate>> found;
    std::optional<std::size_t> best = soonest(r, lanes, found);
    if (best) {
      give(r, *best, std::move(*found[*best]), lanes[*best]);
      placed[r] = 1;
      continue;
    }
    requests_[r].robot = -1;
    if (!could_change(lanes)) mark_impossible(r, time, failure_reason(r, lanes));
  }
}

void Fleet::allocate_quickest_finish(std::vector<uint32_t> order, std::vector<Projection>& lanes, double time) {
  // `order` is arrival order. Each robot first finishes what it is running, then serves
  // what it was given, in arrival order; a new request goes to the robot that would
  // finish it first after all that.
  for (std::size_t i = 0; i < queues_.size(); ++i)
    if (queues_[i].current >= 0) keep_current(i, lanes[i]);
  for (uint32_t r : order) {
    Request& q = requests_[r];
    bool kept = std::any_of(queues_.begin(), queues_.end(), [r](const RobotQueue& rq) { return rq.current == static_cast<int>(r); });
    if (kept || is_finished(q.status) || locked(r)) continue;
    if (q.robot >= 0) {
      std::size_t i = static_cast<std::size_t>(q.robot);
      if (std::optional<Candidate> c = plan_for(r, i, lanes[i])) {
        give(r, i, std::move(*c), lanes[i]);
        continue;
      }
      q.robot = -1;  // its robot can no longer do it: it is given out again
    }
    std::vector<std::optional<Candidate>> found;
    std::optional<std::size_t> best = soonest(r, lanes, found);
    if (best) {
      give(r, *best, std::move(*found[*best]), lanes[*best]);
      continue;
    }
    if (!could_change(lanes)) mark_impossible(r, time, failure_reason(r, lanes));
  }
}

std::string Fleet::replan_summary(const std::vector<uint32_t>& order) const {
  std::string t = std::string("replan (") + fleet_policy_name(options_.policy) + "):";
  if (order.empty()) return t + " nothing to do";
  const char* sep = " ";
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    const RobotQueue& rq = queues_[i];
    if (rq.requests.empty()) continue;
    t += sep;
    sep = "; ";
    t += roster_.robots[i].text + ":";
    const char* inner = " ";
    for (uint32_t r : rq.requests) {
      const Segment& s = plans_.at(r);
      std::size_t steps = s.plan.steps.size() - s.executed;
      t += inner + text(requests_[r].task) + " " + std::to_string(steps) + (steps == 1 ? " action" : " actions");
      inner = ", ";
    }
  }
  for (uint32_t r : order) {
    const Request& q = requests_[r];
    if (q.status == RequestStatus::IMPOSSIBLE || q.robot >= 0) continue;
    t += sep;
    sep = "; ";
    t += text(q.task) + (locked(r) ? " waits for its running action" : " waits (plans for no robot after the others)");
  }
  return t;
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
