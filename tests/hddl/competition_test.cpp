// The competition's rules on chop's own HDDL corpus (tests/hddl/competition): names
// written as declared in every output, `chop validate` as strict as the competition's
// verifier (and as lenient, with --lenient), method preconditions read where HDDL reads
// them, no "no plan" that is not a proof, and the memory limit. The verifier's own
// verdict on each plan file here was taken with pandaPIparser `-C --verify` (and
// `--lenient`); the tests assert chop's, which must agree.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lang/terms.h"

namespace chop {
namespace {

namespace fs = std::filesystem;
const fs::path kCorpus = fs::path(CHOP_SOURCE_DIR) / "tests/hddl/competition";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ToolRun {
  int code = -1;
  std::string out, err;
};

// Runs the chop tool in the corpus folder (file names stay short in messages).
ToolRun chop(const std::string& args, const std::string& tag) {
  const fs::path dir = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("competition-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = "cd " + kCorpus.string() + " && " + CHOP_TOOL + " " + args + " > " + (dir / "out").string() + " 2> " + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  return r;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// ---- names as written -------------------------------------------------------------------

const char* const kCapsPlan =
    "==>\n0 Drive-Truck Truck-1 Depot GroundStation2\nroot 1\n1 Deliver Truck-1 GroundStation2 -> newMethod12 0\n<==\n";

TEST(CompetitionNames, IpcPlanWritesEveryNameAsDeclared) {
  ToolRun r = chop("plan caps-domain.hddl caps-problem.hddl --format ipc", "caps-ipc");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kCapsPlan);
}

TEST(CompetitionNames, MatchingIgnoresCaseAndPrintsTheDeclaredSpelling) {
  // The problem writes `deliver truck-1`, `TRUCK-1`, `depot`, `PLACE`: the same names.
  ToolRun r = chop("plan caps-domain.hddl caps-problem-mixed-case.hddl --format ipc", "caps-mixed");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, kCapsPlan);
}

TEST(CompetitionNames, TextJsonDotAndConversionWriteNamesAsDeclared) {
  ToolRun text = chop("plan caps-domain.hddl caps-problem.hddl", "caps-text");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("\n(!Drive-Truck Truck-1 Depot GroundStation2)\n"), std::string::npos) << text.out;
  ToolRun json = chop("plan caps-domain.hddl caps-problem.hddl --format json", "caps-json");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"name\": \"!Drive-Truck\""), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"GroundStation2\""), std::string::npos) << json.out;
  ToolRun dot = chop("plan caps-domain.hddl caps-problem.hddl --format dot", "caps-dot");
  ASSERT_EQ(dot.code, 0) << dot.err;
  EXPECT_NE(dot.out.find("Deliver Truck-1 GroundStation2"), std::string::npos) << dot.out;
  EXPECT_NE(dot.out.find("newMethod12"), std::string::npos) << dot.out;
  ToolRun jshop2 = chop("convert --to jshop2 caps-domain.hddl caps-problem.hddl", "caps-convert");
  ASSERT_EQ(jshop2.code, 0) << jshop2.err;
  EXPECT_NE(jshop2.out.find("(!Drive-Truck ?t ?a ?b)"), std::string::npos) << jshop2.out;
  EXPECT_NE(jshop2.out.find("newMethod12"), std::string::npos) << jshop2.out;
  EXPECT_NE(jshop2.out.find("(At Truck-1 Depot)"), std::string::npos) << jshop2.out;
}

TEST(CompetitionNames, SymbolTableMatchesCaseInsensitivelyAndKeepsTheFirstSpelling) {
  lang::SymbolTable t;
  t.set_case_insensitive();
  const lang::SymbolId shortname = t.intern("GroundStation2");
  const lang::SymbolId longname = t.intern("US__method_precondition_mMINUS_dconnectMINUS_av");
  const lang::SymbolId tiny = t.intern("At");
  EXPECT_EQ(t.intern("groundstation2"), shortname);
  EXPECT_EQ(t.find("GROUNDSTATION2"), shortname);
  EXPECT_EQ(t.intern("us__method_precondition_mminus_dconnectminus_av"), longname);
  EXPECT_EQ(t.find("at"), tiny);
  EXPECT_EQ(t.name(shortname), "GroundStation2");
  EXPECT_EQ(t.name(longname), "US__method_precondition_mMINUS_dconnectMINUS_av");
  // Enough names to rebuild the index several times: every spelling still finds its own.
  for (int i = 0; i < 5000; ++i) t.intern("Name" + std::to_string(i));
  for (int i = 0; i < 5000; i += 499) EXPECT_EQ(t.name(t.find("NAME" + std::to_string(i))), "Name" + std::to_string(i));
  EXPECT_EQ(t.find("GroundStation2"), shortname);
  // Without the mode (JSHOP2 models), letter case makes another name.
  lang::SymbolTable exact;
  EXPECT_NE(exact.intern("Drive"), exact.intern("drive"));
}

