#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "diag/diagnostic.h"
#include "io/ipc_reader.h"
#include "io/ipc_writer.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "logic/functions.h"
#include "search/decomposition_check.h"
#include "search/planner.h"
#include "support/skip.h"

namespace chop {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = CHOP_SOURCE_DIR;
const fs::path kShared = CHOP_SHARED_DIR;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The first error of a domain (and problem) text: "file:line:col: message", or "".
std::string first_error(const fs::path& domain, const fs::path* problem) {
  lang::Model model;
  diag::DiagnosticSink sink;
  try {
    lang::load_domain_text(model, domain.filename().string(), read_text(domain), sink);
    if (problem) lang::load_problem_text(model, problem->filename().string(), read_text(*problem), sink);
  } catch (const diag::InputError& e) {
    return e.diagnostic().pos.to_string() + ": " + e.diagnostic().message;
  }
  return "";
}

struct RejectCase {
  const char* file;
  bool problem;  // a problem of reject/base_domain.hddl
  const char* expected;
};

const RejectCase kRejects[] = {
    {"d_action_twice.hddl", false, "d_action_twice.hddl:12:12: action 'drive' is defined twice"},
    {"d_dash_without_type.hddl", false, "d_dash_without_type.hddl:3:34: expected a type after '-', found ')'"},
    {"d_duplicate_subtask_id.hddl", false, "d_duplicate_subtask_id.hddl:10:43: duplicate subtask id 't1'"},
    {"d_forall_missing_body.hddl", false, "d_forall_missing_body.hddl:9:20: expected a variable list and a logical expression after 'forall', found 1"},
    {"d_functions.hddl", false, "d_functions.hddl:5:4: ':functions' (numeric fluents) is not supported"},
    {"d_method_task_is_action.hddl", false, "d_method_task_is_action.hddl:8:12: expected a compound task, found action 'drive'"},
    {"d_method_twice.hddl", false, "d_method_twice.hddl:11:12: method 'm-go' is defined twice"},
    {"d_method_unknown_keyword.hddl", false, "d_method_unknown_keyword.hddl:9:5: expected ':parameters', ':task', ':precondition', ':subtasks', ':ordered-subtasks', ':ordering' or ':constraints', found keyword ':effect'"},
    {"d_method_without_task.hddl", false, "d_method_without_task.hddl:9:39: expected ':task' and the task this method decomposes, found ')'"},
    {"d_missing_name.hddl", false, "d_missing_name.hddl:1:16: expected a domain name, found ')'"},
    {"d_not_define.hddl", false, "d_not_define.hddl:1:1: expected '(defdomain ...)', found a list starting with symbol 'defin'"},
    {"d_not_two_args.hddl", false, "d_not_two_args.hddl:14:19: expected 1 atom after 'not', found 2"},
    {"d_numeric_effect.hddl", false, "d_numeric_effect.hddl:14:51: numeric effect 'increase' is not supported (HDDL actions have no costs in chop)"},
    {"d_ordering_cycle.hddl", false, "d_ordering_cycle.hddl:11:15: the ordering constraints form a cycle"},
    {"d_ordering_self.hddl", false, "d_ordering_self.hddl:11:18: subtask 't1' cannot precede itself"},
    {"d_ordering_unknown_id.hddl", false, "d_ordering_unknown_id.hddl:11:26: unknown subtask id 't2'"},
    {"d_ordering_with_ordered.hddl", false, "d_ordering_with_ordered.hddl:11:15: ':ordering' with ordered subtasks: the subtasks are ordered already"},
    {"d_parameter_not_variable.hddl", false, "d_parameter_not_variable.hddl:7:18: expected a variable '?name', found symbol 'v'"},
    {"d_parameter_twice.hddl", false, "d_parameter_twice.hddl:7:42: parameter '?p' is declared twice"},
    {"d_predicate_arity.hddl", false, "d_predicate_arity.hddl:9:20: predicate 'at' takes 2 arguments, found 1"},
    {"d_problem_head.hddl", false, "d_problem_head.hddl:1:10: expected 'domain', found symbol 'problem'"},
    {"d_subtask_arity.hddl", false, "d_subtask_arity.hddl:10:24: task 'drive' takes 3 arguments, found 2"},
    {"d_task_declared_twice.hddl", false, "d_task_declared_twice.hddl:5:41: task 'go' is declared twice"},
    {"d_two_unsupported.hddl", false, "d_two_unsupported.hddl:2:18: unsupported requirements ':numeric-fluents', ':action-costs' (chop reads HDDL's hierarchy, typing, equality, negative, disjunctive and quantified preconditions and conditional effects)"},
    {"d_unclosed.hddl", false, "d_unclosed.hddl:1:1: expected ')' to close this list, found end of file"},
    {"d_undeclared_variable.hddl", false, "d_undeclared_variable.hddl:10:33: variable '?r' is not declared here (not a parameter, nor bound by 'forall' or 'exists')"},
    {"d_unknown_predicate.hddl", false, "d_unknown_predicate.hddl:9:20: unknown predicate 'near' (not in ':predicates')"},
    {"d_unknown_section.hddl", false, "d_unknown_section.hddl:5:4: expected ':requirements', ':types', ':constants', ':predicates', ':task', ':tasks', ':method' or ':action', found keyword ':axioms'"},
    {"d_unknown_subtask.hddl", false, "d_unknown_subtask.hddl:10:24: unknown task 'fly' (not in ':tasks', nor an action)"},
    {"d_unknown_type.hddl", false, "d_unknown_type.hddl:7:47: unknown type 'city'"},
    {"d_unsupported_requirement.hddl", false, "d_unsupported_requirement.hddl:2:26: unsupported requirement ':durative-actions' (chop reads HDDL's hierarchy, typing, equality, negative, disjunctive and quantified preconditions and conditional effects)"},
    {"d_value_missing.hddl", false, "d_value_missing.hddl:10:22: expected a value after ':ordered-subtasks', found ')'"},
    {"d_when_in_precondition.hddl", false, "d_when_in_precondition.hddl:13:20: expected a logical expression, found 'when' (conditional effects belong in ':effect')"},
    {"p_goal_two.hddl", true, "p_goal_two.hddl:6:4: expected 1 logical expression after ':goal', found 2"},
    {"p_htn_parameters.hddl", true, "p_htn_parameters.hddl:4:21: expected a parameter list '(?x - type ...)', found symbol '?t'"},
    {"p_htn_constraints_without_parameters.hddl", true, "p_htn_constraints_without_parameters.hddl:4:63: ':constraints' in ':htn' without ':parameters': there is nothing to constrain"},
    {"d_task_unknown_keyword.hddl", false, "d_task_unknown_keyword.hddl:5:13: expected ':parameters', found keyword ':params'"},
    {"d_ordering_infix_three.hddl", false, "d_ordering_infix_three.hddl:10:21: expected an ordering constraint '(< id1 id2)', found symbol 't1'"},
    {"p_init_numeric.hddl", true, "p_init_numeric.hddl:5:28: numeric fluents ('=' in ':init') are not supported"},
    {"p_init_unknown_predicate.hddl", true, "p_init_unknown_predicate.hddl:5:11: unknown predicate 'near' (not in ':predicates')"},
    {"p_missing_domain.hddl", true, "p_missing_domain.hddl:4:27: expected '(:domain name)', found ')'"},
    {"p_missing_htn.hddl", true, "p_missing_htn.hddl:4:27: expected the initial task network '(:htn ...)', found ')'"},
    {"p_unknown_object_type.hddl", true, "p_unknown_object_type.hddl:3:40: unknown type 'city'"},
    {"p_unknown_section.hddl", true, "p_unknown_section.hddl:5:4: expected ':domain', ':requirements', ':objects', ':htn', ':init' or ':goal', found keyword ':metric'"},
    {"p_unknown_task.hddl", true, "p_unknown_task.hddl:4:48: unknown task 'run' (not in ':tasks', nor an action)"},
    {"p_variable_in_htn.hddl", true, "p_variable_in_htn.hddl:4:51: variable '?t' is not declared here (not a parameter, nor bound by 'forall' or 'exists')"},
};

TEST(HddlReject, EveryFileGivesItsWholeFirstMessageAndPosition) {
  const fs::path dir = kSource / "tests/hddl/reject";
  const fs::path base = dir / "base_domain.hddl";
  ASSERT_EQ(first_error(base, nullptr), "") << "the base domain must read";
  std::size_t count = 0;
  for (const auto& c : kRejects) {
    fs::path file = dir / c.file;
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(c.problem ? first_error(base, &file) : first_error(file, nullptr), c.expected) << c.file;
    ++count;
  }
  EXPECT_GE(count, 30u);
  // Every file of the corpus is in the table.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".hddl" && e.path().filename() != "base_domain.hddl") ++files;
  EXPECT_EQ(files, count);
}

TEST(HddlReject, RenderedLikeTheJshop2Reader) {
  lang::Model model;
  diag::DiagnosticSink sink;
  const fs::path file = kSource / "tests/hddl/reject/d_unknown_predicate.hddl";
  try {
    lang::load_domain_text(model, "d.hddl", read_text(file), sink);
    FAIL() << "read without an error";
  } catch (const diag::InputError& e) {
    EXPECT_EQ(diag::render(e.diagnostic()),
              "d.hddl:9:20: error: unknown predicate 'near' (not in ':predicates')\n"
              "      :precondition (near ?v ?q)\n"
              "                     ^\n"
              "  in method 'm-go'\n"
              "  in domain 'd'\n");
  }
}

// ---- planning -----------------------------------------------------------------------------
struct Loaded {
  lang::Model model;
  logic::FunctionTable functions;
};

std::unique_ptr<Loaded> load(const fs::path& domain, const fs::path& problem) {
  auto l = std::make_unique<Loaded>();
  diag::DiagnosticSink sink;
  lang::load_domain_file(l->model, domain.string(), sink);
  lang::load_problem_file(l->model, problem.string(), sink);
  return l;
}
std::unique_ptr<Loaded> load_text(const std::string& domain, const std::string& problem) {
  auto l = std::make_unique<Loaded>();
  diag::DiagnosticSink sink;
  lang::load_domain_text(l->model, "domain.hddl", domain, sink);
  lang::load_problem_text(l->model, "problem.hddl", problem, sink);
  return l;
}

search::SearchResult plan(Loaded& l, uint64_t plans) {
  search::Planner planner(l.model, l.functions);
  search::SearchLimits limits;
  limits.max_plans = plans;
  return planner.plan(l.model.problems.front(), limits);
}

std::string actions(const lang::Model& m, const search::Plan& p) {
  std::string out;
  for (const auto& s : p.steps) out += lang::term_text(*m.terms, s.action) + "\n";
  return out;
}

// Writes the plan in the competition's format, reads it back and checks the whole
// decomposition.
void expect_ipc_valid(Loaded& l, const search::Plan& p) {
  auto file = std::make_shared<diag::SourceFile>("plan.ipc", io::ipc_text(l.model, p));
  search::IpcPlan ipc = io::read_ipc_plan(file);
  auto r = search::check_decomposition(l.model, l.model.problems.front(), ipc, l.functions);
  EXPECT_TRUE(r.valid) << diag::render(r.error) << file->text();
}

bool shared_present() {
  if (fs::exists(kShared / "conformance/jshop2")) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true") ADD_FAILURE() << "the shared JSHOP2 examples are missing at " << kShared;
  return false;
}

// An HDDL version plans to the plan chop finds for the JSHOP2 original.
void expect_same_first_plan(const fs::path& hddl_dir, const fs::path& jshop_domain, const fs::path& jshop_problem) {
  auto h = load(hddl_dir / "domain.hddl", hddl_dir / "problem.hddl");
  auto j = load(jshop_domain, jshop_problem);
  auto hr = plan(*h, 1), jr = plan(*j, 1);
  ASSERT_EQ(hr.plans.size(), 1u);
  ASSERT_EQ(jr.plans.size(), 1u);
  EXPECT_EQ(actions(h->model, hr.plans[0]), actions(j->model, jr.plans[0]));
  expect_ipc_valid(*h, hr.plans[0]);
}

TEST(HddlPlans, BasicPlansLikeTheJshop2Example) {
  if (!shared_present()) CHOP_SKIP() << "shared JSHOP2 examples absent";
  const fs::path j = kShared / "conformance/jshop2/basic";
  expect_same_first_plan(kSource / "examples/hddl/basic", j / "domain.jshop", j / "problem.jshop");
}

TEST(HddlPlans, ForallPlansLikeTheJshop2Example) {
  if (!shared_present()) CHOP_SKIP() << "shared JSHOP2 examples absent";
  const fs::path j = kShared / "conformance/jshop2/forall";
  expect_same_first_plan(kSource / "examples/hddl/forall", j / "domain.jshop", j / "problem.jshop");
}

TEST(HddlPlans, HomePlansLikeTheJshop2Home) {
  expect_same_first_plan(kSource / "examples/hddl/home", kSource / "examples/home/domain.jshop", kSource / "examples/home/problem.jshop");
}

std::set<std::string> all_plans(Loaded& l) {
  auto r = plan(l, 0);
  std::set<std::string> out;
  for (const auto& p : r.plans) {
    out.insert(actions(l.model, p));
    expect_ipc_valid(l, p);
  }
  EXPECT_EQ(out.size(), r.plans.size()) << "a plan was found twice";
  return out;
}

TEST(HddlPartialOrder, ErrandsHaveTheThreeOrdersTheConstraintAllows) {
  auto l = load(kSource / "examples/hddl/errands/domain.hddl", kSource / "examples/hddl/errands/problem.hddl");
  std::set<std::string> expected{"(!do shopping)\n(!do post)\n(!do cooking)\n", "(!do shopping)\n(!do cooking)\n(!do post)\n",
                                 "(!do post)\n(!do shopping)\n(!do cooking)\n"};
  EXPECT_EQ(all_plans(*l), expected);
}

// Four visits, a < c and b < d: of the 24 orders, those with a before c and b before d
// (24 / 4 = 6).
const char* kVisits = R"((define (domain visits)
  (:requirements :hierarchy :conditional-effects)
  (:predicates (last ?x) (place ?x))
  (:tasks (tour))
  (:method m-tour :parameters () :task (tour)
    :subtasks (and (ta (visit a)) (tb (visit b)) (tc (visit c)) (td (visit d)))
    :ordering (and (< ta tc) (< tb td)))
  (:action visit :parameters (?x)
    :effect (and (forall (?y) (when (last ?y) (not (last ?y)))) (last ?x))))
)";

