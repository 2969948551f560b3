// Source positions and diagnostics shared by every stage of chop.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace chop::diag {

// The text of one input file, kept alive as long as anything points into it.
class SourceFile {
public:
  SourceFile(std::string name, std::string text);
  // Text in a read-only mapping of `size` bytes at `data` (a mapped file), which the
  // SourceFile owns and unmaps: a large file is neither copied nor read twice.
  struct Mapping {
    const char* data;
    std::size_t size;
  };
  SourceFile(std::string name, Mapping mapping);
  ~SourceFile();
  SourceFile(const SourceFile&) = delete;
  SourceFile& operator=(const SourceFile&) = delete;

  const std::string& name() const { return name_; }
  std::string_view text() const { return view_; }

  // 1-based line and column of a byte offset (column counts bytes).
  struct LineCol {
    uint32_t line;
    uint32_t column;
  };
  LineCol line_col(uint32_t offset) const;

  // Says that the text in [begin, end) will not be read again soon (a reader streaming
  // through a large file). A mapped file gives back the memory of the pages wholly
  // inside; the text stays the same, and a later read brings them back from the file.
  void release(std::size_t begin, std::size_t end) const;

  // The text of a 1-based line, without its newline.
  std::string_view line_text(uint32_t line) const;

private:
  // Where lines begin is found on the first question: most files never need it.
  const std::vector<uint32_t>& line_starts() const;

  std::string name_;
  std::string text_;     // owned text, unless mapped
  Mapping mapping_{nullptr, 0};
  std::string_view view_;  // the text, owned or mapped
  mutable std::once_flag lines_once_;
  mutable std::vector<uint32_t> line_starts_;  // byte offset where each line begins
};

using SourceRef = std::shared_ptr<const SourceFile>;

// A point in a source file. `file` may be null for generated input.
struct SourcePos {
  SourceRef file;
  uint32_t offset = 0;

  bool known() const { return file != nullptr; }
  SourceFile::LineCol line_col() const;
  std::string to_string() const;  // "file:line:col" or "<input>"
};

enum class Severity { NOTE, WARNING, ERROR };

struct Diagnostic {
  Severity severity = Severity::ERROR;
  SourcePos pos;
  std::string message;
  std::vector<std::string> context;  // "in method 2 of task 'send_water'", innermost first
};

// Renders like a compiler: "file:line:col: error: message", the source line, a caret,
// then one line per context entry.
std::string render(const Diagnostic& d);

// What the library throws for bad input. The tool catches it and renders it.
class InputError : public std::runtime_error {
public:
  explicit InputError(Diagnostic d);
  const Diagnostic& diagnostic() const { return diagnostic_; }
  Diagnostic& diagnostic() { return diagnostic_; }

private:
  Diagnostic diagnostic_;
};

[[noreturn]] void fail(const SourcePos& pos, std::string message);

// Collects warnings and notes that do not stop processing.
class DiagnosticSink {
public:
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  void warn(const SourcePos& pos, std::string message, std::vector<std::string> context = {});
  void note(const SourcePos& pos, std::string message, std::vector<std::string> context = {});
  const std::vector<Diagnostic>& items() const { return items_; }
  std::size_t count(Severity s) const;
  void clear() { items_.clear(); }

private:
  std::vector<Diagnostic> items_;
};

}  // namespace chop::diag
