// The fleet's allocation (exec/fleet.h says the policy): at each replan every open request
// is planned for the robots that can do it, from where each robot will be, and given to
// the robot that finishes it soonest, in priority order; emergencies may take a robot
// from a lower-category request. The dispatch, the bookkeeping and the schedule are in
// fleet.cpp; the concurrency rule in shared_world.cpp.
#include <algorithm>
#include <chrono>
#include <climits>

#include "exec/fleet.h"
#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;

// Where a robot will be, and when, after the work given to it so far in this replan. The
// world holds the robot's `(self R)`, as every state planned for it does.
struct Fleet::Projection {
  World world{{}};
  double free_at = 0.0;
  bool has_steps = false;    // work with steps is queued: the world will have moved
  mutable int64_t state = -1;  // the memo's id of `world`, once asked (-1: not yet)
  int kept_rank = INT_MAX;   // rank of the current request it keeps (INT_MAX: none)
  bool out = false;          // out of service: given nothing
};

// A request planned for one robot from that robot's projection.
struct Fleet::Candidate {
  Segment segment;
  double duration = 0.0;
  std::vector<TermId> after;  // the projection's world once it is done
  bool whole = false;         // planned from its whole task, not from its remaining work
};

namespace {

Segment segment_for(uint32_t request, search::Plan plan) {
  Segment s;
  s.requests = {request};
  s.roots = {plan.tree.roots};
  s.last_step = {static_cast<int>(plan.steps.size()) - 1};
  s.step_request.assign(plan.steps.size(), request);
  s.plan = std::move(plan);
  return s;
}

}  // namespace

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
    lanes[i].out = out_of_service_[i] != 0;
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
  if (lane.state < 0) lane.state = memo_.state_id(lane.world.atoms());
  const auto state = static_cast<uint32_t>(lane.state);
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
// changes the world, or when a robot out of service comes back; else it never will.
bool Fleet::could_change(const std::vector<Projection>& lanes) const {
  return std::any_of(lanes.begin(), lanes.end(), [](const Projection& l) { return l.has_steps || l.out; }) ||
         std::any_of(queues_.begin(), queues_.end(), [](const RobotQueue& q) { return q.running.has_value(); });
}

void Fleet::give(uint32_t r, std::size_t robot, Candidate c, Projection& lane) {
  Request& q = requests_[r];
  if (c.whole) q.work = {q.task};
  lane.world = World(std::move(c.after));
  lane.state = -1;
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
  const int pinned = requests_[r].pinned;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    if ((pinned >= 0 && static_cast<int>(i) != pinned) || lanes[i].out) continue;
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
  lane.state = -1;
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
  if (lane.out) {
    release_current(robot);
    return;
  }
  std::optional<Candidate> c = plan_for(r, robot, lane);
  if (!c) {
    // Not for this robot any more (it failed, the world moved): back to the pool.
    release_current(robot);
    return;
  }
  lane.kept_rank = rank_key(requests_[r]);
  give(r, robot, std::move(*c), lane);
}

void Fleet::release_current(std::size_t robot) {
  RobotQueue& rq = queues_[robot];
  if (rq.current >= 0) requests_[static_cast<uint32_t>(rq.current)].robot = -1;
  rq.current = -1;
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
    if (q.robot >= 0 && lanes[static_cast<std::size_t>(q.robot)].out) q.robot = -1;  // given out again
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
  for (std::size_t i = 0; i < queues_.size(); ++i)
    if (out_of_service_[i]) t += "; " + roster_.robots[i].text + " out of service";
  return t;
}

}  // namespace chop::exec
