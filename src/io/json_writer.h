// The plans as one JSON document (docs/json-format.md, docs/plan.schema.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/plan_report.h"

namespace chop::io {

inline constexpr int kJsonFormatVersion = 1;

nlohmann::ordered_json plan_json(const PlanReport& report);
// One element of the document's "plans": number, part, cost, counts, steps and the
// decomposition tree. The executive's current plan (GET /plan of chop serve) uses it too.
nlohmann::ordered_json plan_object_json(const lang::Model& model, const search::Plan& plan, std::size_t number);
// plan_json() dumped with two-space indentation and a final newline.
std::string json_text(const PlanReport& report);

}  // namespace chop::io
