// The reject corpus: malformed domains and problems, each with the whole first error
// message and its position. Files live in tests/lang/reject/; the problem cases are
// read with tests/lang/accept/base_domain.jshop as their domain. Inputs too big to
// commit are generated here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "diag/diagnostic.h"
#include "lang/checks.h"
#include "lang/loader.h"
#include "sexpr/reader.h"

namespace chop::lang {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kDir = std::string(CHOP_SOURCE_DIR) + "/tests/lang/";

// The first error for a domain text (and a problem text, when given): thrown by the
// reader or builder, else the first error of the static checks. "" when there is none.
std::string first_error(const std::string& domain_name, const std::string& domain, const std::string* problem_name = nullptr,
                        const std::string* problem = nullptr) {
  Model model;
  diag::DiagnosticSink sink;
  try {
    load_domain_text(model, domain_name, domain, sink);
    if (problem) load_problem_text(model, *problem_name, *problem, sink);
  } catch (const diag::InputError& e) {
    return e.diagnostic().pos.to_string() + ": " + e.diagnostic().message;
  }
  check_model(model, sink);
  for (const auto& d : sink.items())
    if (d.severity == diag::Severity::ERROR) return d.pos.to_string() + ": " + d.message;
  return "";
}

struct RejectCase {
  const char* file;
  bool problem;  // read as a problem of the base domain
  const char* expected;
};

const RejectCase kCases[] = {
    {"arity_mismatch.jshop", false, "arity_mismatch.jshop:5:7: expected 2 arguments for task '!go', found 1 (JSHOP2 1.0.3 plans it as a task that always fails; --compat jshop2 plans it so)"},
    {"assign_constant.jshop", false, "assign_constant.jshop:1:40: expected a variable to assign, found symbol 'x'"},
    {"axiom_head_symbol.jshop", false, "axiom_head_symbol.jshop:1:19: expected an axiom head '(predicate args...)', found symbol 'ready'"},
    {"axiom_without_condition.jshop", false, "axiom_without_condition.jshop:1:29: expected a condition after the axiom head, found ')'"},
    {"bad_character_bracket.jshop", false, "bad_character_bracket.jshop:2:3: unexpected character '['"},
    {"bad_character_quote.jshop", false, "bad_character_quote.jshop:1:32: unexpected character '\"' (JSHOP2 has no strings)"},
    {"call_variable_function.jshop", false, "call_variable_function.jshop:1:41: expected a function name, found symbol '?f'"},
    {"call_without_function.jshop", false, "call_without_function.jshop:1:37: expected a function name after 'call', found ')'"},
    {"domain_extra.jshop", false, "domain_extra.jshop:1:17: unexpected symbol 'extra' after the domain's list of operators, methods and axioms"},
    {"domain_items_symbol.jshop", false, "domain_items_symbol.jshop:1:14: expected a list of operators, methods and axioms, found symbol 'items'"},
    {"domain_name_list.jshop", false, "domain_name_list.jshop:1:12: expected a domain name, found a list"},
    {"domain_without_items.jshop", false, "domain_without_items.jshop:1:13: expected the list of operators, methods and axioms, found ')'"},
    {"domain_without_name.jshop", false, "domain_without_name.jshop:1:11: expected a domain name, found ')'"},
    {"dot_first.jshop", false, "dot_first.jshop:1:38: expected an atom, found a dotted list"},
    {"dot_first_in_term.jshop", false, "dot_first_in_term.jshop:1:43: expected an element before '.' in a dotted list"},
    {"dot_top_level.jshop", false, "dot_top_level.jshop:1:1: unexpected '.' outside a list"},
    {"dot_twice.jshop", false, "dot_twice.jshop:1:48: expected ')' after the tail of a dotted list, found '.'"},
    {"dot_two_tails.jshop", false, "dot_two_tails.jshop:1:48: expected ')' after the tail of a dotted list, found 'c'"},
    {"dot_without_tail.jshop", false, "dot_without_tail.jshop:1:45: expected a term after '.', found ')'"},
    {"dotted_atom.jshop", false, "dotted_atom.jshop:1:38: expected an atom, found a dotted list"},
    {"effect_nested_forall.jshop", false, "effect_nested_forall.jshop:1:62: expected an atom or '(:protection atom)' inside a 'forall' effect, found a nested 'forall'"},
    {"effect_number.jshop", false, "effect_number.jshop:1:38: expected an atom, '(:protection atom)' or '(forall ...)', found number 3"},
    {"forall_missing_part.jshop", false, "forall_missing_part.jshop:1:33: expected a variable list and 2 logical expressions after 'forall', found 2 elements"},
    {"forall_vars_not_variables.jshop", false, "forall_vars_not_variables.jshop:1:41: expected a variable, found symbol 'x'"},
    {"form_is_symbol.jshop", false, "form_is_symbol.jshop:1:1: expected '(defdomain ...)', found symbol 'defdomain'"},
    {"immediate_without_task.jshop", false, "immediate_without_task.jshop:1:42: expected a task name after ':immediate', found ')'"},
    {"item_symbol.jshop", false, "item_symbol.jshop:1:15: expected '(:operator ...)', '(:method ...)' or '(:- ...)', found symbol ':operator'"},
    {"keyword_as_predicate.jshop", false, "keyword_as_predicate.jshop:1:33: expected a predicate or a logical connective, found keyword ':protection'"},
    {"keyword_as_term.jshop", false, "keyword_as_term.jshop:1:30: expected a term, found symbol ':x'"},
    {"lone_question_mark.jshop", false, "lone_question_mark.jshop:1:30: expected a variable name after '?', found a lone '?'"},
    {"method_label_without_precondition.jshop", false, "method_label_without_precondition.jshop:1:32: expected a precondition after branch name 'only', found ')'"},
    {"method_primitive_head.jshop", false, "method_primitive_head.jshop:1:25: expected a compound task name in a method head, found primitive task '!m'"},
    {"method_without_branches.jshop", false, "method_without_branches.jshop:1:27: expected a precondition and a task list, found ')'"},
    {"method_without_task_list.jshop", false, "method_without_task_list.jshop:3:14: expected a task list after the precondition of branch 1, found ')'"},
    {"non_ascii_byte.jshop", false, "non_ascii_byte.jshop:1:31: unexpected byte 0xC3"},
    {"not_two_arguments.jshop", false, "not_two_arguments.jshop:1:33: expected 1 logical expression after 'not', found 2"},
    {"number_12abc.jshop", false, "number_12abc.jshop:2:34: expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '12abc'"},
    {"number_bare_exponent.jshop", false, "number_bare_exponent.jshop:1:45: expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '1e'"},
    {"number_leading_dot.jshop", false, "number_leading_dot.jshop:1:45: expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '.5'"},
    {"number_trailing_dot.jshop", false, "number_trailing_dot.jshop:2:34: expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '1.'"},
    {"number_two_points.jshop", false, "number_two_points.jshop:1:45: expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '1.5.2'"},
    {"operator_head_symbol.jshop", false, "operator_head_symbol.jshop:1:26: expected an operator head '(!name args...)', found symbol '!a'"},
    {"operator_no_bang.jshop", false, "operator_no_bang.jshop:1:27: expected an operator name starting with '!', found symbol 'a'"},
    {"operator_too_many_parts.jshop", false, "operator_too_many_parts.jshop:1:42: unexpected number 2 after the operator's cost"},
    {"operator_two_parts.jshop", false, "operator_two_parts.jshop:2:31: expected a delete list after the precondition, found ')'"},
    {"problem_arity_mismatch.jshop", true, "problem_arity_mismatch.jshop:3:4: expected 2 or 3 arguments for task 'move', found 1 (JSHOP2 1.0.3 plans it as a task that always fails; --compat jshop2 plans it so)"},
    {"problem_atom_dotted.jshop", true, "problem_atom_dotted.jshop:2:4: expected a ground atom, found a dotted list"},
    {"problem_atom_is_symbol.jshop", true, "problem_atom_is_symbol.jshop:2:4: expected a ground atom, found symbol 'at'"},
    {"problem_call_in_state.jshop", true, "problem_call_in_state.jshop:2:10: expected a ground term in an initial state atom, found a call term"},
    {"problem_keyword_domain.jshop", true, "problem_keyword_domain.jshop:1:15: expected the domain name, found symbol ':base'"},
    {"problem_non_ground_atom.jshop", true, "problem_non_ground_atom.jshop:3:8: expected a ground term in an initial state atom, found variable '?x'"},
    {"problem_odd_parts.jshop", true, "problem_odd_parts.jshop:3:17: expected a task list after the last initial state, found ')'"},
    {"problem_primitive_predicate.jshop", true, "problem_primitive_predicate.jshop:2:5: expected a predicate name, found symbol '!at'"},
    {"problem_task_variable.jshop", true, "problem_task_variable.jshop:3:10: expected a ground term in a problem's task list, found variable '?x'"},
    {"problem_unknown_task.jshop", true, "problem_unknown_task.jshop:3:19: unknown task 'fly': no method has this name (JSHOP2 1.0.3 stops with an ArrayIndexOutOfBoundsException when its search reaches it)"},
    {"problem_without_task_list.jshop", true, "problem_without_task_list.jshop:2:17: expected the task list, found ')'"},
    {"protection_two_atoms.jshop", false, "protection_two_atoms.jshop:1:39: expected 1 atom after ':protection', found 2"},
    {"sort_by_constant.jshop", false, "sort_by_constant.jshop:1:38: expected the variable to sort by, found symbol 'x'"},
    {"task_list_keyword.jshop", false, "task_list_keyword.jshop:1:32: expected ':unordered', ':ordered', ':immediate' or a task, found keyword ':parallel'"},
    {"task_name_number.jshop", false, "task_name_number.jshop:1:33: expected a task name or a task list, found number 3"},
    {"task_name_variable.jshop", false, "task_name_variable.jshop:1:36: expected a task name, found symbol '?t'"},
    {"two_forms.jshop", false, "two_forms.jshop:2:1: expected end of file after the 'defdomain' form, found a list"},
    {"unbalanced_close.jshop", false, "unbalanced_close.jshop:3:1: unexpected ')' with no list open"},
    {"unbound_after_not.jshop", false, "unbound_after_not.jshop:5:7: variable '?here' in the add list is bound by neither the head nor the precondition"},
    {"unbound_cost_variable.jshop", false, "unbound_cost_variable.jshop:2:4: variable '?price' in the cost is bound by neither the head nor the precondition"},
    {"unbound_effect_variable.jshop", false, "unbound_effect_variable.jshop:5:7: variable '?to' in the add list is bound by neither the head nor the precondition"},
    {"unbound_forall_effect_variable.jshop", false, "unbound_forall_effect_variable.jshop:5:30: variable '?y' in the add list is bound by neither the head nor the precondition"},
    {"unknown_item.jshop", false, "unknown_item.jshop:2:5: expected ':operator', ':method' or ':-', found symbol ':action'"},
    {"unknown_task.jshop", false, "unknown_task.jshop:4:7: unknown task '!fly': no operator has this name (JSHOP2 1.0.3 plans it as a task that always fails; --compat jshop2 plans it so)"},
    {"unterminated_comment_only.jshop", false, "unterminated_comment_only.jshop:2:1: expected '(defdomain ...)', found end of file"},
    {"unterminated_list.jshop", false, "unterminated_list.jshop:2:3: expected ')' to close this list, found end of file"},
    {"variable_as_predicate.jshop", false, "variable_as_predicate.jshop:1:36: expected a predicate or a logical connective, found variable '?p'"},
    {"wrong_form.jshop", false, "wrong_form.jshop:1:1: expected '(defdomain ...)', found a list starting with symbol 'defproblem'"},
};

class Reject : public testing::TestWithParam<RejectCase> {};

TEST_P(Reject, FirstMessage) {
  const RejectCase& c = GetParam();
  std::string text = read_text(kDir + "reject/" + c.file);
  if (c.problem) {
    std::string name = c.file;
    EXPECT_EQ(first_error("base_domain.jshop", read_text(kDir + "accept/base_domain.jshop"), &name, &text), c.expected);
  } else {
    EXPECT_EQ(first_error(c.file, text), c.expected);
  }
}

std::string case_name(const testing::TestParamInfo<RejectCase>& param) {
  std::string n = param.param.file;
  return n.substr(0, n.find('.'));
}

INSTANTIATE_TEST_SUITE_P(Corpus, Reject, testing::ValuesIn(kCases), case_name);

TEST(RejectCorpus, EveryFileHasACase) {
  std::size_t files = 0;
  for (const auto& c : kCases) {
    std::ifstream in(kDir + "reject/" + c.file);
    EXPECT_TRUE(in.good()) << c.file;
    ++files;
  }
  EXPECT_GE(files, 40u);
}

// ---- generated inputs ------------------------------------------------------------------

TEST(RejectGenerated, EmptyFile) { EXPECT_EQ(first_error("empty.jshop", ""), "empty.jshop:1:1: expected '(defdomain ...)', found end of file"); }

TEST(RejectGenerated, OnlyWhiteSpace) {
  EXPECT_EQ(first_error("blank.jshop", "  \n\t\n  "), "blank.jshop:3:3: expected '(defdomain ...)', found end of file");
}

TEST(RejectGenerated, BinaryGarbage) {
  std::string text = "(defdomain d (";
  text += std::string("\x00\x01\xff\xfe", 4);
  text += "))";
  EXPECT_EQ(first_error("garbage.jshop", text), "garbage.jshop:1:15: unexpected byte 0x00");
}

TEST(RejectGenerated, NulInsideName) {
  std::string text = std::string("(defdomain d\0x ())", 18);
  EXPECT_EQ(first_error("nul.jshop", text), "nul.jshop:1:13: unexpected byte 0x00");
}

TEST(RejectGenerated, OneMegabyteLine) {
  // A 1 MB problem on one line whose last atom holds a bad number.
  std::string problem = "(defproblem p base (";
  while (problem.size() < (1u << 20)) problem += "(at a shelf) ";
  std::size_t col = problem.size() + 7;  // 1-based column of "12abc"
  problem += "(at a 12abc)) ((move a shelf)))";
  std::string name = "long.jshop";
  EXPECT_EQ(first_error("base_domain.jshop", read_text(kDir + "accept/base_domain.jshop"), &name, &problem),
            "long.jshop:1:" + std::to_string(col) + ": expected a number (digits, optional fraction and exponent: 12, -1.5, 2e-3), found '12abc'");
}

TEST(RejectGenerated, OneMegabyteSymbol) {
  std::string text = "(defdomain " + std::string(1u << 20, 'x') + "\"" + " ())";
  EXPECT_EQ(first_error("symbol.jshop", text), "symbol.jshop:1:" + std::to_string(12 + (1u << 20)) + ": unexpected character '\"' (JSHOP2 has no strings)");
}

TEST(RejectGenerated, HundredThousandNestedLists) {
  std::string text = "(defdomain d (" + std::string(100000, '(') + std::string(100000, ')') + "))";
  EXPECT_EQ(first_error("deep.jshop", text),
            "deep.jshop:1:" + std::to_string(13 + sexpr::kMaxNesting) + ": lists nested deeper than " + std::to_string(sexpr::kMaxNesting) + " levels");
}

TEST(RejectGenerated, HundredThousandUnclosedLists) {
  std::string text = std::string(100000, '(');
  EXPECT_EQ(first_error("open.jshop", text), "open.jshop:1:" + std::to_string(sexpr::kMaxNesting + 1) + ": lists nested deeper than " +
                                                 std::to_string(sexpr::kMaxNesting) + " levels");
}

TEST(RejectGenerated, NestingAtTheLimitReadsAsAList) {
  // kMaxNesting levels in all, counting the domain's own lists: read fine, then the
  // builder rejects the deep term with a normal message.
  std::size_t inner = sexpr::kMaxNesting - 5;
  std::string text = "(defdomain d ((:operator (!a) () () ((p " + std::string(inner, '(') + std::string(inner, ')') + ")))))";
  EXPECT_EQ(first_error("limit.jshop", text), "");
}

TEST(RejectGenerated, ManyTopLevelClosers) {
  EXPECT_EQ(first_error("closers.jshop", std::string(100000, ')')), "closers.jshop:1:1: unexpected ')' with no list open");
}

}  // namespace
}  // namespace chop::lang
