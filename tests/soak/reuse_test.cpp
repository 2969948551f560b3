// The planner keeps its state from one plan_part() call to the next (state/reusable_state.h).
// On generated domains (axioms, forall effects, protections, :sort-by, calls), a planner
// that keeps its state, asked to plan again and again from states a few actions apart
// (each plan's final state, the initial one with an atom gone, a shuffle of it), must give
// exactly what a planner that builds every state afresh gives: plans, their final
// states, status and search statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "diag/diagnostic.h"
#include "generator.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "search/planner.h"

namespace chop::soak {
namespace {

// Appended piece by piece: `" " + std::string` trips g++ 12's -Wrestrict.
std::string outcome(const lang::Model& model, const search::SearchResult& r) {
  std::string s = std::to_string(static_cast<int>(r.status));
  for (uint64_t n : {r.stats.nodes, r.stats.satisfier_checks, r.stats.backtracks}) {
    s += ' ';
    s += std::to_string(n);
  }
  s += '\n';
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    for (const auto& step : r.plans[i].steps) {
      s += lang::term_text(*model.terms, step.action);
      s += ' ';
    }
    s += "\n final:";
    if (i < r.final_states.size())
      for (lang::TermId a : r.final_states[i]) {
        s += ' ';
        s += lang::term_text(*model.terms, a);
      }
    s += '\n';
  }
  return s;
}

TEST(KeptState, PlansAsAFreshStateOnGeneratedDomains) {
  logic::FunctionTable functions;
  uint64_t compared = 0, with_plans = 0;
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    Generated g = generate(seed);
    lang::Model model;
    diag::DiagnosticSink sink;
    try {
      lang::load_domain_text(model, "soak-domain.jshop", g.domain, sink);
      lang::load_problem_text(model, "soak-problem.jshop", g.problem, sink);
    } catch (const diag::InputError&) {
      continue;
    }
    const lang::ProblemPart& part = model.problems.front().parts.front();
    search::Planner kept(model, functions), fresh(model, functions);
    fresh.reuse_state(false);
    search::SearchLimits l;
    l.node_limit = 1000;
    l.max_depth = 60;
    l.max_plans = 2;
    l.keep_final_states = true;
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::vector<lang::TermId> atoms = part.atoms;
    for (int call = 0; call < 8; ++call) {
      // Loop detection and graph search on every other call: they key the state from
      // the atoms held (graph search asks for one plan).
      l.loop_detection = call % 2 == 1;
      l.prune_visited = call % 2 == 1;
      l.max_plans = call % 2 == 1 ? 1 : 2;
      l.strategy = call % 4 == 3 ? search::SearchStrategy::ITERATIVE_DEEPENING : search::SearchStrategy::DEPTH_FIRST;
      std::string a, b;
      try {
        a = outcome(model, kept.plan_part(atoms, part.tasks, l));
      } catch (const search::PlanningError& e) {
        a = "error: ";
        a += e.what();
      }
      try {
        b = outcome(model, fresh.plan_part(atoms, part.tasks, l));
      } catch (const search::PlanningError& e) {
        b = "error: ";
        b += e.what();
      }
      ASSERT_EQ(a, b) << "seed " << seed << " call " << call << "\n" << g.domain << g.problem;
      ++compared;
      // The next state: the first plan's final state, or the initial one changed.
      search::SearchResult r = fresh.plan_part(atoms, part.tasks, l);
      if (!r.final_states.empty() && call % 3 != 2) {
        atoms = r.final_states.front();
        ++with_plans;
      } else if (!atoms.empty() && rng() % 2) {
        atoms.erase(atoms.begin() + static_cast<long>(rng() % atoms.size()));
      } else {
        std::shuffle(atoms.begin(), atoms.end(), rng);
      }
    }
  }
  EXPECT_GT(compared, 400u);
  EXPECT_GT(with_plans, 60u);  // the sequences did follow plans, not only shuffles
  std::printf("%llu calls compared, %llu from a plan's final state\n", static_cast<unsigned long long>(compared), static_cast<unsigned long long>(with_plans));
}

// A plan_part() called from on_plan while the kept state is in use (plans streamed, not
// kept) builds its own state: the outer search goes on unharmed, the inner plans as fresh.
TEST(KeptState, CallFromOnPlanBuildsItsOwn) {
  logic::FunctionTable functions;
  uint64_t inner_calls = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    Generated g = generate(seed);
    lang::Model model;
    diag::DiagnosticSink sink;
    try {
      lang::load_domain_text(model, "soak-domain.jshop", g.domain, sink);
      lang::load_problem_text(model, "soak-problem.jshop", g.problem, sink);
    } catch (const diag::InputError&) {
      continue;
    }
    const lang::ProblemPart& part = model.problems.front().parts.front();
    search::SearchLimits l;
    l.node_limit = 1000;
    l.max_depth = 60;
    l.max_plans = 3;
    l.keep_plans = false;
    search::SearchLimits inner = l;
    inner.keep_plans = true;
    inner.keep_final_states = true;
    std::vector<lang::TermId> shuffled = part.atoms;
    std::reverse(shuffled.begin(), shuffled.end());
    search::Planner planner(model, functions), fresh(model, functions);
    fresh.reuse_state(false);
    std::vector<std::string> streamed, streamed_fresh, nested;
    std::string expected;
    try {
      expected = outcome(model, fresh.plan_part(shuffled, part.tasks, inner));
    } catch (const search::PlanningError&) {
      continue;
    }
    bool inside = false;  // on_plan sees the inner call's plans too
    planner.on_plan = [&](const search::Plan& p) {
      if (inside) return true;
      streamed.push_back(std::to_string(p.steps.size()));
      inside = true;
      nested.push_back(outcome(model, planner.plan_part(shuffled, part.tasks, inner)));
      inside = false;
      ++inner_calls;
      return true;
    };
    fresh.on_plan = [&](const search::Plan& p) {
      streamed_fresh.push_back(std::to_string(p.steps.size()));
      return true;
    };
    try {
      planner.plan_part(part.atoms, part.tasks, l);
      fresh.plan_part(part.atoms, part.tasks, l);
    } catch (const search::PlanningError&) {
      continue;
    }
    ASSERT_EQ(streamed, streamed_fresh) << "seed " << seed;
    for (const std::string& n : nested) ASSERT_EQ(n, expected) << "seed " << seed;
  }
  EXPECT_GT(inner_calls, 20u);
}

}  // namespace
}  // namespace chop::soak
