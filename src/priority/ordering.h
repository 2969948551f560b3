// The ordering policy: the requested tasks ordered by category rank, then shorter
// execution time, ties in request order; `:immediate` above every category; unlisted
// tasks last. Then the search for the first order, in priority order, that has a plan.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "priority/table.h"
#include "search/planner.h"

namespace chop::priority {

// One member of the problem's top-level task list: a task atom or a sub-list.
struct RequestedTask {
  uint32_t request_index = 0;         // position in the request (0-based)
  const lang::TaskTree* tree = nullptr;  // the member as written (points into the problem)
  lang::TermId task = 0;              // atom: (name args...); sub-list: 0
  std::string label;                  // "(send_water person1)", as plans print it
  bool immediate = false;             // written (:immediate ...)
  bool listed = false;                // the table lists it (a sub-list: any of its tasks)
  std::string category;               // empty when unlisted
  int rank = 0;                       // 0 when unlisted
  double time = 0.0;                  // table time (a sub-list: the sum of its listed tasks)
  uint32_t atoms = 0;                 // task atoms inside: the plan tree roots it owns
  double due = std::numeric_limits<double>::infinity();  // deadline from the order's time 0 (optimal_order)
  // optimal_order: a hard limit on when it finishes (from the order's time 0); orders
  // that finish it later are not considered. With `keep_reference_finish`, the limit is
  // when it finishes in OrderOptions::reference (the executive's table order).
  double latest = std::numeric_limits<double>::infinity();
  bool keep_reference_finish = false;
  // optimal_order: planned instead from a state where `tree` has no plan (the executive:
  // a preempted request's whole task, when what is left of it no longer fits). May be null.
  const lang::TaskTree* fallback = nullptr;
};

// The requested tasks of one problem part with their table entries. Warns (at the task)
// about each task the table does not list.
std::vector<RequestedTask> requested_tasks(const lang::Model& model, const lang::ProblemPart& part, const PriorityTable& table,
                                           diag::DiagnosticSink& sink);

// Indices into `tasks` in priority order.
std::vector<uint32_t> priority_order(const std::vector<RequestedTask>& tasks);
// Indices into `tasks` in request order.
std::vector<uint32_t> request_order(const std::vector<RequestedTask>& tasks);

// An ordered task list holding the requested tasks in `order`, immediate marks dropped.
lang::TaskTree ordered_task_list(const std::vector<RequestedTask>& tasks, const std::vector<uint32_t>& order);

struct OrderLimits {
  std::size_t max_orders = 1000;  // full orders planned before giving up
  search::SearchLimits search;    // for each plan; max_plans is forced to 1
};

enum class OrderStatus {
  FOUND,         // `order` has a plan
  NO_ORDER,      // every order was ruled out
  ORDER_LIMIT,   // max_orders orders were planned without a plan
  SEARCH_LIMIT,  // a plan search hit a time, node or depth limit, so nothing is known
};

struct Move {
  uint32_t task = 0;   // index into the requested tasks
  uint32_t after = 0;  // the task it now follows although it ranks below it
  std::string message; // "moved (x) after (y): (x) has no plan from the state (y) leaves"
};

struct PriorityPlan {
  OrderStatus status = OrderStatus::FOUND;
  std::vector<uint32_t> preferred;  // the priority order
  std::vector<uint32_t> order;      // the order planned (FOUND only)
  search::Plan plan;                // FOUND only
  std::vector<Move> moves;          // how `order` departs from `preferred`
  std::size_t orders_tried = 0;
  search::SearchStats stats;        // summed over every search
  search::SearchStatus search_status = search::SearchStatus::COMPLETE;  // SEARCH_LIMIT: which one
  std::string message;              // why no order was found
};

// Plans the requested tasks one after another in priority order; if that order has no
// plan, tries the following orders (lexicographic over permutations of the priority order),
// skipping every order that starts with a prefix known to have no plan.
PriorityPlan plan_by_priority(search::Planner& planner, const lang::Model& model, const lang::ProblemPart& part,
                              const std::vector<RequestedTask>& tasks, const OrderLimits& limits);

// The plan steps of each requested task, indexed like `tasks`, in plan order. `roots_order`
// is the order in which the plan's task list holds the tasks (request order for the
// original problem, the planned order for a priority plan).
std::vector<std::vector<uint32_t>> task_steps(const search::Plan& plan, const std::vector<RequestedTask>& tasks,
                                              const std::vector<uint32_t>& roots_order);

}  // namespace chop::priority
