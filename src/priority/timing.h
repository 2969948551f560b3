// Schedules of the requested tasks: for the priority plan, the request order and the
// plan plain JSHOP2 semantics produce; and a text table with the three side by side.
#pragma once

#include <string>
#include <vector>

#include "priority/ordering.h"
#include "priority/schedule.h"
#include "search/plan.h"

namespace chop::priority {

enum class DurationSource {
  TABLE,  // each task's execution time from the priority table
  COST,   // the sum of the costs of the task's own actions
};

// The tasks done one after another in `order`; `plan` (may be null when the order has no
// plan; durations then come from the table) is the plan of that ordered task list.
Schedule sequential_schedule(std::string name, const std::vector<RequestedTask>& tasks, const std::vector<uint32_t>& order,
                             const search::Plan* plan, DurationSource durations);

// The schedule of the plan of the original problem (JSHOP2 semantics). Tasks finish in the
// order their last actions come. With COST, time runs along the plan's actions and a task
// finishes when its last action ends; with TABLE, the tasks take their table times one after
// another in that finishing order.
Schedule interleaved_schedule(std::string name, const std::vector<RequestedTask>& tasks, const search::Plan& plan, DurationSource durations);

// A text table: one row per requested task (request order) with each schedule's position,
// start, finish and waiting time side by side, then the totals per category.
std::string schedule_table(const std::vector<RequestedTask>& tasks, const std::vector<Schedule>& schedules, DurationSource durations);

}  // namespace chop::priority
