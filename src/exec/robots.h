// The robots of a problem: the objects named by the `(robot NAME)` atoms of its initial
// state (another predicate when asked). A problem without such atoms has one implicit
// robot, and the executive behaves as it always has: no robot is named anywhere.
//
// When the executive plans for robot R, the planner's state holds the atom `(self R)` and
// no other `self` atom, so one method serves every robot:
//   (:method (bring ?o) ((self ?r) (at ?r ?p) ...) ((!go ?r ?p ?q) ...))
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"

namespace chop::exec {

struct Robot {
  lang::TermId name = 0;       // the constant, e.g. r1
  lang::TermId self_atom = 0;  // (self r1)
  std::string text;            // "r1"
};

struct Roster {
  std::vector<Robot> robots;  // in the order the initial state names them; empty: one implicit robot
  bool implicit() const { return robots.empty(); }
  std::size_t size() const { return robots.empty() ? 1 : robots.size(); }
  // The index of the robot called `name` (case-insensitive, as names are), or -1.
  int find(std::string_view name) const;
  int find(lang::TermId name) const;
};

inline constexpr const char* kDefaultRobotPredicate = "robot";
inline constexpr const char* kSelfPredicate = "self";

// The robots named by the `(PREDICATE NAME)` atoms of `part`'s initial state, in file order,
// each once. An atom of that predicate with another number of arguments, or whose argument
// is not a constant, is an input error at its place in the problem file:
//   "p.jshop:3:5: error: expected 1 argument for the robot atom '(robot r1 r2)', found 2".
// `problem` gives the file for positions.
Roster read_roster(lang::TermStore& terms, const lang::Problem& problem, const lang::ProblemPart& part,
                   std::string_view predicate = kDefaultRobotPredicate);

// True when `term` mentions one of the robots (as an argument at any depth): a task such
// as (pickup r2 cup) is tied to the robot r2 and cannot be carried on by another one.
bool mentions_robot(const lang::TermStore& terms, const Roster& roster, lang::TermId term);

// `world` without any `(self X)` atom, with `(self R)` added at the end when `robot` is one.
std::vector<lang::TermId> with_self(const lang::TermStore& terms, std::vector<lang::TermId> world, const Robot* robot);

}  // namespace chop::exec