TEST(HddlPartialOrder, TwoChainsInterleaveInSixWays) {
  auto l = load_text(kVisits, "(define (problem p) (:domain visits) (:objects a b c d) (:htn :subtasks (tour)) (:init))");
  auto plans = all_plans(*l);
  EXPECT_EQ(plans.size(), 6u);
  for (const auto& p : plans) {
    EXPECT_LT(p.find("(!visit a)"), p.find("(!visit c)")) << p;
    EXPECT_LT(p.find("(!visit b)"), p.find("(!visit d)")) << p;
  }
}

TEST(HddlGoal, PlansWhoseFinalStateFailsTheGoalAreRejected) {
  // The conditional effect keeps one `last` atom (read in the state before the visit);
  // the goal keeps the 3 orders of the 6 that end with d.
  auto l = load_text(kVisits, "(define (problem p) (:domain visits) (:objects a b c d) (:htn :subtasks (tour)) (:init) (:goal (and (last d) (not (last c)))))");
  auto plans = all_plans(*l);
  std::set<std::string> expected{"(!visit a)\n(!visit b)\n(!visit c)\n(!visit d)\n", "(!visit b)\n(!visit a)\n(!visit c)\n(!visit d)\n",
                                 "(!visit a)\n(!visit c)\n(!visit b)\n(!visit d)\n"};
  EXPECT_EQ(plans, expected);
}

