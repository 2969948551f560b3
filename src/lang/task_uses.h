// Whether a use of a task fits the domain: some operator or method of that name takes
// that many arguments. One wording of "unknown task" and "wrong number of arguments"
// for every place a task is named: the static checks (method subtasks, problem task
// lists), an events file's requests and a request submitted to the executive (chop run,
// chop serve, the public Executive).
#pragma once

#include <cstdint>
#include <string>

#include "lang/model.h"

namespace chop::lang {

struct TaskUseFault {
  enum class Kind { NONE, UNKNOWN, ARITY };
  Kind kind = Kind::NONE;
  std::string message;  // "unknown task 'fly': no method has this name",
                        // "expected 2 arguments for task '!go', found 1"
  explicit operator bool() const { return kind != Kind::NONE; }
};

// `symbol` may be kNoSymbol for a name the model never interned (then it is unknown).
TaskUseFault task_use_fault(const Model& model, SymbolId symbol, const std::string& name, uint32_t arity);

inline constexpr SymbolId kNoSymbol = UINT32_MAX;

}  // namespace chop::lang
