// Checks a plan in the HTN competition's format (see io/ipc_writer.h) against an HDDL
// problem, as strictly as the competition's verifier (pandaPIparser `--verify`):
//
// - every line names a task, method and objects as the files write them (in lenient
//   mode, the verifier's `--lenient`, letter case may differ and `_` may stand for `-`),
//   with the declared number of arguments, each of its parameter's type;
// - every decomposition applies a method of its task: its subtasks matched to the
//   listed ids, listed in an order the method allows, the method's and the problem's
//   ordering constraints holding between the actions below them;
// - every task is reached once from the root tasks;
// - the actions replay from the initial state, and each method's precondition holds
//   at some point between the moment its task may start (every task ordered before it
//   done, its parent started) and its first action: HDDL's semantics, where a method's
//   precondition is an action without effects placed before all its subtasks, which an
//   interleaved plan may place earlier than the method's first action;
// - the final state satisfies the problem's :goal.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "logic/functions.h"

namespace chop::search {

struct IpcWord {
  std::string text;  // as written
  diag::SourcePos pos;
};

struct IpcLine {
  uint32_t id = 0;
  std::vector<IpcWord> words;  // the task's name, then its arguments
  IpcWord method;              // decompositions: the method's name
  std::vector<uint32_t> children;
  bool primitive = true;
  diag::SourcePos pos;         // the line's first character
};

struct IpcPlan {
  std::vector<IpcLine> actions;         // in execution order
  std::vector<uint32_t> roots;
  diag::SourcePos root_pos;
  std::vector<IpcLine> decompositions;
  diag::SourcePos end_pos;              // the '<==' line, or the end of the text
};

struct DecompositionOptions {
  // The verifier's lenient mode: a name that matches no declared name exactly may match
  // one that differs in letter case, or has `_` where the declaration has `-`.
  bool lenient = false;
};

struct DecompositionResult {
  bool valid = false;
  diag::Diagnostic error;                 // invalid: the first bad line, with what is wrong there
  std::vector<diag::Diagnostic> warnings; // accepted all the same (extra arguments, lenient names)
};

DecompositionResult check_decomposition(const lang::Model& model, const lang::Problem& problem, const IpcPlan& plan, const logic::FunctionTable& functions,
                                        const DecompositionOptions& options = {});

}  // namespace chop::search
