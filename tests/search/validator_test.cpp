// search::Validator on its own: replay, backtracking over satisfiers, protections,
// effects, several initial states, and the messages it gives.
#include <gtest/gtest.h>

#include "test_support.h"

namespace chop::test {
namespace {

using search::StepProblem;

struct Loaded {
  lang::Model model;
  logic::FunctionTable functions;
};

std::unique_ptr<Loaded> load(const std::string& items, const std::string& parts) {
  auto l = std::make_unique<Loaded>();
  diag::DiagnosticSink sink;
  lang::load_domain_text(l->model, "domain.jshop", "(defdomain d (" + items + "))", sink);
  lang::load_problem_text(l->model, "problem.jshop", "(defproblem p d " + parts + ")", sink);
  return l;
}

// Actions written as JSHOP2 source, read with the problem reader.
search::PlanListing listing(Loaded& l, const std::string& actions, std::optional<double> cost = std::nullopt) {
  diag::DiagnosticSink sink;
  lang::load_problem_text(l.model, "plan.jshop", "(defproblem plan d () (" + actions + "))", sink);
  search::PlanListing p;
  for (const auto& t : l.model.problems.back().parts[0].tasks.children) p.actions.push_back(t.task);
  p.cost = cost;
  return p;
}

search::ValidationResult check(Loaded& l, const std::string& actions, std::optional<double> cost = std::nullopt) {
  search::PlanListing p = listing(l, actions, cost);
  search::Validator v(l.model, l.functions);
  return v.validate(l.model.problems.front(), p);
}

const char* kDrive =
    "(:operator (!drive ?to) ((at ?from) (road ?from ?to)) ((at ?from)) ((at ?to)))"
    "(:operator (!unload ?x) ((at ?x) (depot ?x)) () ((unloaded)))";

TEST(Validator, BacktracksOverSatisfiersThatTheActionDoesNotShow) {
  // (!drive c) has two satisfiers (from a and from b); only one leads to a state where
  // the rest of the plan applies.
  auto l = load(std::string(kDrive) + "(:operator (!teleport ?to) ((at ?from)) ((at ?from)) ((at ?to)))",
                "((at a) (road a c) (road b c) (road c d) (depot d)) ()");
  auto r = check(*l, "(!drive c) (!drive d) (!unload d)");
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.cost, 3.0);
}

TEST(Validator, ReportsTheFurthestStepReached) {
  auto l = load(kDrive, "((at a) (road a b) (road b c)) ()");
  auto r = check(*l, "(!drive b) (!drive c) (!unload c)");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.step, 2u);
  EXPECT_EQ(r.problem, StepProblem::PRECONDITION);
  EXPECT_EQ(r.message, "step 3 (!unload c): precondition does not hold");
}

TEST(Validator, HeadMismatchAndUnknownOperator) {
  auto l = load(kDrive, "((at a)) ()");
  auto r = check(*l, "(!drive a b)");
  EXPECT_EQ(r.problem, StepProblem::NO_HEAD_MATCH);
  EXPECT_EQ(r.message, "step 1 (!drive a b): matches no operator head");
  auto u = check(*l, "(!fly a)");
  EXPECT_EQ(u.problem, StepProblem::NO_OPERATOR);
}

TEST(Validator, ProtectionsAreRespected) {
  auto l = load("(:operator (!protect) () () ((:protection (p a)))) (:operator (!del) () ((p a)) ())", "((p a)) ()");
  EXPECT_TRUE(check(*l, "(!del)").valid);
  auto r = check(*l, "(!protect) (!del)");
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.problem, StepProblem::PROTECTED);
  EXPECT_EQ(r.message, "step 2 (!del): would delete a protected atom");
}

TEST(Validator, ForallAndListVariableEffects) {
  auto l = load(
      "(:operator (!clean) () ((forall (?r) ((dirty ?r)) ((dirty ?r)))) ())"
      "(:operator (!dirty ?l) () () ?l)"
      "(:operator (!check ?r) ((not (dirty ?r))) () ())",
      "((dirty a) (dirty b)) ()");
  EXPECT_TRUE(check(*l, "(!clean) (!check a) (!check b)").valid);
  auto r = check(*l, "(!clean) (!dirty ((dirty b))) (!check a) (!check b)");
  EXPECT_EQ(r.message, "step 4 (!check b): precondition does not hold");
}

TEST(Validator, FirstOnlyAcceptsTheFirstSatisfier) {
  auto l = load("(:operator (!pick ?x) (:first (v ?x)) () ())", "((v a) (v b)) ()");
  EXPECT_TRUE(check(*l, "(!pick a)").valid);
  // With the head bound to b, the first satisfier is (v b): the planner could print this too.
  EXPECT_TRUE(check(*l, "(!pick b)").valid);
  auto l2 = load("(:operator (!pick ?x) (:first (v ?y)) () ((picked ?y)))"
                 "(:operator (!need ?y) ((picked ?y)) () ())",
                 "((v a) (v b)) ()");
  EXPECT_TRUE(check(*l2, "(!pick x) (!need a)").valid);
  EXPECT_FALSE(check(*l2, "(!pick x) (!need b)").valid);
}

TEST(Validator, CostsAreChecked) {
  auto l = load("(:operator (!buy ?n) () () () (call * ?n 1.5))", "() ()");
  EXPECT_TRUE(check(*l, "(!buy 2) (!buy 1)", 4.5).valid);
  auto r = check(*l, "(!buy 2)", 4.5);
  EXPECT_EQ(r.problem, StepProblem::COST);
}

TEST(Validator, AnyInitialStateOfTheProblemWill) {
  auto l = load(kDrive, "((at a) (road a b)) () ((at x) (road x y)) ()");
  auto r = check(*l, "(!drive y)");
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.part, 1u);
}

TEST(Validator, AnEmptyPlanIsValid) {
  auto l = load(kDrive, "() ()");
  EXPECT_TRUE(check(*l, "").valid);
}

TEST(Validator, ALongPlanReplaysWithoutDeepRecursion) {
  auto l = load("(:operator (!inc ?n) ((c ?n)) ((c ?n)) ((c (call + ?n 1))))", "((c 0)) ()");
  std::string actions;
  for (int i = 0; i < 50000; ++i) actions += "(!inc " + std::to_string(i) + ") ";
  auto r = check(*l, actions);
  EXPECT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.cost, 50000.0);
}

}  // namespace
}  // namespace chop::test
