// A state brought from one set of atoms to another by what differs (State::assign, used
// by the planner and the executive between calls) must answer every question the
// satisfier asks exactly as a state built afresh from the same atoms in the same order:
// the atoms of each predicate and of each index chain in order, chain sizes,
// membership, and the list of all atoms. Random worlds, each a few changes from the
// last or a shuffle of it, with a search's changes left on the state between calls.
#include <gtest/gtest.h>

#include <random>

#include "lang/terms.h"
#include "state/reusable_state.h"
#include "state/state.h"

namespace chop::state {
namespace {

using lang::TermId;

struct Pool {
  lang::TermStore terms;
  std::vector<lang::SymbolId> preds;
  std::vector<TermId> constants;
  std::vector<TermId> atoms;

  // Predicates of arity 0 to 4 (past the inline limit of 3), some with a list as their
  // first argument (the index paths inside it), over a few constants.
  explicit Pool(std::mt19937& rng) {
    // Names appended piece by piece: `"c" + std::to_string(c)` trips g++ 12's -Wrestrict.
    auto name = [](char letter, int i) {
      std::string s(1, letter);
      s += std::to_string(i);
      return s;
    };
    for (int c = 0; c < 6; ++c) constants.push_back(terms.symbol(terms.symbols().intern(name('c', c))));
    constants.push_back(terms.number(2.5));
    for (int p = 0; p < 7; ++p) preds.push_back(terms.symbols().intern(name('p', p)));
    std::uniform_int_distribution<std::size_t> pick(0, constants.size() - 1);
    for (int k = 0; k < 90; ++k) {
      std::size_t p = static_cast<std::size_t>(k) % preds.size();
      std::vector<TermId> args;
      if (p == 5) {
        args.push_back(terms.list({constants[pick(rng)], constants[pick(rng)]}));
        args.push_back(constants[pick(rng)]);
      } else {
        for (std::size_t i = 0; i < p % 5; ++i) args.push_back(constants[pick(rng)]);
      }
      TermId atom = terms.cons(terms.symbol(preds[p]), terms.list(args));
      if (std::find(atoms.begin(), atoms.end(), atom) == atoms.end()) atoms.push_back(atom);
    }
  }
};

std::vector<TermId> chain(const State& s, lang::SymbolId pred, uint32_t path, TermId value) {
  std::vector<TermId> out;
  for (uint32_t slot = s.first(pred, path, value); slot != kNoSlot; slot = s.next(slot, path)) out.push_back(s.atom_at(slot));
  return out;
}

void expect_same(const State& kept, const State& fresh, const Pool& pool, int round) {
  ASSERT_EQ(kept.atoms(), fresh.atoms()) << "round " << round;
  ASSERT_EQ(kept.size(), fresh.size()) << "round " << round;
  for (lang::SymbolId pred : pool.preds) {
    ASSERT_EQ(chain(kept, pred, kPredPath, 0), chain(fresh, pred, kPredPath, 0)) << "round " << round;
    for (uint32_t path = 0; path < kPaths; ++path)
      for (TermId value : pool.constants) {
        ASSERT_EQ(chain(kept, pred, path, value), chain(fresh, pred, path, value)) << "round " << round << " path " << path;
        ASSERT_EQ(kept.chain_size(pred, path, value), fresh.chain_size(pred, path, value));
      }
  }
  for (TermId a : pool.atoms) {
    ASSERT_EQ(kept.contains(a), fresh.contains(a)) << "round " << round;
    TermId args[State::kInlineArgs];
    uint32_t n = 0;
    TermId rest = pool.terms.tail(a);
    for (; n < State::kInlineArgs && rest != lang::TermStore::kNil; rest = pool.terms.tail(rest)) args[n++] = pool.terms.head(rest);
    if (rest == lang::TermStore::kNil) {
      lang::SymbolId pred = pool.terms.symbol_of(pool.terms.head(a));
      ASSERT_EQ(kept.contains(pred, args, n), fresh.contains(pred, args, n));
    }
  }
}

// What a search leaves behind: atoms added and removed, protections, a mark undone halfway.
void scribble(State& s, const Pool& pool, std::mt19937& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, pool.atoms.size() - 1);
  s.undo_to(s.mark());
  for (int i = 0; i < 12; ++i) {
    TermId a = pool.atoms[pick(rng)];
    switch (rng() % 4) {
      case 0: s.add(a); break;
      case 1: s.remove(a); break;
      case 2: s.protect(a); break;
      default: {
        std::size_t m = s.mark();
        s.remove(pool.atoms[pick(rng)]);
        s.add(a);
        s.undo_to(m);
      }
    }
  }
}

TEST(StateReuse, KeptStateAnswersAsAFreshOne) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    Pool pool(rng);
    ReusableState kept(pool.terms);
    std::vector<TermId> world(pool.atoms.begin(), pool.atoms.begin() + 30);
    for (int round = 0; round < 60; ++round) {
      // The next world: a few atoms removed and added (an action), the same one again,
      // a shuffle (another order of the same atoms), a duplicate, or a new world.
      switch (rng() % 6) {
        case 0:
        case 1:
          for (int k = 0; k < 3 && !world.empty(); ++k) world.erase(world.begin() + static_cast<long>(rng() % world.size()));
          for (int k = 0; k < 3; ++k) {
            TermId a = pool.atoms[rng() % pool.atoms.size()];
            if (std::find(world.begin(), world.end(), a) == world.end()) world.push_back(a);
          }
          break;
        case 2: break;
        case 3: std::shuffle(world.begin(), world.end(), rng); break;
        case 4:
          if (!world.empty()) world.insert(world.begin() + static_cast<long>(rng() % world.size()), world[rng() % world.size()]);
          break;
        default:
          world.clear();
          for (TermId a : pool.atoms)
            if (rng() % 3 == 0) world.push_back(a);
          std::shuffle(world.begin(), world.end(), rng);
      }
      State fresh(pool.terms);
      for (TermId a : world) fresh.add(a);
      ASSERT_TRUE(kept.take());
      ASSERT_FALSE(kept.take());  // one caller at a time
      State& s = kept.hold(world);
      ASSERT_EQ(s.mark(), 0u);
      expect_same(s, fresh, pool, round);
      scribble(s, pool, rng);
      kept.release();
    }
  }
}

// Far more dead slots than live atoms: the state starts again from nothing, and still
// answers as a fresh one.
TEST(StateReuse, ManyDeadSlotsStartAgain) {
  std::mt19937 rng(7);
  lang::TermStore terms;
  lang::SymbolId at = terms.symbols().intern("at");
  ReusableState kept(terms);
  std::size_t most = 0;
  for (int round = 0; round < 40; ++round) {
    std::vector<TermId> world;
    for (int k = 0; k < 300; ++k) world.push_back(terms.cons(terms.symbol(at), terms.list({terms.number(round * 1000.0 + k)})));
    ASSERT_TRUE(kept.take());
    State& s = kept.hold(world);
    most = std::max(most, s.slot_count());
    State fresh(terms);
    for (TermId a : world) fresh.add(a);
    ASSERT_EQ(s.atoms(), fresh.atoms());
    kept.release();
  }
  EXPECT_LE(most, 2 * 300 + 4096 + 300u);
}

}  // namespace
}  // namespace chop::state
