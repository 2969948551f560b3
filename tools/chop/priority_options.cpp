#include "priority_options.h"

#include <cstdio>

#include "commands.h"
#include "exit_codes.h"
#include "priority/optimal_order.h"
#include "priority/ordering.h"
#include "priority/table.h"
#include "priority/timing.h"

namespace chop::tool {

void add_priority_options(CLI::App& app, PriorityOptions& o) {
  auto* file = app.add_option("--priorities", o.file,
                              "Priority table '(defpriorities name (:category c rank (task time)...)...)': plan the requested tasks one "
                              "after another by category rank, then shorter execution time, each task's steps together");
  app.add_flag("--schedule", o.schedule,
               "After the plan, print each requested task's start, finish and waiting time in priority order, request order and "
               "plain JSHOP2 order")
      ->needs(file);
  app.add_option("--durations", o.durations, "Task durations for the schedule: 'table' (execution times) or 'cost' (the task's action costs)")
      ->check(CLI::IsMember({"table", "cost"}))
      ->default_str("table")
      ->needs(file);
  app.add_option("--order", o.order,
                 "priority: inside each category, shorter table time first; optimal: the order that minimises the category's total "
                 "waiting, each task timed by its own action costs from the state it starts in (adds SPT and optimal columns to "
                 "--schedule)")
      ->check(CLI::IsMember({"priority", "optimal"}))
      ->default_str("priority")
      ->needs(file);
  app.add_option("--max-orders", o.max_orders, "Orders of the requested tasks to try before giving up when the priority order has no plan")
      ->default_str("1000")
      ->needs(file);
}

bool run_priorities(const PriorityOptions& o, const lang::Model& model, search::Planner& planner, const search::SearchLimits& limits,
                    PriorityRun& run, int& exit_code) {
  priority::PriorityTable table;
  diag::DiagnosticSink sink;
  try {
    table = priority::read_priorities_file(o.file);
  } catch (const diag::InputError& e) {
    sink.add(e.diagnostic());
    print_diagnostics(sink);
    exit_code = INPUT_ERROR;
    return false;
  }
  priority::check_priorities(table, model, sink);
  const auto durations = o.durations == "cost" ? priority::DurationSource::COST : priority::DurationSource::TABLE;
  const lang::Problem& problem = model.problems.front();
  priority::OrderLimits order_limits;
  order_limits.max_orders = o.max_orders;
  order_limits.search = limits;
  search::SearchLimits one = limits;
  one.max_plans = 1;
  for (uint32_t p = 0; p < problem.parts.size(); ++p) {
    const lang::ProblemPart& part = problem.parts[p];
    auto tasks = priority::requested_tasks(model, part, table, sink);
    print_diagnostics(sink);
    sink.clear();
    priority::PriorityPlan pp = priority::plan_by_priority(planner, model, part, tasks, order_limits);
    run.result.stats.nodes += pp.stats.nodes;
    run.result.stats.backtracks += pp.stats.backtracks;
    run.result.stats.satisfier_checks += pp.stats.satisfier_checks;
    run.result.stats.max_depth = std::max(run.result.stats.max_depth, pp.stats.max_depth);
    run.result.stats.seconds += pp.stats.seconds;
    for (const auto& m : pp.moves) std::fprintf(stderr, "chop: note: %s\n", m.message.c_str());
    if (pp.status != priority::OrderStatus::FOUND) {
      std::fprintf(stderr, "chop: %s\n", pp.message.c_str());
      if (pp.status == priority::OrderStatus::SEARCH_LIMIT) run.result.status = pp.search_status;
      if (pp.status == priority::OrderStatus::ORDER_LIMIT) run.result.status = search::SearchStatus::NODE_LIMIT;
      if (pp.status != priority::OrderStatus::NO_ORDER) break;
      continue;
    }
    pp.plan.part = p;
    std::vector<priority::Schedule> schedules;
    schedules.push_back(priority::sequential_schedule("priority", tasks, pp.order, &pp.plan, durations));
    if (o.order == "optimal") {
      priority::OrderOptions oo;
      oo.task_search = one;
      priority::OptimalOrder best = priority::optimal_order(planner, part, tasks, oo);
      search::SearchResult r;
      if (best.best.feasible) r = planner.plan_part(part.atoms, priority::ordered_task_list(tasks, best.best.order), one, p);
      if (r.plans.empty()) {
        std::fprintf(stderr, "chop: note: no optimal order found (%s); keeping the priority order\n", best.best.message.c_str());
      } else {
        std::string w;
        for (double x : best.best.group_waiting) w += (w.empty() ? "" : ", ") + lang::format_number(x);
        std::fprintf(stderr, "chop: note: optimal order by %s, %s: waiting per category %s, total %s (%llu orders expanded, %llu tasks timed)\n",
                     best.method.c_str(), best.proven_optimal ? "proven optimal" : "not proven optimal", w.c_str(),
                     lang::format_number(best.best.total_waiting).c_str(), static_cast<unsigned long long>(best.stats.nodes),
                     static_cast<unsigned long long>(best.stats.task_plans));
        pp.plan = std::move(r.plans.front());
        pp.plan.part = p;
        auto spt = priority::spt_order(planner, part, tasks, one);
        search::SearchResult sr = planner.plan_part(part.atoms, priority::ordered_task_list(tasks, spt.order), one, p);
        schedules.insert(schedules.begin(), priority::sequential_schedule("optimal", tasks, best.best.order, &pp.plan, durations));
        schedules.push_back(priority::sequential_schedule("spt", tasks, spt.order, sr.plans.empty() ? nullptr : &sr.plans.front(), durations));
      }
    }
    if (o.schedule) {
      auto request = priority::request_order(tasks);
      search::SearchResult r = planner.plan_part(part.atoms, priority::ordered_task_list(tasks, request), one, p);
      schedules.push_back(priority::sequential_schedule("request", tasks, request, r.plans.empty() ? nullptr : &r.plans.front(), durations));
      search::SearchResult j = planner.plan_part(part.atoms, part.tasks, one, p);
      if (j.plans.empty()) {
        auto s = priority::sequential_schedule("jshop2", tasks, request, nullptr, durations);
        schedules.push_back(std::move(s));
      } else {
        schedules.push_back(priority::interleaved_schedule("jshop2", tasks, j.plans.front(), durations));
      }
      if (problem.parts.size() > 1) run.schedule_text += "\nPart " + std::to_string(p + 1) + "\n";
      run.schedule_text += "\n" + priority::schedule_table(tasks, schedules, durations);
    }
    for (auto& s : schedules) run.schedules.push_back(std::move(s));
    run.result.plans.push_back(std::move(pp.plan));
  }
  return true;
}

}  // namespace chop::tool