TEST(HddlGoal, AGoalNoOrderReachesLeavesNoPlan) {
  auto l = load_text(kVisits, "(define (problem p) (:domain visits) (:objects a b c d) (:htn :subtasks (tour)) (:init) (:goal (last a)))");
  auto r = plan(*l, 0);
  EXPECT_TRUE(r.plans.empty());
  EXPECT_EQ(r.stats.goal_rejections, 6u);
}

TEST(HddlTypes, TypedParametersPickObjectsOfTheirTypeAndSubtypes) {
  const char* domain = R"((define (domain t)
  (:requirements :hierarchy :typing :equality :negative-preconditions)
  (:types truck van - vehicle vehicle place)
  (:predicates (at ?v - vehicle ?p - place))
  (:tasks (move-all ?p - place))
  (:method m :parameters (?p - place ?v - vehicle) :task (move-all ?p)
    :precondition (and (not (at ?v ?p)) (not (= ?v v2)))
    :ordered-subtasks (go ?v ?p))
  (:action go :parameters (?v - vehicle ?p - place) :effect (at ?v ?p))))";
  auto l = load_text(domain, "(define (problem p) (:domain t) (:objects t1 - truck v1 v2 - van home - place x) (:htn :subtasks (move-all home)) (:init))");
  EXPECT_EQ(all_plans(*l), (std::set<std::string>{"(!go t1 home)\n", "(!go v1 home)\n"}));
}

