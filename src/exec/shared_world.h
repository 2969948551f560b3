// The world several robots act on at once, and the rule that keeps them from getting in
// each other's way (docs/fleet.md says it for users):
//
//  - An action starts only when its precondition holds in the current world.
//  - Its deletions apply when it starts, its additions when it is reported done. While
//    robot r1 runs (!pick r1 cup kitchen), (on cup kitchen) holds for nobody, so no other
//    robot can start picking up the same cup; (holding r1 cup) holds once r1 says done.
//  - A failed action's deletions are restored, then the failure's own world change is
//    applied (so a failure that says the cup fell, `-(on cup kitchen) +(on cup floor)`,
//    wins over the restoring).
//  - A robot's next work is planned from the world as its own running action will leave
//    it (its additions applied too), with the other robots' running actions counted by
//    their deletions only: what they will add is not promised until they are done.
//
// The executive (exec/fleet.h) checks each action against current() when it gives it out
// and replans when it no longer applies, so nothing is dispatched blindly.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "exec/world.h"

namespace chop::exec {

class SharedWorld {
public:
  SharedWorld(std::vector<lang::TermId> atoms, std::size_t robots);

  // What holds now: every running action's deletions applied, none of its additions.
  const World& current() const { return world_; }

  // Robot `robot` starts an action with these effects: its deletions apply now.
  void start(std::size_t robot, const ActionEffects& effects);
  // Its running action is done: its additions apply.
  void finish(std::size_t robot);
  // Its running action failed: its deletions come back, then `change` applies.
  void fail(std::size_t robot, const WorldChange& change);
  // A change nobody's action made (a sensor, a person).
  void change(const WorldChange& change) { world_.apply(change); }

  bool running(std::size_t robot) const { return pending_[robot].has_value(); }
  // The world `robot`'s next work is planned from: current(), with its own running
  // action's additions applied.
  World planning_view(std::size_t robot) const;

private:
  struct Pending {
    std::vector<lang::TermId> deleted;  // what the start removed, to restore on failure
    std::vector<lang::TermId> added;    // what the end adds
  };
  World world_;
  std::vector<std::optional<Pending>> pending_;  // per robot: its running action's effects
};

}  // namespace chop::exec
