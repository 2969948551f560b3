// Seeded random event sequences on the home-dynamic domain: random arrivals, action
// failures and world changes. After each run every request is done or reported
// impossible with a reason, and every action the executive started replays with the
// independent validator from the world it started in.
#include <gtest/gtest.h>

#include <random>

#include "exec/simulation.h"
#include "exec_support.h"
#include "lang/printer.h"
#include "search/validator.h"

namespace chop::exec {
namespace {

using test::Home;

struct Generator {
  Home& home;
  std::mt19937 rng;
  std::vector<lang::TermId> tasks, atoms;
  std::vector<lang::SymbolId> ops;

  Generator(Home& h, uint32_t seed) : home(h), rng(seed) {
    for (const char* t : {"(cleanhouse house)", "(send_water person1)", "(send_water person2)", "(open_tv tv)", "(emergency_fall person1)",
                          "(emergency_fall person2)", "(open_tv radio)", "(fly_to moon)"})
      tasks.push_back(home.term(t));
    for (const char* a : {"(blocked hall)", "(blocked kitchen)", "(blocked bedroom)", "(dirty hall)", "(dirty kitchen)", "(dirty bathroom)",
                          "(on-floor person1)", "(on-floor person2)", "(gripper-free)", "(obj-at glass1 kitchen)", "(obj-at glass1 hall)",
                          "(human-at person1 bathroom)"})
      atoms.push_back(home.term(a));
    for (const char* o : {"!move", "!vacuum", "!pick", "!give", "!lift", "!clear"}) ops.push_back(home.model.terms->symbols().intern(o));
  }
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  WorldChange change() {
    WorldChange c;
    for (int k = uniform(0, 2); k > 0; --k) (uniform(0, 1) ? c.add : c.del).push_back(atoms[static_cast<std::size_t>(uniform(0, static_cast<int>(atoms.size()) - 1))]);
    return c;
  }
  std::vector<Event> events() {
    std::vector<Event> out;
    for (int n = uniform(1, 8); n > 0; --n) {
      Event e;
      e.time = uniform(0, 40);
      int kind = uniform(0, 9);
      if (kind < 5) {
        e.kind = EventKind::REQUEST;
        e.task = tasks[static_cast<std::size_t>(uniform(0, static_cast<int>(tasks.size()) - 1))];
      } else if (kind < 8) {
        e.kind = EventKind::FAIL;
        e.op = ops[static_cast<std::size_t>(uniform(0, static_cast<int>(ops.size()) - 1))];
        e.change = change();
      } else {
        e.kind = EventKind::CHANGE;
        e.change = change();
      }
      out.push_back(e);
    }
    std::stable_sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.time < b.time; });
    return out;
  }
};

void check_runs(Policy policy, uint32_t first_seed, uint32_t count) {
  Home home;
  logic::FunctionTable functions;
  search::Validator validator(home.model, functions);
  const auto& part = home.model.problems.at(0).parts.at(0);
  std::size_t done = 0, impossible = 0, actions = 0, failed = 0;
  for (uint32_t seed = first_seed; seed < first_seed + count; ++seed) {
    Generator gen(home, seed);
    std::vector<Event> events = gen.events();
    std::vector<lang::TermId> initial;
    if (gen.uniform(0, 1)) initial.push_back(home.term("(cleanhouse house)"));
    SimOptions so;
    so.policy = policy;
    so.record_worlds = true;
    so.log = false;
    so.limits.node_limit = 20'000;
    SimResult r = simulate(home.model, functions, &home.table, part.atoms, initial, events, so);
    ASSERT_FALSE(r.stopped) << "seed " << seed;
    for (const auto& q : r.requests) {
      const std::string what = "seed " + std::to_string(seed) + " " + lang::term_text(*home.model.terms, q.task);
      ASSERT_TRUE(q.status == RequestStatus::DONE || q.status == RequestStatus::IMPOSSIBLE) << what << " is " << status_name(q.status);
      if (q.status == RequestStatus::IMPOSSIBLE) {
        EXPECT_FALSE(q.reason.empty()) << what;
        ++impossible;
      } else {
        ++done;
        EXPECT_GE(q.start, q.arrival) << what;
        EXPECT_GE(q.finish, q.start) << what;
      }
    }
    for (const auto& a : r.actions) {
      search::PlanListing one;
      one.actions = {a.action};
      search::ValidationResult v = validator.validate_part(a.world_before, one);
      ASSERT_TRUE(v.valid) << "seed " << seed << " at " << a.start << ": " << v.message;
      ++actions;
      failed += a.failed;
    }
  }
  // The generator must exercise every outcome.
  EXPECT_GT(done, count);
  EXPECT_GT(impossible, count / 10);
  EXPECT_GT(failed, count / 10);
  ::testing::Test::RecordProperty("actions", static_cast<int>(actions));
}

TEST(RandomEvents, PriorityPolicy) { check_runs(Policy::PRIORITY, 1, 2000); }
TEST(RandomEvents, ArrivalBaseline) { check_runs(Policy::ARRIVAL, 10'001, 300); }
TEST(RandomEvents, Jshop2Baseline) { check_runs(Policy::JSHOP2, 20'001, 300); }

}  // namespace
}  // namespace chop::exec