// ---- shapes the competition's files use (written here; theirs cannot be copied) -------------
// `(:task name :parameters ...)` declarations, singular requirement spellings, a
// constant, an object declared under two types, a method without subtasks, a
// left-recursive method, `:ordering` written infix and an empty `:constraints`.
const char* kCourier = R"((define (domain courier)
  (:requirements :typing :hierarchy :method-precondition :existential-precondition :negative-precondition)
  (:types site parcel - thing van)
  (:constants depot - site)
  (:predicates (at ?p - parcel ?s - site) (van-at ?v - van ?s - site) (in ?p - parcel ?v - van) (link ?a ?b - site))
  (:task bring :parameters (?p - parcel ?s - site))
  (:task reach :parameters (?v - van ?s - site))
  (:method m-bring
    :parameters (?p - parcel ?s ?from - site ?v - van)
    :task (bring ?p ?s)
    :precondition (at ?p ?from)
    :ordered-subtasks (and (t1 (reach ?v ?from)) (t2 (load ?p ?v ?from)) (t3 (reach ?v ?s)) (t4 (unload ?p ?v ?s))))
  (:method m-here
    :parameters (?v - van ?s - site)
    :task (reach ?v ?s)
    :precondition (van-at ?v ?s))
  (:method m-via
    :parameters (?v - van ?s ?mid - site)
    :task (reach ?v ?s)
    :precondition (not (van-at ?v ?s))
    :ordered-subtasks (and (reach ?v ?mid) (drive ?v ?mid ?s)))
  (:action drive
    :parameters (?v - van ?a ?b - site)
    :precondition (and (van-at ?v ?a) (link ?a ?b))
    :effect (and (not (van-at ?v ?a)) (van-at ?v ?b)))
  (:action load
    :parameters (?p - parcel ?v - van ?s - site)
    :precondition (and (at ?p ?s) (van-at ?v ?s))
    :effect (and (not (at ?p ?s)) (in ?p ?v)))
  (:action unload
    :parameters (?p - parcel ?v - van ?s - site)
    :precondition (and (in ?p ?v) (van-at ?v ?s))
    :effect (and (not (in ?p ?v)) (at ?p ?s))))
)";

