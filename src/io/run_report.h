// The text and JSON reports of `chop run`: the event log of the first policy, each
// policy's schedule, the policies compared under the same events, and the clairvoyant
// yardstick under them with each one's ratio to it ("the price of not knowing the
// future"), per category and in total; each request's deadline as met or missed.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "exec/clairvoyant.h"
#include "exec/fleet_bound.h"
#include "exec/simulation.h"

namespace chop::io {

// With `yardstick`, the reports end with it (text) or hold it under "clairvoyant" (JSON).
// With several robots (the runs' `robots`), every log line and action names its robot,
// every schedule row the robots that worked on it, and with `bound` the reports end with
// each run against the fleet's lower bound (JSON: "bound").
std::string run_text(const lang::TermStore& terms, const std::string& events_name, const std::vector<exec::SimResult>& runs,
                     const exec::Clairvoyant* yardstick = nullptr, const exec::FleetBound* bound = nullptr);
std::string run_json_text(const lang::TermStore& terms, const std::string& events_name, const std::vector<exec::SimResult>& runs,
                          const exec::Clairvoyant* yardstick = nullptr, const exec::FleetBound* bound = nullptr);

// One policy's schedule as a JSON object, as run_json_text() writes it. `robots`: the
// names of the run's robots (empty with one implicit robot: no robot fields).
nlohmann::json schedule_json(const lang::TermStore& terms, const exec::ExecSchedule& schedule, uint64_t replans,
                             const std::vector<std::string>& robots = {});

// "-" (no deadline), "by 20: met, 3 early", "by 20: met", "by 20: missed by 2", "by 20: open"...
std::string deadline_note(const exec::ScheduleEntry& entry);

// A table of total response per category and in total for each run, the clairvoyant's
// row under them, then each run's ratio to it.
std::string yardstick_text(const std::vector<exec::SimResult>& runs, const exec::Clairvoyant& yardstick);

// The same as JSON: {"method", "exact", "figures": [...], "ratios": [{"policy", "total", "categories"}...]}.
nlohmann::json yardstick_json(const std::vector<exec::SimResult>& runs, const exec::Clairvoyant& yardstick);

// Each run's response per category and in total against the fleet's lower bound, and the
// ratio to it; as text and as JSON {"method", "figures", "sum_shortest", "srpt", "ratios"}.
std::string bound_text(const std::vector<exec::SimResult>& runs, const exec::FleetBound& bound);
nlohmann::json bound_json(const std::vector<exec::SimResult>& runs, const exec::FleetBound& bound);

// "r1, r2" for a request's robots; "-" for none.
std::string robots_text(const std::vector<uint32_t>& robots, const std::vector<std::string>& names);

}  // namespace chop::io
