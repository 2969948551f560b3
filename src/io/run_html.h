// The HTML page of `chop run`: for each policy, a time axis with every request's
// arrival, the actions done for it (failed ones marked), its finish, and the
// preemptions and replans of the executive; then the schedule table. With a yardstick,
// the clairvoyant schedule comes last as one more row set, after a table of each
// policy's response against it, so a reader sees where each policy lost time. With
// several robots, each policy's axis has one lane per robot above the requests' rows
// (every action in its robot's lane, coloured by its request's category), the schedule
// says which robots served each request, and with `bound` a table compares each policy
// with the fleet's lower bound.
#pragma once

#include <string>
#include <vector>

#include "exec/clairvoyant.h"
#include "exec/fleet_bound.h"
#include "exec/simulation.h"

namespace chop::io {

std::string run_html(const lang::TermStore& terms, const std::string& title, const std::vector<exec::SimResult>& runs,
                     const exec::Clairvoyant* yardstick = nullptr, const exec::FleetBound* bound = nullptr);

}  // namespace chop::io