search::SearchResult plan_with_hddl_defaults(Loaded& l) {
  search::Planner planner(l.model, l.functions);
  search::SearchLimits limits;
  limits.max_plans = 1;
  return planner.plan(l.model.problems.front(), search::resolve_search_defaults(limits, l.model));
}

TEST(HddlCompetitionShapes, TaskDeclarationsInfixOrderingAndMethodsWithoutSubtasksPlan) {
  auto l = load_text(kCourier, R"((define (problem p) (:domain courier)
  (:objects b c - site p1 p2 - parcel v1 - van v1 - thing)
  (:htn :parameters () :subtasks (and (t1 (bring p1 c)) (t2 (bring p2 depot))) :ordering (and (t2 < t1)) :constraints ())
  (:init (van-at v1 depot) (at p1 b) (at p2 c) (link depot b) (link b c) (link c depot))))");
  auto r = plan_with_hddl_defaults(*l);
  ASSERT_EQ(r.plans.size(), 1u);
  // p2 first (t2 < t1): to c by b, back to the depot; then p1 from b to c.
  EXPECT_EQ(actions(l->model, r.plans[0]),
            "(!drive v1 depot b)\n(!drive v1 b c)\n(!load p2 v1 c)\n(!drive v1 c depot)\n(!unload p2 v1 depot)\n"
            "(!drive v1 depot b)\n(!load p1 v1 b)\n(!drive v1 b c)\n(!unload p1 v1 c)\n");
  expect_ipc_valid(*l, r.plans[0]);
}

TEST(HddlCompetitionShapes, HtnParametersAreBoundLikeAMethodsAndConstrained) {
  // The initial network's ?s is any site but the depot and b: c. It plans as the
  // competition's artificial `__top` task, which the IPC plan shows and validate accepts.
  auto l = load_text(kCourier, R"((define (problem p) (:domain courier)
  (:objects b c - site p1 - parcel v1 - van)
  (:htn :parameters (?s - site) :ordered-subtasks (and (t1 (bring p1 ?s))) :constraints (and (not (= ?s depot)) (not (= ?s b))))
  (:init (van-at v1 b) (at p1 b) (link b c))))");
  auto r = plan_with_hddl_defaults(*l);
  ASSERT_EQ(r.plans.size(), 1u);
  EXPECT_EQ(actions(l->model, r.plans[0]), "(!load p1 v1 b)\n(!drive v1 b c)\n(!unload p1 v1 c)\n");
  const std::string ipc = io::ipc_text(l->model, r.plans[0]);
  EXPECT_NE(ipc.find(" __top -> __top_method "), std::string::npos) << ipc;
  expect_ipc_valid(*l, r.plans[0]);
}

TEST(HddlCompetitionShapes, HtnParametersWithNoBindingLeaveNoPlan) {
  auto l = load_text(kCourier, R"((define (problem p) (:domain courier)
  (:objects b - site p1 - parcel v1 - van)
  (:htn :parameters (?s - site) :ordered-subtasks (bring p1 ?s) :constraints (and (not (= ?s depot)) (not (= ?s b))))
  (:init (van-at v1 b) (at p1 b))))");
  EXPECT_TRUE(plan_with_hddl_defaults(*l).plans.empty());
}

