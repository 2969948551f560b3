// The HTML page of `chop run`: for each policy, a time axis with every request's
// arrival, the actions done for it (failed ones marked), its finish, and the
// preemptions and replans of the executive; then the schedule table.
#pragma once

#include <string>
#include <vector>

#include "exec/simulation.h"

namespace chop::io {

std::string run_html(const lang::TermStore& terms, const std::string& title, const std::vector<exec::SimResult>& runs);

}  // namespace chop::io
