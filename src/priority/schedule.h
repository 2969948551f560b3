// A schedule: when each requested task starts and finishes, and how long its
// requester waited. The priority, display and executive stages all share it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lang/terms.h"

namespace chop::priority {

struct ScheduledTask {
  uint32_t request_index = 0;  // position in the problem's request (0-based)
  lang::TermId task = 0;       // the requested task, e.g. (send_water person1)
  std::string category;        // "emergency", ...; empty when the table does not list it
  int rank = 0;                // category rank, 1 highest; 0 when unlisted
  double duration = 0.0;       // execution time (from the table, or the task's action costs)
  double start = 0.0;
  double finish = 0.0;
  double waiting = 0.0;        // from the request (time 0) until the task is done
  uint32_t first_step = 0;     // the task's actions in the plan: [first_step, first_step + step_count)
  uint32_t step_count = 0;
  uint32_t position = 0;        // 1-based place in execution order
  std::string label;            // the task as plans print it, "(send_water person1)"
  std::vector<uint32_t> steps;  // every action of the task, in plan order (interleaved plans)
};

struct CategoryTotal {
  std::string category;
  int rank = 0;
  std::size_t tasks = 0;
  double waiting = 0.0;
};

struct Schedule {
  std::string order;                // "priority", "request", "jshop2", ...
  std::vector<ScheduledTask> tasks; // in execution order
  std::vector<CategoryTotal> totals;
  double total_waiting = 0.0;
  double makespan = 0.0;
  bool planned = true;              // false: this order has no plan (times are the table's)
};

}  // namespace chop::priority
