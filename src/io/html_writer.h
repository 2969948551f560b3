// The plans as one self-contained HTML page (inline CSS and script, nothing fetched):
// a collapsible decomposition tree, the numbered plan, a Gantt chart of the schedule
// when there is one, and a plan selector when there are several plans. The page
// carries the JSON document of json_writer.h and draws everything from it.
#pragma once

#include <string>

#include "io/plan_report.h"

namespace chop::io {

std::string html_page(const PlanReport& report);

}  // namespace chop::io
