// The places where chop deliberately plans differently from JSHOP2 1.0.3: a warning at
// each (chop check, chop plan once, Session::warnings), chop's plans, and the plans
// JSHOP2 1.0.3 gives there under --compat jshop2 (PlanOptions::compat), replayed by
// the validator under the same semantics. Domains written here.
#include <gtest/gtest.h>

#include "chop/chop.h"
#include "support/skip.h"
#include "test_support.h"

namespace chop::test {
namespace {

namespace fs = std::filesystem;

// A forall that deletes the atoms it iterates over: JSHOP2 1.0.3 deletes (dirty k1),
// then its index moves on past (dirty k2), which has moved into k1's place, and so on:
// k2 and k4 stay dirty, and (clean) has two cells left to wipe.
const char* kSweepDomain = R"((defdomain sweep (
  (:operator (!sweep-all)
    ()
    ((forall (?c) ((dirty ?c)) ((dirty ?c))))
    ((swept)))
  (:operator (!wipe ?c) ((dirty ?c)) ((dirty ?c)) ())
  (:method (clean)
    (:first (dirty ?c))
    ((!wipe ?c) (clean))
    ()
    ())
  (:method (tidy) () ((!sweep-all) (clean)))))
)";
const char* kSweepProblem =
    "(defproblem sweep-problem sweep ((dirty k1) (dirty k2) (dirty k3) (dirty k4) (dirty k5)) ((tidy)))\n";

// A forall that adds atoms its condition reads: JSHOP2 1.0.3 meets each (reach ?b) it
// has just appended, so one step spreads along the whole chain; chop adds only what
// the state before the step implies.
const char* kSpreadDomain = R"((defdomain spread (
  (:operator (!spread)
    ()
    ()
    ((forall (?a ?b) ((reach ?a) (edge ?a ?b)) ((reach ?b)))))
  (:operator (!visit ?x) ((reach ?x)) () ((visited ?x)))
  (:method (go ?x) ((reach ?x)) ((!visit ?x)) () ((!spread) (go ?x)))))
)";
const char* kSpreadProblem = "(defproblem spread-problem spread ((reach r0) (edge r0 r1) (edge r1 r2) (edge r2 r3)) ((go r3)))\n";

// A method's top-level :unordered list, which JSHOP2 1.0.3 keeps ordered, beside a
// nested one and the problem's own, which it honours.
const char* kServeDomain = R"((defdomain serve (
  (:operator (!fetch ?x) () () ((fetched ?x)))
  (:method (serve ?a ?b) () (:unordered (!fetch ?a) (!fetch ?b)))
  (:method (lay ?a ?b) () ((:unordered (!fetch ?a) (!fetch ?b))))))
)";
const char* kServeProblem = "(defproblem serve-problem serve () ((serve cup plate)))\n";
const char* kLayProblem = "(defproblem lay-problem serve () ((lay fork knife)))\n";
const char* kProblemUnordered = "(defproblem both serve () (:unordered (!fetch a) (!fetch b)))\n";

struct Outcome {
  std::string text;           // as chop plan prints it
  bool all_valid = true;      // each plan replays under the same semantics
  bool all_valid_other = true;  // ... and under the other one
  std::string why;
};

Outcome plan_as(const std::string& domain, const std::string& problem, search::Compat compat) {
  lang::Model model;
  diag::DiagnosticSink sink;
  lang::load_domain_text(model, "domain.jshop", domain, sink);
  lang::load_problem_text(model, "problem.jshop", problem, sink);
  logic::FunctionTable functions;
  search::Planner planner(model, functions);
  search::SearchLimits limits;
  limits.max_plans = 0;
  limits.compat = compat;
  search::SearchResult r = planner.plan(model.problems.front(), limits);
  Outcome o;
  o.text = io::jshop2_text(*model.terms, r.plans);
  search::Compat other = compat == search::Compat::CHOP ? search::Compat::JSHOP2 : search::Compat::CHOP;
  search::Validator same(model, functions, compat), different(model, functions, other);
  for (const auto& p : r.plans) {
    search::PlanListing listing;
    for (const auto& s : p.steps) listing.actions.push_back(s.action);
    listing.cost = p.cost;
    auto v = same.validate(model.problems.front(), listing);
    if (!v.valid) {
      o.all_valid = false;
      o.why = v.message;
    }
    if (!different.validate(model.problems.front(), listing).valid) o.all_valid_other = false;
  }
  return o;
}