// A method that names its camera only in its subtasks, as the competition's Satellite
// does: which camera can see the target is fixed (no action changes `can-see`), while
// `on` is what the first subtask makes true.
const char* kCameras = R"((define (domain cameras) (:requirements :typing)
  (:types camera target)
  (:predicates (can-see ?c - camera ?t - target) (on ?c - camera) (shot ?t - target))
  (:task shoot :parameters (?t - target))
  (:method m-shoot :parameters (?t - target ?c - camera) :task (shoot ?t)
    :ordered-subtasks (and (switch-on ?c) (snap ?c ?t)))
  (:action switch-on :parameters (?c - camera) :effect (on ?c))
  (:action snap :parameters (?c - camera ?t - target) :precondition (and (on ?c) (can-see ?c ?t)) :effect (shot ?t))))";

std::string cameras_problem(int cameras, const std::string& seeing) {
  std::string objects;
  for (int k = 1; k <= cameras; ++k) objects += " c" + std::to_string(k);
  std::string init;
  std::istringstream in(seeing);
  for (std::string c; in >> c;) init += " (can-see " + c + " t)";
  return "(define (problem p) (:domain cameras) (:objects" + objects + " - camera t - target) (:htn :subtasks (shoot t)) (:init" + init + "))";
}

TEST(HddlStaticPreconditions, ASubtaskOnlyParameterIsBoundByTheActionsFixedPrecondition) {
  // The camera that can see the target is tried first, however many others there are:
  // the search does the same work with 3 cameras as with 40.
  auto few = load_text(kCameras, cameras_problem(3, "c3"));
  auto many = load_text(kCameras, cameras_problem(40, "c40"));
  auto rf = plan_with_hddl_defaults(*few), rm = plan_with_hddl_defaults(*many);
  ASSERT_EQ(rf.plans.size(), 1u);
  ASSERT_EQ(rm.plans.size(), 1u);
  EXPECT_EQ(actions(few->model, rf.plans[0]), "(!switch-on c3)\n(!snap c3 t)\n");
  EXPECT_EQ(actions(many->model, rm.plans[0]), "(!switch-on c40)\n(!snap c40 t)\n");
  EXPECT_EQ(rf.stats.nodes, rm.stats.nodes);
  expect_ipc_valid(*many, rm.plans[0]);
}

TEST(HddlStaticPreconditions, NoPlanIsLostAndAChangedPredicateIsNotPulledUp) {
  // Two cameras see the target: two plans. `(on ?c)` holds only after switch-on, so it
  // must stay at the action (pulled up to the method it would leave no plan).
  auto l = load_text(kCameras, cameras_problem(5, "c2 c4"));
  EXPECT_EQ(all_plans(*l), (std::set<std::string>{"(!switch-on c2)\n(!snap c2 t)\n", "(!switch-on c4)\n(!snap c4 t)\n"}));
}

// The first action of an ordered method runs in the state its precondition is read
// in: its precondition on `on`, which actions change, binds the lamp (Towers' move).
const char* kLamps = R"((define (domain lamps) (:requirements :typing :negative-preconditions)
  (:types lamp)
  (:predicates (on ?l - lamp) (logged ?l - lamp))
  (:task turn-one-off :parameters ())
  (:method m-off :parameters (?l - lamp) :task (turn-one-off) :ordered-subtasks (and (switch-off ?l) (note ?l)))
  (:action switch-off :parameters (?l - lamp) :precondition (on ?l) :effect (not (on ?l)))
  (:action note :parameters (?l - lamp) :precondition (not (on ?l)) :effect (logged ?l))))";

std::string lamps_problem(int lamps) {
  std::string objects;
  for (int k = 1; k <= lamps; ++k) objects += " l" + std::to_string(k);
  return "(define (problem p) (:domain lamps) (:objects" + objects + " - lamp) (:htn :subtasks (turn-one-off)) (:init (on l" + std::to_string(lamps) + ")))";
}

TEST(HddlStaticPreconditions, TheFirstActionsWholePreconditionBindsTheMethodsParameters) {
  auto few = load_text(kLamps, lamps_problem(2));
  auto many = load_text(kLamps, lamps_problem(30));
  auto rf = plan_with_hddl_defaults(*few), rm = plan_with_hddl_defaults(*many);
  ASSERT_EQ(rf.plans.size(), 1u);
  ASSERT_EQ(rm.plans.size(), 1u);
  EXPECT_EQ(actions(many->model, rm.plans[0]), "(!switch-off l30)\n(!note l30)\n");
  EXPECT_EQ(rf.stats.nodes, rm.stats.nodes);
  expect_ipc_valid(*many, rm.plans[0]);
}

