// Session::plan_by_priority: the priority layer of `chop plan --priorities` for the library.
#include "api/session_impl.h"
#include "lang/printer.h"
#include "priority/priority_run.h"

namespace chop {

namespace {

ScheduledTask to_public(const priority::ScheduledTask& t) {
  ScheduledTask out;
  out.request = t.request_index;
  out.task = t.label;
  out.category = t.category;
  out.rank = t.rank;
  out.position = t.position;
  out.duration = t.duration;
  out.start = t.start;
  out.finish = t.finish;
  out.waiting = t.waiting;
  if (!t.steps.empty()) {
    out.steps = t.steps;
  } else {
    for (uint32_t i = 0; i < t.step_count; ++i) out.steps.push_back(t.first_step + i);
  }
  return out;
}

TaskSchedule to_public(const priority::Schedule& s) {
  TaskSchedule out;
  out.order = s.order;
  out.planned = s.planned;
  for (const auto& t : s.tasks) out.tasks.push_back(to_public(t));
  for (const auto& c : s.totals) out.totals.push_back({c.category, c.rank, c.tasks, c.waiting});
  out.total_waiting = s.total_waiting;
  out.makespan = s.makespan;
  return out;
}

priority::PriorityTable read_table(const PriorityOptions& o) {
  try {
    if (!o.table_file.empty()) return priority::read_priorities_file(o.table_file);
    return priority::read_priorities_text(o.table_name, o.table_text);
  } catch (const diag::InputError& e) {
    api::rethrow_input(e);
  }
}

}  // namespace

PriorityResult Session::plan_by_priority(const PriorityOptions& options, std::size_t problem) {
  if (problem >= impl_->model.problems.size()) api::throw_plain("no problem loaded with index " + std::to_string(problem));
  api::require_checked(*impl_, options.plan.compat);
  priority::PriorityTable table = read_table(options);
  priority::RunOptions ro;
  ro.limits = api::search_limits(options.plan);
  ro.durations = options.cost_durations ? priority::DurationSource::COST : priority::DurationSource::TABLE;
  ro.optimal = options.order == PriorityOptions::Order::OPTIMAL;
  ro.compare = options.compare;
  ro.max_orders = options.max_orders;
  search::Planner planner(impl_->model, impl_->functions);
  priority::Run run;
  try {
    run = priority::run_by_priority(planner, impl_->model, impl_->model.problems[problem], table, ro);
  } catch (const search::PlanningError& e) {
    api::rethrow_planning(e);
  }
  PriorityResult out;
  out.result = api::to_public(impl_->model, run.result);
  for (std::size_t i = 0; i < run.first_schedule.size(); ++i) {
    std::size_t end = i + 1 < run.first_schedule.size() ? run.first_schedule[i + 1] : run.schedules.size();
    std::vector<TaskSchedule> of_plan;
    for (std::size_t k = run.first_schedule[i]; k < end; ++k) of_plan.push_back(to_public(run.schedules[k]));
    out.schedules.push_back(std::move(of_plan));
  }
  out.schedule_text = std::move(run.schedule_text);
  for (const auto& r : run.remarks) {
    if (r.kind == priority::Remark::Kind::DIAGNOSTIC) out.warnings.push_back(api::to_public(r.diagnostic));
    else if (r.kind == priority::Remark::Kind::NOTE) out.notes.push_back(r.text);
    else out.failures.push_back(r.text);
  }
  return out;
}

}  // namespace chop