std::string plans_text(const std::vector<std::pair<std::string, std::vector<std::string>>>& plans) {
  std::string out = "\n";
  out += std::to_string(plans.size());
  out += " plan(s) were found:\n\n";
  for (std::size_t i = 0; i < plans.size(); ++i) {
    out += "Plan #";
    out += std::to_string(i + 1);
    ((out += ":\nPlan cost: ") += plans[i].first) += "\n\n";
    for (const auto& a : plans[i].second) out += a + "\n";
    out += "--------------------\n\n";
  }
  return out + "\n";
}

TEST(Jshop2Compat, ForallDeleteChopDeletesEveryAtom) {
  Outcome o = plan_as(kSweepDomain, kSweepProblem, search::Compat::CHOP);
  EXPECT_EQ(o.text, plans_text({{"1.0", {"(!sweep-all)"}}}));
  EXPECT_TRUE(o.all_valid) << o.why;
}

TEST(Jshop2Compat, ForallDeleteJshop2SkipsTheAtomAfterEachDeletedOne) {
  Outcome o = plan_as(kSweepDomain, kSweepProblem, search::Compat::JSHOP2);
  EXPECT_EQ(o.text, plans_text({{"3.0", {"(!sweep-all)", "(!wipe k2)", "(!wipe k4)"}}}));
  EXPECT_TRUE(o.all_valid) << o.why;
  // Under chop's semantics k2 is clean after the sweep, so the plan does not replay.
  EXPECT_FALSE(o.all_valid_other);
}

TEST(Jshop2Compat, ForallAddChopUsesTheStateBeforeTheStep) {
  Outcome o = plan_as(kSpreadDomain, kSpreadProblem, search::Compat::CHOP);
  EXPECT_EQ(o.text, plans_text({{"4.0", {"(!spread)", "(!spread)", "(!spread)", "(!visit r3)"}}}));
  EXPECT_TRUE(o.all_valid) << o.why;
}

TEST(Jshop2Compat, ForallAddJshop2SeesTheAtomsItAdds) {
  Outcome o = plan_as(kSpreadDomain, kSpreadProblem, search::Compat::JSHOP2);
  EXPECT_EQ(o.text, plans_text({{"2.0", {"(!spread)", "(!visit r3)"}}}));
  EXPECT_TRUE(o.all_valid) << o.why;
  EXPECT_FALSE(o.all_valid_other);
}

TEST(Jshop2Compat, MethodTopLevelUnorderedChopInterleaves) {
  Outcome o = plan_as(kServeDomain, kServeProblem, search::Compat::CHOP);
  EXPECT_EQ(o.text, plans_text({{"2.0", {"(!fetch cup)", "(!fetch plate)"}}, {"2.0", {"(!fetch plate)", "(!fetch cup)"}}}));
}

TEST(Jshop2Compat, MethodTopLevelUnorderedJshop2KeepsTheOrderWritten) {
  Outcome o = plan_as(kServeDomain, kServeProblem, search::Compat::JSHOP2);
  EXPECT_EQ(o.text, plans_text({{"2.0", {"(!fetch cup)", "(!fetch plate)"}}}));
}

TEST(Jshop2Compat, NestedAndProblemUnorderedListsAreHonouredEitherWay) {
  for (search::Compat c : {search::Compat::CHOP, search::Compat::JSHOP2}) {
    EXPECT_EQ(plan_as(kServeDomain, kLayProblem, c).text,
              plans_text({{"2.0", {"(!fetch fork)", "(!fetch knife)"}}, {"2.0", {"(!fetch knife)", "(!fetch fork)"}}}));
    EXPECT_EQ(plan_as(kServeDomain, kProblemUnordered, c).text,
              plans_text({{"2.0", {"(!fetch a)", "(!fetch b)"}}, {"2.0", {"(!fetch b)", "(!fetch a)"}}}));
  }
}

