// The exit codes of every chop subcommand, in blocks (docs/exit-codes.md).
#pragma once

namespace chop::tool {

enum ExitCode : int {
  SUCCESS = 0,          // plan(s) found, check passed, plan valid
  NO_PLAN = 1,          // the search finished and found no plan
  INVALID_PLAN = 2,     // validate: the plan does not replay
  TIME_LIMIT = 10,
  NODE_LIMIT = 11,
  DEPTH_LIMIT = 12,
  INCOMPLETE = 13,      // no plan found, but pruning that can lose plans cut some: no proof
  MEMORY_LIMIT = 14,
  INPUT_ERROR = 20,     // a file could not be read, or is malformed or inconsistent
  PLANNING_ERROR = 21,  // the domain failed while planning (bad call, non-atom effect, ...)
  USAGE_ERROR = 30,     // the command line is wrong
  INTERNAL_ERROR = 40,  // a bug in chop
  INSTALLATION_ERROR = 41,  // a program of chop's is missing (chop serve without chop-serve)
};

}  // namespace chop::tool
