// Reads a plan in the HTN competition's format (io/ipc_writer.h) for
// search::check_decomposition. Text before the `==>` line is ignored, as the
// competition's verifier ignores a planner's other output.
#pragma once

#include <string_view>

#include "diag/diagnostic.h"
#include "search/decomposition_check.h"

namespace chop::io {

// Whether the text holds a plan in this format (a line that is `==>`).
bool is_ipc_plan(std::string_view text);

// Throws diag::InputError at the first malformed line. Names are kept as written;
// search::check_decomposition resolves them against the model.
search::IpcPlan read_ipc_plan(const diag::SourceRef& file);

}  // namespace chop::io