// The warnings, whole: position, source line, caret, context.
const char* kSweepWarning =
    "domain.jshop:4:6: warning: JSHOP2 1.0.3 plans this differently: this forall deletes 'dirty' atoms, which its condition "
    "reads. JSHOP2 1.0.3 deletes each satisfier's atoms as it finds the satisfier, walking the state by position, so the atom "
    "after a deleted one is skipped and stays; chop finds every satisfier first, then deletes them all (--compat jshop2 plans "
    "it as JSHOP2 1.0.3 does)\n"
    "      ((forall (?c) ((dirty ?c)) ((dirty ?c))))\n"
    "       ^\n"
    "  in the delete list of operator '!sweep-all'\n";
const char* kServeWarning =
    "domain.jshop:3:29: warning: JSHOP2 1.0.3 plans this differently: it does the tasks of a method's top-level ':unordered' "
    "list in the order written (TaskList.replace copies the subtasks but not the flag); chop lets them interleave "
    "(--compat jshop2 keeps them in order, as JSHOP2 1.0.3 does)\n"
    "    (:method (serve ?a ?b) () (:unordered (!fetch ?a) (!fetch ?b)))\n"
    "                              ^\n"
    "  in branch 1\n"
    "  in method 1 of task 'serve'\n";

struct Written {
  fs::path domain, problem;
};

Written write_files(const std::string& tag, const std::string& domain, const std::string& problem) {
  auto dir = scratch_dir(tag);
  Written w{dir / "domain.jshop", dir / "problem.jshop"};
  write_text(w.domain, domain);
  write_text(w.problem, problem);
  return w;
}

std::string with_dir(std::string text, const fs::path& domain) {
  const std::string plain = "domain.jshop:";
  std::string full = domain.string() + ":";
  for (std::size_t at = 0; (at = text.find(plain, at)) != std::string::npos; at += full.size()) text.replace(at, plain.size(), full);
  return text;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

TEST(Jshop2CompatTool, CheckWarnsAtEachConstruct) {
  Written w = write_files("compat-check", kSweepDomain, kSweepProblem);
  RunResult r = run_chop({"check", w.domain.string(), w.problem.string()}, "compat-check-run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, with_dir(kSweepWarning, w.domain));
  Written s = write_files("compat-check-serve", kServeDomain, kServeProblem);
  RunResult rs = run_chop({"check", s.domain.string(), s.problem.string()}, "compat-check-serve-run");
  EXPECT_EQ(rs.exit_code, 0) << rs.err;
  EXPECT_EQ(rs.err, with_dir(kServeWarning, s.domain));
}

TEST(Jshop2CompatTool, PlanWarnsOncePerConstructAndCompatPlansAsJshop2) {
  Written w = write_files("compat-plan", kSweepDomain, kSweepProblem);
  RunResult r = run_chop({"plan", w.domain.string(), w.problem.string(), "--plans", "all"}, "compat-plan-run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, with_dir(kSweepWarning, w.domain));  // once, though the operator is applied once per plan
  EXPECT_EQ(r.out, plans_text({{"1.0", {"(!sweep-all)"}}}));

  RunResult j = run_chop({"plan", w.domain.string(), w.problem.string(), "--plans", "all", "--compat", "jshop2"}, "compat-plan-jshop2");
  EXPECT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(j.err, "");
  std::string jshop2_plans = plans_text({{"3.0", {"(!sweep-all)", "(!wipe k2)", "(!wipe k4)"}}});
  EXPECT_EQ(j.out, jshop2_plans);

  // The plan JSHOP2 1.0.3 gives replays under --compat jshop2 and not under chop's semantics.
  auto plan_file = scratch_dir("compat-plan") / "jshop2.plan";
  write_text(plan_file, jshop2_plans);
  RunResult v = run_chop({"validate", w.domain.string(), w.problem.string(), plan_file.string(), "--compat", "jshop2"}, "compat-validate");
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_EQ(v.out, "plan: valid (3 steps)\n");
  RunResult vc = run_chop({"validate", w.domain.string(), w.problem.string(), plan_file.string()}, "compat-validate-chop");
  EXPECT_EQ(vc.exit_code, 2) << vc.out << vc.err;
  EXPECT_EQ(vc.out, "plan: invalid: step 2 (!wipe k2): precondition does not hold\n");
}

TEST(Jshop2CompatTool, SharedForallExampleHasNoWarning) {
  // Its forall deletes (at ?z ?x) while reading package and in: nothing to skip.
  fs::path dir = fs::path(CHOP_SHARED_DIR) / "conformance" / "jshop2" / "forall";
  if (!fs::exists(dir)) CHOP_SKIP() << "shared examples not found at " << dir;
  RunResult r = run_chop({"check", (dir / "domain.jshop").string(), (dir / "problem.jshop").string()}, "compat-shared-forall");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.err, "JSHOP2 1.0.3 plans this differently"), 0u) << r.err;
}

TEST(Jshop2CompatTool, SharedFreecellWarnsAtItsFourForallsAndCompatPrintsJshop2sPlan) {
  // freecell's forall delete lists delete 'forbidden' atoms while reading 'forbidden'.
  fs::path dir = fs::path(CHOP_SHARED_DIR) / "conformance" / "jshop2" / "freecell";
  if (!fs::exists(dir)) CHOP_SKIP() << "shared examples not found at " << dir;
  std::vector<std::string> args{"plan", (dir / "domain.jshop").string(), (dir / "problem.jshop").string(), "--plugin", CHOP_TEST_PLUGIN};
  RunResult r = run_chop(args, "compat-freecell");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.err, "warning: JSHOP2 1.0.3 plans this differently: this forall deletes 'forbidden' atoms"), 4u) << r.err;
  std::string expected = read_text(dir / "problem.first.expected");
  EXPECT_EQ(r.out, expected);
  args.insert(args.end(), {"--compat", "jshop2"});
  RunResult j = run_chop(args, "compat-freecell-jshop2");
  EXPECT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(j.err, "");
  EXPECT_EQ(j.out, expected);
}

