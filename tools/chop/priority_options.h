// chop plan --priorities FILE [--schedule] [--durations table|cost] [--max-orders N]:
// plan the requested tasks one after another in priority order.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "lang/model.h"
#include "priority/schedule.h"
#include "search/planner.h"

namespace chop::tool {

struct PriorityOptions {
  std::string file;                // the priority table; empty: plain JSHOP2 planning
  bool schedule = false;           // print the schedule table after the plan
  std::string durations = "table"; // table or cost
  std::size_t max_orders = 1000;
  std::string order = "priority";  // priority, or optimal: least waiting inside each category

  bool active() const { return !file.empty(); }
};

void add_priority_options(CLI::App& app, PriorityOptions& options);

struct PriorityRun {
  search::SearchResult result;              // one plan per problem part, as plain planning returns them
  std::vector<priority::Schedule> schedules; // per part: priority, request, jshop2 (with --schedule; else priority only)
  std::string schedule_text;                // the table to print after the plan (with --schedule)
};

// Reads the table, plans by priority and builds the schedules; prints notes and warnings
// to stderr. Returns false with `exit_code` set when the tool must stop.
bool run_priorities(const PriorityOptions& options, const lang::Model& model, search::Planner& planner, const search::SearchLimits& limits,
                    PriorityRun& run, int& exit_code);

}  // namespace chop::tool
