#include "exec/shared_world.h"

#include <stdexcept>

namespace chop::exec {

SharedWorld::SharedWorld(std::vector<lang::TermId> atoms, std::size_t robots) : world_(std::move(atoms)), pending_(robots) {}

// An operator's effects are recorded as they change the state (exec/world.h): each
// deletion removed an atom that held, each addition added one that did not. Splitting
// them into the deletions now and the additions later gives the same world at the end as
// applying them in order, when nothing else happens in between.
void SharedWorld::start(std::size_t robot, const ActionEffects& effects) {
  if (pending_[robot]) throw std::logic_error("a robot started an action while running another");
  Pending p;
  for (const AtomChange& c : effects.changes) {
    if (c.add) {
      p.added.push_back(c.atom);
    } else if (world_.remove(c.atom)) {
      p.deleted.push_back(c.atom);
    }
  }
  pending_[robot] = std::move(p);
}

void SharedWorld::finish(std::size_t robot) {
  if (!pending_[robot]) throw std::logic_error("a robot finished an action it was not running");
  for (lang::TermId a : pending_[robot]->added) world_.add(a);
  pending_[robot].reset();
}

void SharedWorld::fail(std::size_t robot, const WorldChange& change) {
  if (!pending_[robot]) throw std::logic_error("a robot failed an action it was not running");
  for (lang::TermId a : pending_[robot]->deleted) world_.add(a);
  pending_[robot].reset();
  world_.apply(change);
}

World SharedWorld::planning_view(std::size_t robot) const {
  World view = world_;
  if (pending_[robot])
    for (lang::TermId a : pending_[robot]->added) view.add(a);
  return view;
}

}  // namespace chop::exec