// pandaPIparser: kinds-plan.ipc true in both modes; kinds-type-spelling.ipc (the object
// written as its type is) false strict, true lenient.
TEST(CompetitionNames, AnObjectNamedAsATypeIsWrittenAsTheProblemDeclaresIt) {
  ToolRun r = chop("plan kinds-domain.hddl kinds-problem.hddl --format ipc", "kinds");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, read_text(kCorpus / "kinds-plan.ipc"));
  ToolRun valid = chop("validate kinds-domain.hddl kinds-problem.hddl kinds-plan.ipc", "kinds-valid");
  EXPECT_EQ(valid.code, 0) << valid.out << valid.err;
  ToolRun as_type = chop("validate kinds-domain.hddl kinds-problem.hddl kinds-type-spelling.ipc", "kinds-as-type");
  EXPECT_EQ(as_type.code, 2) << as_type.out << as_type.err;
  EXPECT_EQ(first_line(as_type.out.substr(as_type.out.find('\n') + 1)), "kinds-type-spelling.ipc:2:19: error: object 'WindCondition' is not declared: the problem writes 'windCondition' (names are compared as written; "
            "--lenient ignores letter case and reads '_' as '-')");
  ToolRun lenient = chop("validate --lenient kinds-domain.hddl kinds-problem.hddl kinds-type-spelling.ipc", "kinds-lenient");
  EXPECT_EQ(lenient.code, 0) << lenient.out << lenient.err;
}

// ---- the validator, strict and lenient ------------------------------------------------------

struct ValidateCase {
  const char* plan;
  int strict, lenient;       // chop validate's exit codes (pandaPIparser: 0 true, 2 false)
  const char* strict_error;  // the first line of the strict mode's message ("" when valid)
};

// The plans' verdicts from pandaPIparser: caps-plan, caps-extra-argument true in both
// modes; caps-lower-case, caps-underscores false strict, true lenient; the others false.
const ValidateCase kValidateCases[] = {
    {"caps-extra-argument.ipc", 0, 0, ""},
    {"caps-lower-case.ipc", 2, 0,
     "caps-lower-case.ipc:2:3: error: action 'drive-truck' is not declared: the domain writes 'Drive-Truck' (names are compared as written; "
     "--lenient ignores letter case and reads '_' as '-')"},
    {"caps-underscores.ipc", 2, 0,
     "caps-underscores.ipc:2:3: error: action 'drive_truck' is not declared: the domain writes 'Drive-Truck' (names are compared as written; "
     "--lenient ignores letter case and reads '_' as '-')"},
    {"caps-wrong-type.ipc", 2, 2, "caps-wrong-type.ipc:4:11: error: argument 1 of 'Deliver' must be of type 'Truck', and 'Depot' is not"},
    {"caps-unknown-object.ipc", 2, 2, "caps-unknown-object.ipc:2:29: error: unknown object 'GroundStation3'"},
    {"caps-wrong-method.ipc", 2, 2, "caps-wrong-method.ipc:4:1: error: method 'm-Already-There' has 0 subtasks, the line lists 1"},
};

TEST(CompetitionValidate, StrictAndLenientAsTheCompetitionsVerifier) {
  for (const auto& c : kValidateCases) {
    ToolRun strict = chop(std::string("validate caps-domain.hddl caps-problem.hddl ") + c.plan, "strict");
    EXPECT_EQ(strict.code, c.strict) << c.plan << "\n" << strict.out << strict.err;
    if (c.strict != 0) {
      EXPECT_EQ(strict.out.substr(0, strict.out.find('\n')), "plan: invalid") << c.plan;
      EXPECT_EQ(first_line(strict.out.substr(strict.out.find('\n') + 1)), c.strict_error) << c.plan;
    }
    ToolRun lenient = chop(std::string("validate --lenient caps-domain.hddl caps-problem.hddl ") + c.plan, "lenient");
    EXPECT_EQ(lenient.code, c.lenient) << c.plan << "\n" << lenient.out << lenient.err;
  }
}

TEST(CompetitionValidate, ExtraArgumentsAreIgnoredWithAWarning) {
  ToolRun r = chop("validate caps-domain.hddl caps-problem.hddl caps-extra-argument.ipc", "extra");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(first_line(r.err),
            "caps-extra-argument.ipc:2:44: warning: 'Drive-Truck' takes 3 arguments, the line gives 4; the rest are ignored, as the competition's verifier "
            "ignores them");
}

TEST(CompetitionValidate, LenientNamesAreReportedAsRead) {
  ToolRun r = chop("validate --lenient caps-domain.hddl caps-problem.hddl caps-underscores.ipc", "read-as");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(first_line(r.err), "caps-underscores.ipc:2:3: warning: 'drive_truck' read as 'Drive-Truck' (lenient)");
}

// ---- where a method's precondition must hold ------------------------------------------------

