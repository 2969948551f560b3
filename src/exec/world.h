// The executive's world: the ground atoms that hold now, and what a ground action
// does to them. An action's effects are worked out once, when it starts, from the
// first satisfier of its operator's precondition whose effects apply (as the planner
// takes them), and applied as a list of changes when it finishes.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "exec/events.h"
#include "lang/model.h"
#include "logic/functions.h"
#include "state/reusable_state.h"

namespace chop::exec {

// One change an action makes, in the order it makes them.
struct AtomChange {
  lang::TermId atom = 0;
  bool add = false;
};

struct ActionEffects {
  std::vector<AtomChange> changes;
  double cost = 0.0;
};

class World {
public:
  explicit World(std::vector<lang::TermId> atoms);

  const std::vector<lang::TermId>& atoms() const { return atoms_; }
  bool contains(lang::TermId atom) const { return present_.count(atom) != 0; }
  bool add(lang::TermId atom);
  bool remove(lang::TermId atom);
  void apply(const std::vector<AtomChange>& changes);
  // Deletions first, then additions, like an operator's effects.
  void apply(const WorldChange& change);

  // The planner state that action_effects() and explain_failure() on this world use,
  // shared with its copies (a projected world is a copy a few actions on): brought to
  // each call's world by what differs instead of built from every atom. One caller at a
  // time uses it (ReusableState::take); the others build their own.
  state::ReusableState& kept_state(const lang::TermStore& terms) const {
    std::call_once(kept_->made, [&] { kept_->state = std::make_unique<state::ReusableState>(terms); });
    return *kept_->state;
  }

private:
  std::vector<lang::TermId> atoms_;  // in insertion order, as the planner enumerates them
  std::unordered_set<lang::TermId> present_;
  struct Kept {
    std::once_flag made;
    std::unique_ptr<state::ReusableState> state;
  };
  std::shared_ptr<Kept> kept_ = std::make_shared<Kept>();
};

// The effects of `action` (!name args...) in the world; nullopt, with `why` set, when
// no operator matches, no satisfier of its precondition holds, or its effects fail.
std::optional<ActionEffects> action_effects(const lang::Model& model, const logic::FunctionTable& functions,
                                            const std::vector<lang::TermId>& world, lang::TermId action, std::string* why);
// The same on a World, with its kept state (World::kept_state): what the executive calls.
std::optional<ActionEffects> action_effects(const lang::Model& model, const logic::FunctionTable& functions, const World& world,
                                            lang::TermId action, std::string* why);

// Why a task cannot be done in the world, as far as one level of decomposition shows:
// "no method or operator does 'foo'", "no branch of any method for (emergency_fall person2)
// applies in the current state", "the precondition of (!vacuum kitchen) does not hold", ...
// `fallback` is used when the first level does apply (the failure is further down).
std::string explain_failure(const lang::Model& model, const logic::FunctionTable& functions,
                            const std::vector<lang::TermId>& world, lang::TermId task, const std::string& fallback);
std::string explain_failure(const lang::Model& model, const logic::FunctionTable& functions, const World& world, lang::TermId task,
                            const std::string& fallback);

}  // namespace chop::exec
