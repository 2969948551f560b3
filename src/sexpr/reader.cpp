#include "sexpr/reader.h"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace chop::sexpr {

using diag::fail;
using diag::SourcePos;

std::string fold_case(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

NodeKind NodeRef::kind() const { return tree_->nodes_[index_].kind; }

bool NodeRef::is_nil() const {
  if (is_list()) return size() == 0;
  return is_symbol("nil");
}

bool NodeRef::is_symbol(std::string_view lower) const {
  if (!is_symbol()) return false;
  std::string_view t = text();
  if (t.size() != lower.size()) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(t[i])) != lower[i]) return false;
  return true;
}

std::string_view NodeRef::text() const {
  const Node& n = tree_->nodes_[index_];
  if (n.kind == NodeKind::LIST || n.kind == NodeKind::DOTTED_LIST) return "(";
  return std::string_view(tree_->file_->text()).substr(n.offset, n.extent);
}

std::string NodeRef::folded() const { return fold_case(text()); }

double NodeRef::number() const {
  std::string s(text());
  return std::strtod(s.c_str(), nullptr);
}

SourcePos NodeRef::pos() const { return SourcePos{tree_->file_, tree_->nodes_[index_].offset}; }

uint32_t NodeRef::next_sibling() const {
  const Node& n = tree_->nodes_[index_];
  return (n.kind == NodeKind::LIST || n.kind == NodeKind::DOTTED_LIST) ? n.extent : index_ + 1;
}

std::size_t NodeRef::size() const {
  if (!is_list()) return 0;
  std::size_t count = 0;
  uint32_t end = tree_->nodes_[index_].extent;
  for (uint32_t i = index_ + 1; i < end; i = NodeRef(tree_, i).next_sibling()) ++count;
  return count;
}

NodeRef NodeRef::operator[](std::size_t k) const {
  uint32_t i = index_ + 1;
  while (k-- > 0) i = NodeRef(tree_, i).next_sibling();
  return NodeRef(tree_, i);
}

std::vector<NodeRef> NodeRef::children() const {
  std::vector<NodeRef> out;
  if (!is_list()) return out;
  uint32_t end = tree_->nodes_[index_].extent;
  for (uint32_t i = index_ + 1; i < end; i = NodeRef(tree_, i).next_sibling()) out.emplace_back(tree_, i);
  return out;
}

std::string NodeRef::describe() const {
  switch (kind()) {
    case NodeKind::SYMBOL: return "symbol '" + std::string(text()) + "'";
    case NodeKind::NUMBER: return "number " + std::string(text());
    case NodeKind::LIST:
    case NodeKind::DOTTED_LIST: return size() == 0 ? "'()'" : "a list";
  }
  return "?";
}

std::vector<NodeRef> Tree::forms() const { return NodeRef(this, 0).children(); }

namespace {

bool is_delimiter(char c) { return c == '(' || c == ')' || c == ';' || std::isspace(static_cast<unsigned char>(c)); }

bool is_symbol_char(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  switch (c) {
    case '-': case '_': case '?': case '!': case ':': case '<': case '>': case '=':
    case '*': case '/': case '+': case '^': case '.': case '&': case '$': case '%': case '~':
      return true;
    default:
      return false;
  }
}

// sign? digits ('.' digits)? ([eE] sign? digits)?
bool is_number_token(std::string_view t) {
  std::size_t i = 0;
  auto digits = [&] {
    std::size_t start = i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
    return i > start;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  if (!digits()) return false;
  if (i < t.size() && t[i] == '.') {
    ++i;
    if (!digits()) return false;
  }
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (!digits()) return false;
  }
  return i == t.size();
}

bool looks_numeric(std::string_view t) {
  if (t.empty()) return false;
  std::size_t i = (t[0] == '+' || t[0] == '-') ? 1 : 0;
  return i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || (t[i] == '.' && i + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[i + 1]))));
}

std::string describe_char(unsigned char c) {
  if (c >= 0x21 && c < 0x7f) return std::string("character '") + static_cast<char>(c) + "'";
  char buf[16];
  std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
  return buf;
}

}  // namespace

class Reader {
public:
  explicit Reader(diag::SourceRef file) : file_(std::move(file)), text_(file_->text()) {}

