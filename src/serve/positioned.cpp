#include "serve/positioned.h"

#include <algorithm>

namespace chop::serve {

Diagnostic diagnostic_at(const std::string& file, const std::string& text, std::size_t offset, const std::string& message,
                         const std::string& severity) {
  offset = std::min(offset, text.size());
  std::size_t line_start = text.rfind('\n', offset == 0 ? std::string::npos : offset - 1);
  line_start = (line_start == std::string::npos || offset == 0) ? 0 : line_start + 1;
  if (offset > 0 && text[offset - 1] == '\n') line_start = offset;
  std::size_t line_end = text.find('\n', line_start);
  if (line_end == std::string::npos) line_end = text.size();
  Diagnostic d;
  d.severity = severity;
  d.file = file;
  d.line = static_cast<uint32_t>(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(line_start), '\n'));
  d.column = static_cast<uint32_t>(offset - line_start + 1);
  d.message = message;
  // Long lines (a 1 MiB body on one line) are shown around the column only.
  std::size_t from = line_start, caret = offset - line_start;
  if (caret > 60) {
    from = offset - 40;
    caret = 40;
  }
  std::string source = text.substr(from, std::min<std::size_t>(line_end - from, 120));
  for (char& c : source)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  d.rendered = file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + severity + ": " + message + "\n  " + source + "\n  " +
               std::string(caret, ' ') + "^\n";
  return d;
}

void throw_at(const std::string& file, const std::string& text, std::size_t offset, const std::string& message) {
  throw Error(diagnostic_at(file, text, offset, message));
}

Diagnostic call_error(const std::string& message) {
  Diagnostic d;
  d.severity = "error";
  d.file = "request";
  d.message = message;
  d.rendered = "error: " + message + "\n";
  return d;
}

}  // namespace chop::serve