// ---- the competition's plan format --------------------------------------------------------
TEST(HddlIpc, WritesTheCompetitionFormat) {
  auto l = load(kSource / "examples/hddl/errands/domain.hddl", kSource / "examples/hddl/errands/problem.hddl");
  auto r = plan(*l, 1);
  ASSERT_EQ(r.plans.size(), 1u);
  EXPECT_EQ(io::ipc_text(l->model, r.plans[0]),
            "==>\n0 do shopping\n1 do post\n2 do cooking\nroot 3\n3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-run 2\n<==\n");
}

std::string ipc_error(Loaded& l, const std::string& text) {
  auto file = std::make_shared<diag::SourceFile>("plan.ipc", text);
  try {
    search::IpcPlan ipc = io::read_ipc_plan(file);
    auto r = search::check_decomposition(l.model, l.model.problems.front(), ipc, l.functions);
    return r.valid ? "" : r.error.pos.to_string() + ": " + r.error.message;
  } catch (const diag::InputError& e) {
    return e.diagnostic().pos.to_string() + ": " + e.diagnostic().message;
  }
}

TEST(HddlIpc, NamesTheFirstBadLine) {
  auto l = load(kSource / "examples/hddl/errands/domain.hddl", kSource / "examples/hddl/errands/problem.hddl");
  const std::string head = "==>\n0 do shopping\n1 do post\n2 do cooking\nroot 3\n";
  const std::string good = head + "3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-run 2\n<==\n";
  EXPECT_EQ(ipc_error(*l, good), "");
  // Any listing of a partial order's subtasks that its constraints allow will do; one
  // that lists cooking before shopping does not (the competition's verifier's rule).
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 5 4 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-run 2\n<==\n"), "");
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 6 4 5\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-run 2\n<==\n"),
            "plan.ipc:6:1: the subtasks listed do not match those of method 'm-day' (their tasks, the order they are listed in, or the order of their actions)");
  // Cooking before shopping breaks the method's ordering.
  EXPECT_EQ(ipc_error(*l, "==>\n0 do cooking\n1 do post\n2 do shopping\nroot 3\n3 day -> m-day 4 5 6\n4 run shopping -> m-run 2\n5 run post -> m-run 1\n6 run cooking -> m-run 0\n<==\n"),
            "plan.ipc:6:1: the subtasks listed do not match those of method 'm-day' (their tasks, the order they are listed in, or the order of their actions)");
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-day 2\n<==\n"),
            "plan.ipc:9:18: method 'm-day' decomposes task 'day', not 'run'");
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n6 run cooking -> m-walk 2\n<==\n"),
            "plan.ipc:9:18: unknown method 'm-walk' of task 'run'");
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 1\n<==\n"),
            "plan.ipc:6:1: task id 6 is not defined by any line");
  EXPECT_EQ(ipc_error(*l, head + "3 day -> m-day 4 5 6\n4 run shopping -> m-run 0\n5 run post -> m-run 0\n6 run cooking -> m-run 2\n<==\n"),
            "plan.ipc:8:1: task 0 is listed as a subtask more than once");
  EXPECT_EQ(ipc_error(*l, "==>\n0 do shopping\nx do post\n"), "plan.ipc:3:1: expected a task id (a number), 'root' or '<==', found 'x'");
  EXPECT_EQ(ipc_error(*l, "==>\n0 do shopping\n"), "plan.ipc:3:1: expected a 'root' line after the actions, found end of file");
}

TEST(HddlIpc, TheGoalIsChecked) {
  auto l = load_text(kVisits, "(define (problem p) (:domain visits) (:objects a b c d) (:htn :subtasks (tour)) (:init) (:goal (last d)))");
  const std::string decompositions = "root 4\n4 tour -> m-tour 0 1 2 3\n<==\n";
  EXPECT_EQ(ipc_error(*l, "==>\n0 visit a\n1 visit b\n2 visit c\n3 visit d\n" + decompositions), "");
  EXPECT_EQ(ipc_error(*l, "==>\n0 visit b\n1 visit d\n2 visit a\n3 visit c\n" + decompositions), "plan.ipc:8:1: the final state does not satisfy the problem's :goal");
}

// ---- the chop tool ---------------------------------------------------------------------------
struct ToolRun {
  int code = -1;
  std::string out, err;
};

