// The s-expression reader: positions, comments, case, numbers, symbols, dotted lists, nil.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "diag/diagnostic.h"
#include "sexpr/reader.h"

namespace chop::sexpr {
namespace {

std::string error_of(const std::string& text) {
  try {
    read_string("t.jshop", text);
  } catch (const diag::InputError& e) {
    return e.diagnostic().pos.to_string() + ": " + e.diagnostic().message;
  }
  return "";
}

std::string at(const NodeRef& n) { return n.pos().to_string(); }

TEST(Reader, PositionsCountLinesAndColumns) {
  Tree t = read_string("t.jshop", "(a\n  (b c)\n\t d)");
  auto forms = t.forms();
  ASSERT_EQ(forms.size(), 1u);
  NodeRef top = forms[0];
  EXPECT_EQ(at(top), "t.jshop:1:1");
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(at(top[0]), "t.jshop:1:2");
  EXPECT_EQ(at(top[1]), "t.jshop:2:3");
  EXPECT_EQ(at(top[1][1]), "t.jshop:2:6");
  EXPECT_EQ(at(top[2]), "t.jshop:3:3");
}

TEST(Reader, CommentsRunToEndOfLine) {
  Tree t = read_string("t.jshop", "; head\n(a ; (not a list\n b);tail\n; last line without newline");
  auto forms = t.forms();
  ASSERT_EQ(forms.size(), 1u);
  ASSERT_EQ(forms[0].size(), 2u);
  EXPECT_EQ(forms[0][1].text(), "b");
  EXPECT_EQ(at(forms[0][1]), "t.jshop:3:2");
}

TEST(Reader, CaseFoldingKeepsTheText) {
  Tree t = read_string("t.jshop", "(DefDomain MyComparator ?X)");
  NodeRef f = t.forms()[0];
  EXPECT_TRUE(f[0].is_symbol("defdomain"));
  EXPECT_EQ(f[1].text(), "MyComparator");
  EXPECT_EQ(f[1].folded(), "mycomparator");
  EXPECT_EQ(f[2].folded(), "?x");
  EXPECT_EQ(fold_case("AbC-!?"), "abc-!?");
}

TEST(Reader, Numbers) {
  Tree t = read_string("t.jshop", "(12 -3 +4 2.5 -0.25 1e3 -125e-1 2.5E+2 0)");
  NodeRef f = t.forms()[0];
  const double expected[] = {12, -3, 4, 2.5, -0.25, 1000, -12.5, 250, 0};
  ASSERT_EQ(f.size(), std::size(expected));
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_TRUE(f[i].is_number()) << f[i].text();
    EXPECT_DOUBLE_EQ(f[i].number(), expected[i]) << f[i].text();
  }
  EXPECT_EQ(f[6].describe(), "number -125e-1");
}

TEST(Reader, PlusAndMinusAloneAreSymbols) {
  Tree t = read_string("t.jshop", "(call + 1 2) (call - 3 -4) (<= a b) (- (x))");
  auto forms = t.forms();
  ASSERT_EQ(forms.size(), 4u);
  EXPECT_TRUE(forms[0][1].is_symbol("+"));
  EXPECT_TRUE(forms[1][1].is_symbol("-"));
  EXPECT_TRUE(forms[1][3].is_number());
  EXPECT_DOUBLE_EQ(forms[1][3].number(), -4);
  EXPECT_TRUE(forms[2][0].is_symbol("<="));
  EXPECT_TRUE(forms[3][0].is_symbol("-"));
  EXPECT_TRUE(forms[3][1].is_list());
}

TEST(Reader, BadNumbers) {
  const std::string msg = ": expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '";
  EXPECT_EQ(error_of("(12abc)"), "t.jshop:1:2" + msg + "12abc'");
  EXPECT_EQ(error_of("(a 1.)"), "t.jshop:1:4" + msg + "1.'");
  EXPECT_EQ(error_of("(a\n .5)"), "t.jshop:2:2" + msg + ".5'");
  EXPECT_EQ(error_of("(1e+)"), "t.jshop:1:2" + msg + "1e+'");
  EXPECT_EQ(error_of("(-2.5.1)"), "t.jshop:1:2" + msg + "-2.5.1'");
  EXPECT_EQ(error_of("(" + std::string(50, '7') + "x)"), "t.jshop:1:2" + msg + std::string(40, '7') + "...'");
}

TEST(Reader, DottedLists) {
  Tree t = read_string("t.jshop", "(a . b) (a b . (c d)) (x)");
  auto forms = t.forms();
  EXPECT_TRUE(forms[0].is_dotted());
  EXPECT_EQ(forms[0].size(), 2u);  // the tail is the last child
  EXPECT_TRUE(forms[1].is_dotted());
  EXPECT_EQ(forms[1].size(), 3u);
  EXPECT_TRUE(forms[1][2].is_list());
  EXPECT_FALSE(forms[2].is_dotted());
  EXPECT_EQ(error_of("(a . )"), "t.jshop:1:6: expected a term after '.', found ')'");
  EXPECT_EQ(error_of("( . a)"), "t.jshop:1:3: expected an element before '.' in a dotted list");
  EXPECT_EQ(error_of("(a . b c)"), "t.jshop:1:8: expected ')' after the tail of a dotted list, found 'c'");
  EXPECT_EQ(error_of("(a . b (c))"), "t.jshop:1:8: expected ')' after the tail of a dotted list, found '('");
  EXPECT_EQ(error_of("(a . b . c)"), "t.jshop:1:8: expected ')' after the tail of a dotted list, found '.'");
  EXPECT_EQ(error_of(". a"), "t.jshop:1:1: unexpected '.' outside a list");
  // A '.' inside a token is part of a symbol.
  Tree s = read_string("t.jshop", "(a.b ..)");
  EXPECT_EQ(s.forms()[0][0].text(), "a.b");
  EXPECT_EQ(s.forms()[0][1].text(), "..");
}

TEST(Reader, Nil) {
  Tree t = read_string("t.jshop", "(nil NIL () (a))");
  NodeRef f = t.forms()[0];
  EXPECT_TRUE(f[0].is_nil());
  EXPECT_TRUE(f[1].is_nil());
  EXPECT_TRUE(f[2].is_nil());
  EXPECT_TRUE(f[2].is_list());
  EXPECT_FALSE(f[3].is_nil());
  EXPECT_EQ(f[2].describe(), "'()'");
  EXPECT_EQ(f[3].describe(), "a list");
}

TEST(Reader, Unbalanced) {
  EXPECT_EQ(error_of("(a (b)\n"), "t.jshop:1:1: expected ')' to close this list, found end of file");
  EXPECT_EQ(error_of("(a (b"), "t.jshop:1:4: expected ')' to close this list, found end of file");
  EXPECT_EQ(error_of("(a))"), "t.jshop:1:4: unexpected ')' with no list open");
}

TEST(Reader, BadCharacters) {
  EXPECT_EQ(error_of("(a [b])"), "t.jshop:1:4: unexpected character '['");
  EXPECT_EQ(error_of("(say \"hi\")"), "t.jshop:1:6: unexpected character '\"' (JSHOP2 has no strings)");
  EXPECT_EQ(error_of("(ab\x01)"), "t.jshop:1:4: unexpected byte 0x01");
  EXPECT_EQ(error_of("(caf\xc3\xa9)"), "t.jshop:1:5: unexpected byte 0xC3");
}

TEST(Reader, Nesting) {
  std::string ok = std::string(kMaxNesting, '(') + std::string(kMaxNesting, ')');
  EXPECT_EQ(error_of(ok), "");
  std::string deep = std::string(kMaxNesting + 1, '(') + std::string(kMaxNesting + 1, ')');
  EXPECT_EQ(error_of(deep), "t.jshop:1:" + std::to_string(kMaxNesting + 1) + ": lists nested deeper than " + std::to_string(kMaxNesting) + " levels");
}

TEST(Reader, EmptyAndBlankInput) {
  EXPECT_TRUE(read_string("t.jshop", "").forms().empty());
  EXPECT_TRUE(read_string("t.jshop", " \n; only a comment\n").forms().empty());
}

TEST(Reader, CrLfLineEnds) {
  Tree t = read_string("t.jshop", "(a\r\n b)");
  EXPECT_EQ(at(t.forms()[0][1]), "t.jshop:2:2");
}

}  // namespace
// The cursor's fast path takes lists of plain symbols only, and leaves anything else
// where it is for read().
TEST(Cursor, SymbolLists) {
  auto file = std::make_shared<diag::SourceFile>("t", " (on a b)\n( Clear  x ) (p 1) (p . q) (p (q)) (p a;c\n) () (p a.b +c)");
  Cursor c(file);
  std::vector<Cursor::Token> out;
  bool upper = false;
  uint32_t open = 0;
  auto text_of = [&](const Cursor::Token& t) { return std::string(file->text().substr(t.offset, t.length)); };
  ASSERT_TRUE(c.read_symbol_list(out, upper, open));
  EXPECT_EQ(open, 1u);
  EXPECT_FALSE(upper);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(text_of(out[0]), "on");
  EXPECT_EQ(text_of(out[2]), "b");
  ASSERT_TRUE(c.read_symbol_list(out, upper, open));
  EXPECT_TRUE(upper);
  EXPECT_EQ(out.size(), 5u);
  EXPECT_EQ(text_of(out[4]), "x");
  for (const char* rest : {"(p 1)", "(p . q)", "(p (q))", "(p a;c\n)", "()"}) {
    uint32_t at = c.offset();
    EXPECT_FALSE(c.read_symbol_list(out, upper, open)) << rest;
    EXPECT_EQ(out.size(), 5u) << rest;
    EXPECT_EQ(c.offset(), open) << rest;  // at the datum, for read()
    EXPECT_EQ(file->text().substr(open, std::string(rest).size()), rest);
    EXPECT_GE(c.offset(), at);
    Tree t;
    c.read(t, 0);
  }
  ASSERT_TRUE(c.read_symbol_list(out, upper, open));
  EXPECT_EQ(text_of(out[6]), "a.b");
  EXPECT_EQ(text_of(out[7]), "+c");
  c.skip_blanks();
  EXPECT_TRUE(c.at_end());
}

}  // namespace chop::sexpr
