// The plans as one JSON document (docs/json-format.md, docs/plan.schema.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/plan_report.h"

namespace chop::io {

inline constexpr int kJsonFormatVersion = 1;

nlohmann::ordered_json plan_json(const PlanReport& report);
// plan_json() dumped with two-space indentation and a final newline.
std::string json_text(const PlanReport& report);

}  // namespace chop::io
