// A planner state kept from one call to the next. The executive plans, times orders and
// works out actions' effects many times a replan, each time from a world a few atoms
// away from the last one; building the state from every atom was half of each call.
// A ReusableState brings the state it keeps to the next call's atoms by what differs
// (State::assign), and gives the same answers as a state built afresh.
#pragma once

#include <vector>

#include "state/state.h"

namespace chop::state {

class ReusableState {
public:
  explicit ReusableState(const lang::TermStore& terms) : state_(terms) {}

  // Whether a caller holds the state now (a call made while another is under way, from
  // a callback, must build its own).
  bool busy() const { return busy_; }

  // The state holding exactly `atoms`, as if built by adding them in order, for one
  // caller at a time until release(); whatever it changed is undone at the next hold().
  State& hold(const std::vector<TermId>& atoms) {
    busy_ = true;
    if (atoms == held_) {
      state_.revert();
    } else {
      state_.assign(atoms);
      held_ = atoms;
    }
    return state_;
  }
  void release() { busy_ = false; }

private:
  State state_;
  std::vector<TermId> held_;  // the atoms state_ holds at undo_to(0)
  bool busy_ = false;
};

}  // namespace chop::state