TEST(CompetitionWindow, AnInterleavedPlanWhoseMethodHeldBeforeItsFirstActionIsValid) {
  const fs::path plan = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("courier-" + std::to_string(::getpid()) + ".ipc");
  fs::create_directories(plan.parent_path());
  ToolRun p = chop("plan courier-domain.hddl courier-problem.hddl --format ipc -o " + plan.string(), "courier");
  ASSERT_EQ(p.code, 0) << p.err;
  // b's action opens the door before a's first action: a's method (door closed) holds
  // where a was decomposed, not just before a's action.
  EXPECT_EQ(read_text(plan),
            "==>\n0 open-door b\n1 hand-over a\nroot 3 2\n2 deliver a -> m-deliver-closed 4 1\n3 deliver b -> m-open 0\n4 check a -> m-check\n<==\n");
  ToolRun v = chop("validate courier-domain.hddl courier-problem.hddl " + plan.string(), "courier-validate");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_EQ(v.out, "plan: valid (2 actions, 3 decompositions)\n");
}

TEST(CompetitionWindow, APreconditionThatHoldsNowhereInItsWindowIsNamed) {
  // b's delivery is ordered first, so a's may start only once the door is open.
  ToolRun v = chop("validate courier-domain.hddl courier-problem-ordered.hddl courier-ordered-late.ipc", "late");
  EXPECT_EQ(v.code, 2) << v.out << v.err;
  EXPECT_EQ(v.out,
            "plan: invalid\n"
            "courier-ordered-late.ipc:5:1: error: the precondition of method 'm-deliver-closed' holds at no point where task 2 may start: from after action 0 "
            "on, before action 1\n"
            "  2 deliver a -> m-deliver-closed 4 1\n"
            "  ^\n");
}

// ---- no plan: a proof, or said not to be one --------------------------------------------------

TEST(CompetitionNoPlan, AFinishedCompleteSearchIsAProof) {
  ToolRun r = chop("plan courier-domain.hddl courier-problem-ordered.hddl", "proof");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(CompetitionNoPlan, ShopOrderInAPartialOrderIsNotAProof) {
  ToolRun r = chop("plan interleave-domain.hddl interleave-problem.hddl --stats", "scope");
  EXPECT_EQ(r.code, 13) << r.err;
  EXPECT_NE(r.err.find("scope-limited choices: 1\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("chop: no plan found, but the search was not complete, so a plan may exist:\n"
                       "  1 choice after a decomposition was limited to its subtasks (SHOP2's order)"),
            std::string::npos)
      << r.err;
  // The plan HDDL allows, which the competition's verifier accepts too.
  ToolRun v = chop("validate interleave-domain.hddl interleave-problem.hddl interleave-plan.ipc", "scope-validate");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
}

TEST(CompetitionNoPlan, TheTaskRepeatRuleIsNotAProofAndALimitSearchesAgain) {
  ToolRun r = chop("plan repeat-domain.hddl repeat-problem.hddl --stats", "repeat");
  EXPECT_EQ(r.code, 13) << r.err;
  EXPECT_NE(r.err.find("task repeats pruned: 1\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  the task-repeat rule of --loop-detection tasks cut 1 decomposition (it can lose plans)"), std::string::npos) << r.err;
  ToolRun again = chop("plan repeat-domain.hddl repeat-problem.hddl --format ipc --time-limit 30 --stats", "repeat-again");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.out, "==>\n0 base\n1 extra\n2 check\nroot 3 2\n3 job -> m-again 4 1\n4 job -> m-base 0\n<==\n");
  EXPECT_NE(again.err.find("searches again without the task-repeat rule: 1\n"), std::string::npos) << again.err;
  ToolRun visited = chop("plan repeat-domain.hddl repeat-problem.hddl --loop-detection visited", "repeat-visited");
  EXPECT_EQ(visited.code, 0) << visited.err;
}

// ---- memory -------------------------------------------------------------------------------------

// The "peak memory: X MiB" of a --stats report.
double peak_mib(const ToolRun& r) {
  const auto at = r.err.find("peak memory: ");
  return at == std::string::npos ? -1.0 : std::stod(r.err.substr(at + 13));
}

TEST(CompetitionMemory, ALimitStopsTheSearchCleanlyWithItsStatistics) {
  // The limit is 16 MiB above what the process holds for a small problem (a sanitizer
  // build starts far larger than a release build).
  ToolRun small = chop("plan caps-domain.hddl caps-problem.hddl --stats", "memory-base");
  ASSERT_EQ(small.code, 0) << small.err;
  ASSERT_GT(peak_mib(small), 0.0) << small.err;
  const int limit = static_cast<int>(peak_mib(small)) + 16;
  // Loop detection of states seen before, without the HDDL repeat rules (which would cut
  // this search short): each of the 4 million states keeps a key.
  ToolRun r = chop("plan bits-domain.hddl bits-problem.hddl --stats --loop-detection visited --memory-limit " + std::to_string(limit), "memory");
  EXPECT_EQ(r.code, 14) << r.err;
  EXPECT_NE(r.err.find("chop: memory limit reached (" + std::to_string(limit) + " MiB; --memory-limit)\n"), std::string::npos) << r.err;
  EXPECT_GT(peak_mib(r), 0.0) << r.err;
  // Resident memory is read every few milliseconds: the peak may pass the limit by what
  // the search allocates between two readings (0.5 MiB seen in the sanitizer build).
  EXPECT_LE(peak_mib(r), limit + 4) << r.err;
  EXPECT_NE(r.err.find("nodes: "), std::string::npos) << r.err;
}

}  // namespace
}  // namespace chop
