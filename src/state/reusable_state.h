// A planner state kept from one call to the next. The executive plans, times orders and
// works out actions' effects many times a replan, each time from a world a few atoms
// away from the last one; building the state from every atom was half of each call.
// A ReusableState brings the state it keeps to the next call's atoms by what differs
// (State::assign), and gives the same answers as a state built afresh.
#pragma once

#include <atomic>
#include <vector>

#include "state/state.h"

namespace chop::state {

class ReusableState {
public:
  explicit ReusableState(const lang::TermStore& terms) : state_(terms) {}

  // Takes the state for one caller, until release(); false when another has it (a call
  // made from a callback of one under way, or from another thread), which then builds
  // a state of its own.
  bool take() { return !busy_.exchange(true, std::memory_order_acquire); }
  void release() { busy_.store(false, std::memory_order_release); }

  // For the caller that took it: the state holding exactly `atoms`, as if built by adding
  // them in order; whatever the caller changes is undone at the next hold().
  State& hold(const std::vector<TermId>& atoms) {
    if (atoms == held_) {
      state_.revert();
    } else {
      state_.assign(atoms);
      held_ = atoms;
    }
    return state_;
  }

private:
  State state_;
  std::vector<TermId> held_;  // the atoms state_ holds at undo_to(0)
  std::atomic<bool> busy_{false};
};

}  // namespace chop::state
