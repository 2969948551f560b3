// The decomposition trees as a Graphviz graph in the look of JSHOP2's GUI: compound
// tasks purple, actions yellow and numbered in execution order, the method and branch
// under each compound task. Each plan hangs from a grey "Plan k" node; with several
// plans each one is a cluster of its own.
#pragma once

#include <string>

#include "io/plan_report.h"

namespace chop::io {

std::string dot_text(const PlanReport& report);

}  // namespace chop::io