  Tree run() {
    if (text_.size() >= 0xFFFFFFF0u) fail(SourcePos{file_, 0}, "input larger than 4 GiB");
    Tree tree;
    tree.file_ = file_;
    tree.nodes_.reserve(text_.size() / 4 + 16);
    tree.nodes_.push_back({0, 0, NodeKind::LIST});
    struct Open {
      uint32_t node;
      uint32_t dot_child;  // number of children when '.' was seen, or UINT32_MAX
      uint32_t children;
    };
    std::vector<Open> open;
    open.push_back({0, UINT32_MAX, 0});
    std::size_t i = 0;
    const std::size_t n = text_.size();
    auto pos = [&](std::size_t off) { return SourcePos{file_, static_cast<uint32_t>(off)}; };
    auto check_after_tail = [&](std::size_t off, const char* what) {
      Open& o = open.back();
      if (o.dot_child != UINT32_MAX && o.children == o.dot_child + 1)
        fail(pos(off), std::string("expected ')' after the tail of a dotted list, found ") + what);
    };
    while (i < n) {
      char c = text_[i];
      if (c == ';') {
        while (i < n && text_[i] != '\n') ++i;
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (c == '(') {
        check_after_tail(i, "'('");
        if (open.size() > kMaxNesting) fail(pos(i), "lists nested deeper than " + std::to_string(kMaxNesting) + " levels");
        open.back().children++;
        open.push_back({static_cast<uint32_t>(tree.nodes_.size()), UINT32_MAX, 0});
        tree.nodes_.push_back({static_cast<uint32_t>(i), 0, NodeKind::LIST});
        ++i;
        continue;
      }
      if (c == ')') {
        if (open.size() == 1) fail(pos(i), "unexpected ')' with no list open");
        Open o = open.back();
        if (o.dot_child != UINT32_MAX && o.children == o.dot_child)
          fail(pos(i), "expected a term after '.', found ')'");
        Node& node = tree.nodes_[o.node];
        node.extent = static_cast<uint32_t>(tree.nodes_.size());
        if (o.dot_child != UINT32_MAX) node.kind = NodeKind::DOTTED_LIST;
        open.pop_back();
        ++i;
        continue;
      }
      // An atom: read to the next delimiter.
      std::size_t start = i;
      while (i < n && !is_delimiter(text_[i])) ++i;
      std::string_view tok = text_.substr(start, i - start);
      if (tok == ".") {
        Open& o = open.back();
        if (open.size() == 1) fail(pos(start), "unexpected '.' outside a list");
        if (o.children == 0) fail(pos(start), "expected an element before '.' in a dotted list");
        if (o.dot_child != UINT32_MAX) fail(pos(start), "expected ')' after the tail of a dotted list, found '.'");
        o.dot_child = o.children;
        continue;
      }
      check_after_tail(start, ("'" + std::string(tok.substr(0, 40)) + "'").c_str());
      NodeKind kind;
      if (looks_numeric(tok)) {
        if (!is_number_token(tok))
          fail(pos(start), "expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '" + std::string(tok.substr(0, 40)) + (tok.size() > 40 ? "...'" : "'"));
        kind = NodeKind::NUMBER;
      } else {
        for (std::size_t k = 0; k < tok.size(); ++k)
          if (!is_symbol_char(tok[k]))
            fail(pos(start + k), "unexpected " + describe_char(static_cast<unsigned char>(tok[k])) + (tok[k] == '"' ? " (JSHOP2 has no strings)" : ""));
        kind = NodeKind::SYMBOL;
      }
      open.back().children++;
      tree.nodes_.push_back({static_cast<uint32_t>(start), static_cast<uint32_t>(tok.size()), kind});
    }
    if (open.size() > 1) {
      const Node& unclosed = tree.nodes_[open.back().node];
      fail(pos(unclosed.offset), "expected ')' to close this list, found end of file");
    }
    tree.nodes_[0].extent = static_cast<uint32_t>(tree.nodes_.size());
    return tree;
  }

private:
  diag::SourceRef file_;
  std::string_view text_;
};

void expected(const NodeRef& at, const std::string& what) { fail(at.pos(), "expected " + what + ", found " + at.describe()); }

void missing(const NodeRef& list, const std::string& what) { fail(list.pos(), "expected " + what + " before ')' closing this list"); }

bool is_name(const NodeRef& n) {
  if (!n.is_symbol()) return false;
  std::string_view t = n.text();
  return !t.empty() && t[0] != '?' && t[0] != ':';
}

Tree read(diag::SourceRef file) { return Reader(std::move(file)).run(); }

Tree read_string(std::string name, std::string text) {
  return read(std::make_shared<diag::SourceFile>(std::move(name), std::move(text)));
}

Tree read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(SourcePos{}, "cannot open '" + path + "'");
  // Read straight into the string the source file keeps: a 50 MB problem is not copied.
  std::string text;
  auto size = in.tellg();
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(text.data(), size);
    if (!in) fail(SourcePos{}, "cannot read '" + path + "'");
  }
  return read_string(path, std::move(text));
}

}  // namespace chop::sexpr
