// chop::Error values for input the server reads itself (request bodies, journal lines),
// rendered the way chop's own diagnostics are: `file:line:col: error: message`, then
// the source line and a caret under the column.
#pragma once

#include <string>

#include "chop/chop.h"

namespace chop::serve {

// A Diagnostic at a byte offset of `text` (the line and column are counted from it).
Diagnostic diagnostic_at(const std::string& file, const std::string& text, std::size_t offset, const std::string& message,
                         const std::string& severity = "error");
// A Diagnostic without a position, for what is wrong with a call as a whole ("error: ...").
Diagnostic call_error(const std::string& message);
[[noreturn]] void throw_at(const std::string& file, const std::string& text, std::size_t offset, const std::string& message);

}  // namespace chop::serve
