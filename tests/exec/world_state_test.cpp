// An action's effects and a task's failure, asked of a World (with the state it keeps
// between calls, World::kept_state) and of the same world's atoms built afresh, must be
// the same: the changes in order, the cost, the reason. Along the home example's plan,
// switching between the world and a projection of it (copies share the kept state),
// with actions that apply and actions that do not.
#include <gtest/gtest.h>

#include "exec/world.h"
#include "exec_support.h"
#include "lang/printer.h"
#include "search/planner.h"

namespace chop::exec::test {
namespace {

std::string text(const lang::Model& model, const std::optional<ActionEffects>& fx, const std::string& why) {
  if (!fx) return "no: " + why;
  std::string s = "cost " + std::to_string(fx->cost);
  for (const auto& c : fx->changes) {
    s += c.add ? " +" : " -";
    s += lang::term_text(*model.terms, c.atom);
  }
  return s;
}

TEST(WorldState, EffectsAndFailuresAsFromTheAtoms) {
  Home home;
  logic::FunctionTable functions;
  const lang::ProblemPart& part = home.model.problems.front().parts.front();
  search::Planner planner(home.model, functions);
  search::SearchResult r = planner.plan_part(part.atoms, part.tasks, search::SearchLimits{});
  ASSERT_FALSE(r.plans.empty());
  const auto& steps = r.plans.front().steps;
  ASSERT_GT(steps.size(), 5u);
  World world(part.atoms);
  World projected = world;
  std::vector<lang::TermId> tasks;
  for (const auto& t : part.tasks.children)
    if (t.is_atom) tasks.push_back(t.task);
  std::size_t applied = 0, refused = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    // The step itself applies; a later step usually does not, here and in the world.
    for (const World* w : {&projected, &world}) {
      for (std::size_t k : {i, (i + 3) % steps.size()}) {
        std::string why_kept, why_fresh;
        auto kept = action_effects(home.model, functions, *w, steps[k].action, &why_kept);
        auto fresh = action_effects(home.model, functions, w->atoms(), steps[k].action, &why_fresh);
        ASSERT_EQ(text(home.model, kept, why_kept), text(home.model, fresh, why_fresh)) << "step " << i << " action " << k;
        ++(kept ? applied : refused);
      }
      for (lang::TermId t : tasks)
        ASSERT_EQ(explain_failure(home.model, functions, *w, t, "further down"), explain_failure(home.model, functions, w->atoms(), t, "further down"));
    }
    auto fx = action_effects(home.model, functions, projected, steps[i].action, nullptr);
    ASSERT_TRUE(fx.has_value()) << i;
    projected.apply(fx->changes);
  }
  EXPECT_GT(applied, steps.size());
  EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace chop::exec::test
