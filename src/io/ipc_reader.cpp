#include "io/ipc_reader.h"

#include <cctype>
#include <charconv>
#include <string>
#include <vector>

namespace chop::io {

namespace {

struct Token {
  std::string_view text;
  uint32_t offset;
};

std::vector<Token> tokens_of(std::string_view text, uint32_t begin, uint32_t end) {
  std::vector<Token> out;
  uint32_t i = begin;
  while (i < end) {
    while (i < end && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    uint32_t start = i;
    while (i < end && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > start) out.push_back(Token{text.substr(start, i - start), start});
  }
  return out;
}

std::string folded(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

class IpcReader {
public:
  explicit IpcReader(const diag::SourceRef& file) : file_(file), text_(file->text()) {}

  search::IpcPlan read() {
    search::IpcPlan plan;
    uint32_t i = 0;
    bool started = false, in_decompositions = false, ended = false;
    plan.end_pos = diag::SourcePos{file_, static_cast<uint32_t>(text_.size())};
    while (i < text_.size()) {
      uint32_t end = i;
      while (end < text_.size() && text_[end] != '\n') ++end;
      auto tokens = tokens_of(text_, i, end);
      const uint32_t line_start = i;
      i = end + 1;
      if (tokens.empty()) continue;
      if (!started) {
        if (tokens[0].text == "==>") {
          if (tokens.size() > 1) bad(tokens[1], "nothing after '==>' on its line");
          started = true;
        }
        continue;
      }
      if (ended) bad(tokens[0], "end of the plan after '<=='");
      if (tokens[0].text == "<==") {
        plan.end_pos = pos(tokens[0]);
        ended = true;
        continue;
      }
      if (folded(tokens[0].text) == "root") {
        if (in_decompositions) bad(tokens[0], "one 'root' line");
        in_decompositions = true;
        plan.root_pos = pos(tokens[0]);
        for (std::size_t k = 1; k < tokens.size(); ++k) plan.roots.push_back(number(tokens[k], "a task id"));
        continue;
      }
      search::IpcLine line;
      line.pos = diag::SourcePos{file_, tokens[0].offset};
      (void)line_start;
      line.id = number(tokens[0], "a task id (a number), 'root' or '<=='");
      if (tokens.size() < 2) bad_at(end, "a task name after the id");
      std::size_t arrow = tokens.size();
      for (std::size_t k = 1; k < tokens.size(); ++k)
        if (tokens[k].text == "->") arrow = k;
      if (!in_decompositions) {
        if (arrow != tokens.size()) bad(tokens[arrow], "an argument of the action ('->' only after the 'root' line)");
        line.words = words(tokens, 1, tokens.size());
        plan.actions.push_back(std::move(line));
        continue;
      }
      if (arrow == tokens.size()) bad_at(end, "'-> method subtask-ids' after the task");
      if (arrow == 1) bad(tokens[1], "a task name");
      if (arrow + 1 >= tokens.size()) bad_at(end, "a method name after '->'");
      line.primitive = false;
      line.words = words(tokens, 1, arrow);
      line.method = words(tokens, arrow + 1, arrow + 2).front();
      for (std::size_t k = arrow + 2; k < tokens.size(); ++k) line.children.push_back(number(tokens[k], "a subtask id"));
      plan.decompositions.push_back(std::move(line));
    }
    if (!started) bad_at(static_cast<uint32_t>(text_.size()), "a line '==>' where the plan begins");
    if (!in_decompositions) bad_at(static_cast<uint32_t>(text_.size()), "a 'root' line after the actions");
    return plan;
  }

private:
  diag::SourcePos pos(const Token& t) const { return diag::SourcePos{file_, t.offset}; }
  [[noreturn]] void bad(const Token& t, const std::string& what) { diag::fail(pos(t), "expected " + what + ", found '" + std::string(t.text) + "'"); }
  [[noreturn]] void bad_at(uint32_t offset, const std::string& what) {
    diag::fail(diag::SourcePos{file_, offset}, "expected " + what + ", found " + (offset >= text_.size() ? "end of file" : "end of line"));
  }
  uint32_t number(const Token& t, const char* what) {
    uint32_t v = 0;
    auto [p, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || p != t.text.data() + t.text.size()) bad(t, what);
    return v;
  }
  // Names are kept as written: the check compares them with the domain's spellings.
  std::vector<search::IpcWord> words(const std::vector<Token>& tokens, std::size_t first, std::size_t last) const {
    std::vector<search::IpcWord> out;
    for (std::size_t k = first; k < last; ++k) out.push_back(search::IpcWord{std::string(tokens[k].text), pos(tokens[k])});
    return out;
  }

  diag::SourceRef file_;
  std::string_view text_;
};

}  // namespace

bool is_ipc_plan(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t end = text.find('\n', i);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(i, end - i);
    std::size_t b = line.find_first_not_of(" \t\r");
    if (b != std::string_view::npos && line.substr(b, 3) == "==>") return true;
    i = end + 1;
  }
  return false;
}

search::IpcPlan read_ipc_plan(const diag::SourceRef& file) { return IpcReader(file).read(); }

}  // namespace chop::io