ToolRun run_chop(const std::string& args, const std::string& tag) {
  const fs::path dir = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("hddl-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string(CHOP_TOOL) + " " + args + " > " + (dir / "out").string() + " 2> " + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "out");
  r.err = read_text(dir / "err");
  return r;
}

TEST(HddlTool, PlanInIpcFormatThenValidate) {
  const std::string ex = (kSource / "examples/hddl/home").string();
  const fs::path plan_file = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("home-" + std::to_string(::getpid()) + ".ipc");
  fs::create_directories(plan_file.parent_path());
  ToolRun p = run_chop("plan " + ex + "/domain.hddl " + ex + "/problem.hddl --format ipc -o " + plan_file.string(), "plan");
  ASSERT_EQ(p.code, 0) << p.err;
  ToolRun v = run_chop("validate " + ex + "/domain.hddl " + ex + "/problem.hddl " + plan_file.string(), "validate");
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_EQ(v.out, "plan: valid (19 actions, 19 decompositions)\n");
}

TEST(HddlTool, ConvertedHomePlansTheSamePlanAsJshop2) {
  const std::string ex = (kSource / "examples/hddl/home").string();
  const fs::path out = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("converted-home-" + std::to_string(::getpid()));
  ToolRun c = run_chop("convert --to jshop2 " + ex + "/domain.hddl " + ex + "/problem.hddl -o " + out.string(), "convert");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(read_text(out / "domain.jshop").rfind("(defdomain flat", 0), 0u);
  auto h = load(kSource / "examples/hddl/home/domain.hddl", kSource / "examples/hddl/home/problem.hddl");
  auto j = load(out / "domain.jshop", out / "problem.jshop");
  auto hr = plan(*h, 1), jr = plan(*j, 1);
  ASSERT_EQ(hr.plans.size(), 1u);
  ASSERT_EQ(jr.plans.size(), 1u);
  EXPECT_EQ(actions(j->model, jr.plans[0]), actions(h->model, hr.plans[0]));
}

TEST(HddlTool, ConvertNamesWhatJshop2CannotSay) {
  const std::string ex = (kSource / "examples/hddl/errands").string();
  ToolRun c = run_chop("convert --to jshop2 " + ex + "/domain.hddl " + ex + "/problem.hddl", "convert-bad");
  EXPECT_EQ(c.code, 20);
  EXPECT_EQ(c.out, "");
  EXPECT_EQ(c.err, ex + "/domain.hddl:10:3: error: method 'm-day' orders its subtasks partially, which JSHOP2 cannot write (only all or none ordered)\n"
                   "    (:method m-day\n    ^\n" +
                   ex + "/problem.hddl:6:10: error: problem 'one-day' has a ':goal', which JSHOP2 problems cannot state\n"
                   "    (:goal (and (done post) (done cooking))))\n           ^\n");
}

// JSHOP2 examples written as HDDL by `chop convert --to hddl` plan to the same plan.
void expect_converted_to_hddl_plans_the_same(const std::string& example) {
  const fs::path j = kShared / "conformance/jshop2" / example;
  const fs::path out = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("to-hddl-" + example + "-" + std::to_string(::getpid()));
  ToolRun c = run_chop("convert --to hddl " + (j / "domain.jshop").string() + " " + (j / "problem.jshop").string() + " -o " + out.string(), "to-hddl");
  ASSERT_EQ(c.code, 0) << c.err;
  expect_same_first_plan(out, j / "domain.jshop", j / "problem.jshop");
}

TEST(HddlTool, Jshop2BasicConvertsToHddlThatPlansTheSame) {
  if (!shared_present()) CHOP_SKIP() << "shared JSHOP2 examples absent";
  expect_converted_to_hddl_plans_the_same("basic");
}

TEST(HddlTool, Jshop2ForallConvertsToHddlThatPlansTheSame) {
  if (!shared_present()) CHOP_SKIP() << "shared JSHOP2 examples absent";
  expect_converted_to_hddl_plans_the_same("forall");
}

TEST(HddlTool, ConvertToHddlNamesEachConstructHddlCannotSay) {
  const fs::path dir = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("to-hddl-bad-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream d(dir / "domain.jshop");
    d << "(defdomain d (\n  (:- (same ?x ?x) nil)\n  (:operator (!go ?x) ((call > ?x 2)) () ((at ?x)))\n"
         "  (:method (trip ?x) (:sort-by ?x ((at ?x))) ((!go ?x)))))\n";
  }
  ToolRun c = run_chop("convert --to hddl " + (dir / "domain.jshop").string(), "to-hddl-bad");
  EXPECT_EQ(c.code, 20);
  const std::string f = (dir / "domain.jshop").string();
  EXPECT_EQ(c.err, f + ":2:3: error: axiom 'same' cannot be written in HDDL\n    (:- (same ?x ?x) nil)\n    ^\n" +
                   f + ":3:24: error: the call to '>' cannot be written in HDDL\n    (:operator (!go ?x) ((call > ?x 2)) () ((at ?x)))\n                         ^\n" +
                   f + ":4:22: error: ':sort-by' cannot be written in HDDL\n    (:method (trip ?x) (:sort-by ?x ((at ?x))) ((!go ?x)))))\n                       ^\n");
}

}  // namespace
}  // namespace chop
