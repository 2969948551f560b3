// The rules of the JSHOP2 semantics (docs: the JSHOP2 report and program), each pinned
// on a small domain with its exact plans and all-plans counts. Every plan found here
// also replays in search::Validator.
#include <gtest/gtest.h>

#include "test_support.h"

namespace chop::test {
namespace {

using search::SearchStatus;

// All plans of a problem `(defproblem p d STATE TASKS)` over `domain_items`.
Planned all_plans(const std::string& domain_items, const std::string& state, const std::string& tasks, uint64_t max_plans = 0) {
  Planned p = plan_text("(defdomain d (" + domain_items + "))", "(defproblem p d (" + state + ") (" + tasks + "))", max_plans);
  EXPECT_TRUE(p.all_valid) << p.validation;
  return p;
}

std::vector<std::string> plans(std::initializer_list<const char*> ps) { return {ps.begin(), ps.end()}; }

// Operators with no precondition and no effects, for tasks that just mark a choice.
const char* kMarks =
    "(:operator (!a ?x) () () ())"
    "(:operator (!b) () () ())"
    "(:operator (!c) () () ())";

// ---- methods ------------------------------------------------------------------------

TEST(MethodBranches, LaterBranchNotTriedWhenAnEarlierOneHasASatisfier) {
  std::string d = std::string(kMarks) + "(:method (t) one ((p ?x)) ((!a ?x)) two () ((!b)))";
  EXPECT_EQ(all_plans(d, "(p 1) (p 2)", "(t)").plans, plans({"(!a 1.0)\n", "(!a 2.0)\n"}));
  EXPECT_EQ(all_plans(d, "", "(t)").plans, plans({"(!b)\n"}));
}

TEST(MethodBranches, LaterBranchNotTriedEvenWhenEveryDecompositionUnderTheFirstFails) {
  // The first branch's satisfier leads to an operator that cannot apply; the second
  // branch is never tried, but the task's second method still is.
  std::string d = std::string(kMarks) +
                  "(:operator (!never) ((false)) () ())"
                  "(:method (t) ((p ?x)) ((!never)) () ((!b)))"
                  "(:method (t) () ((!c)))";
  EXPECT_EQ(all_plans(d, "(p 1)", "(t)").plans, plans({"(!c)\n"}));
}

TEST(MethodBranches, MethodsOfATaskAreTriedInDomainOrder) {
  std::string d = std::string(kMarks) + "(:method (t) () ((!c))) (:method (t) () ((!b)))";
  EXPECT_EQ(all_plans(d, "", "(t)").plans, plans({"(!c)\n", "(!b)\n"}));
}

// ---- axioms -------------------------------------------------------------------------

TEST(Axioms, BranchesAreIfThenElse) {
  std::string d = std::string(kMarks) + "(:- (q ?x) first ((p ?x)) second ((r ?x))) (:method (t) ((q ?x)) ((!a ?x)))";
  EXPECT_EQ(all_plans(d, "(p 1) (p 2) (r 3)", "(t)").plans, plans({"(!a 1.0)\n", "(!a 2.0)\n"}));
  EXPECT_EQ(all_plans(d, "(r 3) (r 4)", "(t)").plans, plans({"(!a 3.0)\n", "(!a 4.0)\n"}));
}

TEST(Axioms, StateAtomsComeFirstThenAxiomsInDomainOrder) {
  std::string d = std::string(kMarks) +
                  "(:- (q ?x) ((p ?x)))"
                  "(:- (q ?x) ((r ?x)))"
                  "(:method (t) ((q ?x)) ((!a ?x)))";
  EXPECT_EQ(all_plans(d, "(p 1) (r 2) (q 3) (p 4) (q 5)", "(t)").plans,
            plans({"(!a 3.0)\n", "(!a 5.0)\n", "(!a 1.0)\n", "(!a 4.0)\n", "(!a 2.0)\n"}));
}

TEST(Axioms, AddedAtomsAreEnumeratedAfterOlderOnesAndReaddedAtomsMoveToTheEnd) {
  std::string d = std::string(kMarks) +
                  "(:operator (!readd ?x) () ((q ?x)) ((q ?x)))"
                  "(:operator (!new ?x) () () ((q ?x)))"
                  "(:method (t) ((q ?x)) ((!a ?x)))";
  EXPECT_EQ(all_plans(d, "(q 1) (q 2) (q 3)", "(!readd 1) (!new 4) (!new 2) (t)").plans,
            plans({"(!readd 1.0)\n(!new 4.0)\n(!new 2.0)\n(!a 2.0)\n",
                   "(!readd 1.0)\n(!new 4.0)\n(!new 2.0)\n(!a 3.0)\n",
                   "(!readd 1.0)\n(!new 4.0)\n(!new 2.0)\n(!a 1.0)\n",
                   "(!readd 1.0)\n(!new 4.0)\n(!new 2.0)\n(!a 4.0)\n"}));
}

// ---- operators and effects ----------------------------------------------------------

const char* kProtect =
    "(:operator (!protect) () () ((:protection (p a))))"
    "(:operator (!unprotect) () ((:protection (p a))) ())"
    "(:operator (!del) () ((p a)) ())"
    "(:operator (!keep) ((p a)) () ())";

TEST(Protections, AProtectedAtomCannotBeDeleted) {
  EXPECT_EQ(all_plans(kProtect, "(p a)", "(!protect) (!del)").plans.size(), 0u);
  EXPECT_EQ(all_plans(kProtect, "(p a)", "(!protect) (!keep) (!unprotect) (!del)").plans,
            plans({"(!protect)\n(!keep)\n(!unprotect)\n(!del)\n"}));
}

TEST(Protections, AreCounted) {
  EXPECT_EQ(all_plans(kProtect, "(p a)", "(!protect) (!protect) (!unprotect) (!del)").plans.size(), 0u);
  EXPECT_EQ(all_plans(kProtect, "(p a)", "(!protect) (!protect) (!unprotect) (!unprotect) (!del)").plans.size(), 1u);
}

TEST(Protections, TheOperatorBacktracksToASatisfierWhoseDeletesAreAllowed) {
  std::string d = std::string(kProtect) + "(:operator (!take) ((p ?x)) ((p ?x)) ((took ?x)))";
  EXPECT_EQ(all_plans(d, "(p a) (p b)", "(!protect) (!take)").plans, plans({"(!protect)\n(!take)\n"}));
}

TEST(ForallEffects, AddInEnumerationOrderInThePartlyUpdatedState) {
  std::string d = std::string(kMarks) +
                  "(:operator (!mark) () () ((p 3) (forall (?x) ((p ?x)) ((r ?x)))))"
                  "(:method (t) ((r ?x)) ((!a ?x)))";
  EXPECT_EQ(all_plans(d, "(p 2) (p 1)", "(!mark) (t)").plans,
            plans({"(!mark)\n(!a 2.0)\n", "(!mark)\n(!a 1.0)\n", "(!mark)\n(!a 3.0)\n"}));
}

TEST(ForallEffects, DeletesComeBeforeAdds) {
  // The add list's condition sees the state after the delete list.
  std::string d = std::string(kMarks) +
                  "(:operator (!swap) () ((forall (?x) ((p ?x)) ((p ?x)))) ((forall (?x) ((p ?x)) ((r ?x))) (done)))"
                  "(:method (t) ((r ?x)) ((!a ?x)) () ((!b)))";
  EXPECT_EQ(all_plans(d, "(p 1) (p 2)", "(!swap) (t)").plans, plans({"(!swap)\n(!b)\n"}));
}

TEST(Effects, AListVariableServesAsAnAddOrDeleteList) {
  std::string d = std::string(kMarks) +
                  "(:operator (!set ?l) () () ?l)"
                  "(:operator (!unset ?l) () ?l ())"
                  "(:method (t) ((p ?x)) ((!a ?x)) () ((!b)))";
  EXPECT_EQ(all_plans(d, "", "(!set ((p 1) (p 2))) (t)").plans, plans({"(!set ((p 1.0) (p 2.0)))\n(!a 1.0)\n", "(!set ((p 1.0) (p 2.0)))\n(!a 2.0)\n"}));
  EXPECT_EQ(all_plans(d, "(p 1) (p 2)", "(!unset ((p 1) (p 2))) (t)").plans, plans({"(!unset ((p 1.0) (p 2.0)))\n(!b)\n"}));
}

TEST(Operators, BacktrackOverEverySatisfierOfThePrecondition) {
  std::string d = "(:operator (!go ?to) ((at ?from) (road ?from ?to)) ((at ?from)) ((at ?to))) (:method (t) () ((!go ?x)))";
  EXPECT_EQ(all_plans(d, "(at a) (road a b) (road a c)", "(t)").plans, plans({"(!go b)\n", "(!go c)\n"}));
}

// ---- task lists ---------------------------------------------------------------------

TEST(Immediate, TheFirstImmediateCandidateReplacesTheOthers) {
  EXPECT_EQ(all_plans(kMarks, "", "(:unordered (!b) (:immediate !c))").plans, plans({"(!c)\n(!b)\n"}));
  EXPECT_EQ(all_plans(kMarks, "", "(:unordered (!b) (!c))").plans, plans({"(!b)\n(!c)\n", "(!c)\n(!b)\n"}));
}

TEST(Immediate, TheMarkHoldsOnlyUntilTheFirstOperatorOfTheDecomposition) {
  // After (t) is decomposed the planner stays inside it for (!a); then (!c) and (!b)
  // compete as ordinary candidates, in textual order.
  std::string d = std::string(kMarks) + "(:method (t) () ((!a 1) (!b)))";
  EXPECT_EQ(all_plans(d, "", "(:unordered (!c) (:immediate t))").plans,
            plans({"(!a 1.0)\n(!c)\n(!b)\n", "(!a 1.0)\n(!b)\n(!c)\n"}));
  // Without the mark, (!c) may come first.
  EXPECT_EQ(all_plans(d, "", "(:unordered (!c) (t))").plans.size(), 3u);
}

TEST(Unordered, MembersInterleave) {
  // 5! / (2! 2! 1!) = 30 interleavings, in depth-first order of the candidates.
  std::string d = "(:operator (!x ?n) () () ())";
  Planned p = all_plans(d, "", "(:unordered ((!x 1) (!x 2)) ((!x 3) (!x 4)) ((!x 5)))");
  ASSERT_EQ(p.plans.size(), 30u);
  EXPECT_EQ(p.plans.front(), "(!x 1.0)\n(!x 2.0)\n(!x 3.0)\n(!x 4.0)\n(!x 5.0)\n");
  EXPECT_EQ(p.plans[1], "(!x 1.0)\n(!x 2.0)\n(!x 3.0)\n(!x 5.0)\n(!x 4.0)\n");
  EXPECT_EQ(p.plans.back(), "(!x 5.0)\n(!x 3.0)\n(!x 4.0)\n(!x 1.0)\n(!x 2.0)\n");
}

TEST(TaskLists, OrderedListsKeepTheirOrder) {
  EXPECT_EQ(all_plans(kMarks, "", "(!b) (!c) (!a 1)").plans, plans({"(!b)\n(!c)\n(!a 1.0)\n"}));
  EXPECT_EQ(all_plans(kMarks, "", "(:unordered (!b) ((!c) (!a 1)))").plans, plans({"(!b)\n(!c)\n(!a 1.0)\n", "(!c)\n(!b)\n(!a 1.0)\n", "(!c)\n(!a 1.0)\n(!b)\n"}));
}

// ---- terms and printing -------------------------------------------------------------

TEST(Terms, DottedListsMatchAndPrint) {
  std::string d = "(:operator (!show ?h ?t) () () ()) (:method (t) ((lst (?h . ?t))) ((!show ?h ?t)))";
  EXPECT_EQ(all_plans(d, "(lst (a b . c)) (lst ((x y) z))", "(t)").plans, plans({"(!show a (b . c))\n", "(!show (x y) (z))\n"}));
  EXPECT_EQ(all_plans("(:operator (!show ?x) () () ())", "", "(!show ((obj1 yyy obj4) a b . c)) (!show (a . nil)) (!show nil)").plans,
            plans({"(!show ((obj1 yyy obj4) a b . c))\n(!show (a))\n(!show NIL)\n"}));
}

TEST(Terms, NumbersPrintLikeJavaDoubles) {
  Planned p = all_plans("(:operator (!n ?x) () () () ?x)", "", "(!n 5) (!n 2.5) (!n 0.4) (!n 1034) (!n 10000000) (!n 1.5e-4) (!n -0.5) (!n -125e-1) (!n 0.001)");
  EXPECT_EQ(p.plans, plans({"(!n 5.0)\n(!n 2.5)\n(!n 0.4)\n(!n 1034.0)\n(!n 1.0E7)\n(!n 1.5E-4)\n(!n -0.5)\n(!n -12.5)\n(!n 0.001)\n"}));
  Planned cost = all_plans("(:operator (!n ?x) () () () ?x)", "", "(!n 10000000) (!n 2.5)");
  EXPECT_NE(cost.text.find("Plan cost: 1.00000025E7\n"), std::string::npos) << cost.text;
}

TEST(Terms, UnboundVariablesPrintAsVarAndTheirIndex) {
  std::string d = "(:operator (!a ?x ?y) () () ()) (:method (t ?k) () ((!a ?k ?free)))";
  EXPECT_EQ(all_plans(d, "", "(t k)").plans, plans({"(!a k VAR1)\n"}));
}

TEST(Terms, CaseIsFoldedAndPlansPrintInLowerCase) {
  EXPECT_EQ(all_plans("(:OPERATOR (!Go ?X) () () ((At ?X)))", "", "(!GO Home)").plans, plans({"(!go home)\n"}));
}

// ---- preconditions ------------------------------------------------------------------

const char* kValues = "(v a 3) (v b 1) (v c 2) (v d 1)";

TEST(Preconditions, SortByAscendingIsStable) {
  std::string d = "(:operator (!pick ?x) () () ()) (:method (t) (:sort-by ?n ((v ?x ?n))) ((!pick ?x)))";
  EXPECT_EQ(all_plans(d, kValues, "(t)").plans, plans({"(!pick b)\n", "(!pick d)\n", "(!pick c)\n", "(!pick a)\n"}));
  std::string lt = "(:operator (!pick ?x) () () ()) (:method (t) (:sort-by ?n < ((v ?x ?n))) ((!pick ?x)))";
  EXPECT_EQ(all_plans(lt, kValues, "(t)").plans, plans({"(!pick b)\n", "(!pick d)\n", "(!pick c)\n", "(!pick a)\n"}));
}

TEST(Preconditions, SortByDescending) {
  std::string d = "(:operator (!pick ?x) () () ()) (:method (t) (:sort-by ?n > ((v ?x ?n))) ((!pick ?x)))";
  EXPECT_EQ(all_plans(d, kValues, "(t)").plans, plans({"(!pick a)\n", "(!pick c)\n", "(!pick b)\n", "(!pick d)\n"}));
}

TEST(Preconditions, SortByOnAnOperator) {
  std::string d = "(:operator (!pick ?x) (:sort-by ?n > ((v ?x ?n))) () ()) (:method (t) () ((!pick ?y)))";
  EXPECT_EQ(all_plans(d, kValues, "(t)").plans, plans({"(!pick a)\n", "(!pick c)\n", "(!pick b)\n", "(!pick d)\n"}));
}

TEST(Preconditions, FirstTakesOnlyTheFirstSatisfier) {
  std::string d = "(:operator (!pick ?x) () () ()) (:method (t) (:first (v ?x ?n)) ((!pick ?x)))";
  EXPECT_EQ(all_plans(d, kValues, "(t)").plans, plans({"(!pick a)\n"}));
  std::string op = "(:operator (!pick ?x) (:first (v ?x ?n)) () ()) (:method (t) () ((!pick ?y)))";
  EXPECT_EQ(all_plans(op, kValues, "(t)").plans, plans({"(!pick a)\n"}));
}

TEST(Preconditions, AssignBindsAndIsAlwaysTrue) {
  std::string d = "(:operator (!n ?x) () () ()) (:method (t ?a) ((assign ?y (call + ?a 2)) (assign ?z (list ?y))) ((!n ?y) (!n ?z)))";
  EXPECT_EQ(all_plans(d, "", "(t 1)").plans, plans({"(!n 3.0)\n(!n (list 3.0))\n"}));
}

TEST(Preconditions, CallsWithBuiltIns) {
  std::string d =
      "(:operator (!n ?x) () () ())"
      "(:method (t) ((call < 1 2 3) (call <= 2 2) (call > 3 2 1) (call >= 3 3) (call = a a) (call != a b) (call member b (a b c))"
      "              (not (call < 1 3 2)) (not (call member d (a b c)))"
      "              (assign ?s (call + 1 2 3)) (assign ?d (call - 10 1 2)) (assign ?m (call * 2 3 4)) (assign ?q (call / 1 4))"
      "              (assign ?p (call ^ 2 10)) (assign ?e (call = x y)))"
      "  ((!n ?s) (!n ?d) (!n ?m) (!n ?q) (!n ?p) (!n ?e)))";
  EXPECT_EQ(all_plans(d, "", "(t)").plans, plans({"(!n 6.0)\n(!n 7.0)\n(!n 24.0)\n(!n 0.25)\n(!n 1024.0)\n(!n NIL)\n"}));
}

TEST(Preconditions, OrNotImplyForall) {
  std::string d =
      "(:operator (!a ?x) () () ())"
      "(:method (t) ((or (p ?x) (r ?x))) ((!a ?x)))"
      "(:method (u) ((forall (?x) ((p ?x)) ((r ?x))) (imply (p 9) (false))) ((!a all)))"
      "(:method (w) ((p ?x) (not (r ?x))) ((!a ?x)))";
  EXPECT_EQ(all_plans(d, "(p 1) (r 1) (r 2) (p 3)", "(t)").plans, plans({"(!a 1.0)\n", "(!a 3.0)\n", "(!a 1.0)\n", "(!a 2.0)\n"}));
  EXPECT_EQ(all_plans(d, "(p 1) (r 1)", "(u)").plans, plans({"(!a all)\n"}));
  EXPECT_EQ(all_plans(d, "(p 1) (p 3)", "(u)").plans.size(), 0u);
  EXPECT_EQ(all_plans(d, "(p 1) (r 1) (p 3)", "(w)").plans, plans({"(!a 3.0)\n"}));
}

// ---- problems -----------------------------------------------------------------------

TEST(Problems, SeveralStateAndTaskListPairsAreSolvedInTurn) {
  const char* domain = "(defdomain d ((:operator (!a ?x) ((p ?x)) () ()) (:method (t) () ((!a ?y)))))";
  const char* problem = "(defproblem p d ((p 1) (p 2)) ((t)) ((p 3)) ((t)))";
  Planned p = plan_text(domain, problem, 0);
  EXPECT_TRUE(p.all_valid) << p.validation;
  EXPECT_EQ(p.plans, plans({"(!a 1.0)\n", "(!a 2.0)\n", "(!a 3.0)\n"}));
  // --plans N counts over each pair.
  Planned first = plan_text(domain, problem, 1);
  EXPECT_EQ(first.plans, plans({"(!a 1.0)\n", "(!a 3.0)\n"}));
  EXPECT_EQ(first.text,
            "\n2 plan(s) were found:\n\nPlan #1:\nPlan cost: 1.0\n\n(!a 1.0)\n--------------------\n\n"
            "Plan #2:\nPlan cost: 1.0\n\n(!a 3.0)\n--------------------\n\n\n");
}

TEST(Problems, NoPlanPrintsZeroPlans) {
  Planned p = all_plans("(:operator (!a) ((p)) () ())", "", "(!a)");
  EXPECT_TRUE(p.plans.empty());
  EXPECT_EQ(p.text, "\n0 plan(s) were found:\n\n\n");
}

TEST(Costs, AnyTermAndSummed) {
  Planned p = all_plans("(:operator (!buy ?n) () () () (call * ?n 1.5)) (:operator (!free) () () () 0)", "", "(!buy 2) (!free) (!buy 1)");
  ASSERT_EQ(p.costs.size(), 1u);
  EXPECT_EQ(p.costs[0], 4.5);
  EXPECT_NE(p.text.find("Plan cost: 4.5\n"), std::string::npos) << p.text;
}

// ---- deep plans ---------------------------------------------------------------------

std::string counting_domain(bool tail) {
  return std::string("(defdomain d ((:operator (!step ?n) () () ())") +
         (tail ? "(:method (down ?n) ((call > ?n 0)) ((!step ?n) (down (call - ?n 1))) () ())"
               : "(:method (down ?n) ((call > ?n 0)) ((down (call - ?n 1)) (!step ?n)) () ())") +
         "))";
}

TEST(DeepPlans, AHundredThousandTailRecursiveDecompositionsWithTheDefaultStack) {
  Planned p = plan_text(counting_domain(true), "(defproblem p d () ((down 100000)))", 1);
  EXPECT_EQ(p.status, SearchStatus::COMPLETE);
  ASSERT_EQ(p.plans.size(), 1u);
  EXPECT_EQ(p.costs[0], 100000.0);
  EXPECT_EQ(p.plans[0].substr(0, 32), "(!step 100000.0)\n(!step 99999.0)");
  EXPECT_TRUE(p.all_valid) << p.validation;
}

// The task network nests 10,000 lists deep here. (Not 100,000: the candidates are found
// by walking from the root after each operator, so this shape costs time quadratic in
// the depth.)
TEST(DeepPlans, TenThousandNestedDecompositionsWithTheDefaultStack) {
  Planned p = plan_text(counting_domain(false), "(defproblem p d () ((down 10000)))", 1);
  EXPECT_EQ(p.status, SearchStatus::COMPLETE);
  ASSERT_EQ(p.plans.size(), 1u);
  EXPECT_EQ(p.plans[0].substr(0, 26), "(!step 1.0)\n(!step 2.0)\n(!");
  EXPECT_TRUE(p.all_valid) << p.validation;
}

// ---- limits through the library -----------------------------------------------------

TEST(Limits, DepthLimitIsAResult) {
  search::SearchLimits limits;
  limits.max_depth = 50;
  Planned p = plan_text("(defdomain d ((:method (loop) () ((loop)))))", "(defproblem p d () ((loop)))", 1, logic::FunctionTable{}, limits);
  EXPECT_EQ(p.status, SearchStatus::DEPTH_LIMIT);
  EXPECT_TRUE(p.plans.empty());
}

TEST(Limits, NodeLimitIsAResult) {
  search::SearchLimits limits;
  limits.node_limit = 1000;
  Planned p = plan_text("(defdomain d ((:operator (!s) () () ()) (:method (loop) () ((!s) (loop)))))", "(defproblem p d () ((loop)))", 1,
                        logic::FunctionTable{}, limits);
  EXPECT_EQ(p.status, SearchStatus::NODE_LIMIT);
}

}  // namespace
}  // namespace chop::test
