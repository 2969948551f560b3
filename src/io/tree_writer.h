// The decomposition of each plan as an indented tree for the terminal:
// requested task -> method and branch -> subtasks -> numbered actions with their costs.
#pragma once

#include <string>

#include "io/plan_report.h"

namespace chop::io {

std::string tree_text(const PlanReport& report);

}  // namespace chop::io