TEST(Jshop2CompatApi, PlanOptionsCompatAndWarnings) {
  Session s;
  s.load_domain_text("domain.jshop", kServeDomain);
  s.load_problem_text("problem.jshop", kServeProblem);
  auto warnings = s.warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].severity, "warning");
  EXPECT_EQ(warnings[0].line, 3u);
  EXPECT_EQ(warnings[0].column, 29u);
  EXPECT_EQ(warnings[0].rendered, kServeWarning);
  PlanOptions o;
  o.max_plans = 0;
  EXPECT_EQ(s.plan(o).plans.size(), 2u);
  o.compat = Compat::JSHOP2;
  PlanResult j = s.plan(o);
  ASSERT_EQ(j.plans.size(), 1u);
  EXPECT_EQ(j.plans[0].actions, (std::vector<std::string>{"(!fetch cup)", "(!fetch plate)"}));
}

// A task no operator or method takes, section 3 of docs/jshop2-compat.md: (!a) called
// with no argument, and (fly) requested, a task the domain names but does not define.
// JSHOP2 1.0.3 plans both as tasks nothing can do; chop rejects them, --compat jshop2
// plans them as JSHOP2 does.
const char* kArityDomain = R"((defdomain arity (
  (:operator (!a ?x) () () ())
  (:method (t) () ((!a)))))
)";
const char* kFlyDomain = R"((defdomain arity (
  (:operator (!a ?x) () () ((flown)))
  (:method (u) () ((fly)))))
)";
const char* kArityProblem = "(defproblem arity-problem arity () ((t)))\n";
const char* kFlyProblem = "(defproblem fly-problem arity () ((fly)))\n";
const char* kUnnamedProblem = "(defproblem swim-problem arity () ((swim)))\n";
const char* kArityError =
    "domain.jshop:3:20: error: expected 1 argument for task '!a', found 0 (JSHOP2 1.0.3 plans it as a task that always fails; "
    "--compat jshop2 plans it so)\n"
    "    (:method (t) () ((!a)))))\n"
    "                     ^\n"
    "  in branch 1\n"
    "  in method 1 of task 't'\n";
const char* kArityWarning =
    "domain.jshop:3:20: warning: expected 1 argument for task '!a', found 0; planned as JSHOP2 1.0.3 plans it, as a task that "
    "always fails (--compat jshop2)\n"
    "    (:method (t) () ((!a)))))\n"
    "                     ^\n"
    "  in branch 1\n"
    "  in method 1 of task 't'\n";
const char* kNoPlans = "\n0 plan(s) were found:\n\n\n";

TEST(Jshop2CompatTool, ATaskNothingTakesIsRejectedAndUnderCompatPlannedAsJshop2Plans) {
  Written w = write_files("compat-arity", kArityDomain, kArityProblem);
  for (const char* command : {"check", "plan"}) {
    RunResult r = run_chop({command, w.domain.string(), w.problem.string()}, std::string("compat-arity-") + command);
    EXPECT_EQ(r.exit_code, 20) << command << ": " << r.err;
    EXPECT_EQ(r.out, "") << command;
    EXPECT_EQ(r.err, with_dir(kArityError, w.domain)) << command;
  }
  // JSHOP2 1.0.3's output, byte for byte on stdout; the warning on stderr.
  RunResult j = run_chop({"plan", w.domain.string(), w.problem.string(), "--compat", "jshop2"}, "compat-arity-jshop2");
  EXPECT_EQ(j.exit_code, 1) << j.err;
  EXPECT_EQ(j.out, kNoPlans);
  EXPECT_EQ(j.err, with_dir(kArityWarning, w.domain));
  RunResult c = run_chop({"check", w.domain.string(), w.problem.string(), "--compat", "jshop2"}, "compat-arity-check-jshop2");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.err, with_dir(kArityWarning, w.domain));
}

TEST(Jshop2CompatTool, AProblemTaskTheDomainNamesButDoesNotDefineIsPlannedUnderCompat) {
  Written w = write_files("compat-fly", kFlyDomain, kFlyProblem);
  RunResult r = run_chop({"plan", w.domain.string(), w.problem.string()}, "compat-fly-chop");
  EXPECT_EQ(r.exit_code, 20) << r.err;
  EXPECT_NE(r.err.find("problem.jshop:1:35: error: unknown task 'fly': no method has this name (JSHOP2 1.0.3 plans it as a task that "
                       "always fails; --compat jshop2 plans it so)"),
            std::string::npos)
      << r.err;
  RunResult j = run_chop({"plan", w.domain.string(), w.problem.string(), "--compat", "jshop2"}, "compat-fly-jshop2");
  EXPECT_EQ(j.exit_code, 1) << j.err;
  EXPECT_EQ(j.out, kNoPlans);
  EXPECT_NE(j.err.find("warning: unknown task 'fly': no method has this name; planned as JSHOP2 1.0.3 plans it"), std::string::npos) << j.err;
}

TEST(Jshop2CompatTool, AProblemTaskTheDomainNeverNamesIsRejectedEitherWay) {
  Written w = write_files("compat-swim", kFlyDomain, kUnnamedProblem);
  for (const char* compat : {"chop", "jshop2"}) {
    RunResult r = run_chop({"plan", w.domain.string(), w.problem.string(), "--compat", compat}, std::string("compat-swim-") + compat);
    EXPECT_EQ(r.exit_code, 20) << compat << ": " << r.err;
    EXPECT_EQ(r.out, "") << compat;
    EXPECT_NE(r.err.find("problem.jshop:1:36: error: unknown task 'swim': no method has this name (JSHOP2 1.0.3 stops with an "
                         "ArrayIndexOutOfBoundsException when its search reaches it)"),
              std::string::npos)
        << compat << ": " << r.err;
  }
}

TEST(Jshop2CompatApi, ATaskNothingTakesThrowsUnlessPlannedAsJshop2) {
  Session s;
  s.load_domain_text("domain.jshop", kArityDomain);
  s.load_problem_text("problem.jshop", kArityProblem);
  try {
    s.plan();
    ADD_FAILURE() << "planned";
  } catch (const Error& e) {
    EXPECT_EQ(e.diagnostic().rendered, kArityError);
    EXPECT_EQ(e.diagnostic().line, 3u);
    EXPECT_EQ(e.diagnostic().column, 20u);
  }
  PlanOptions o;
  o.compat = Compat::JSHOP2;
  PlanResult j = s.plan(o);
  EXPECT_TRUE(j.plans.empty());
  EXPECT_EQ(j.status, Status::COMPLETE);
}

}  // namespace
}  // namespace chop::test
