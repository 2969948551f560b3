// Static checks JSHOP2 never makes: unknown tasks, arity mismatches, unbound effect
// variables, variables used once, unreachable elements; and the constructs JSHOP2 1.0.3
// plans differently (lang/jshop2_differences.h).
//
// check_model() is the one entry every path runs before it plans or replays: chop check,
// plan, validate, run, serve and convert, chop::Session, chop::Executive and
// chop::Simulation (and through them the Python module). So a file rejected by one is
// rejected by all, with the same message at the same place.
#pragma once

#include <string>

#include "diag/diagnostic.h"
#include "lang/model.h"

namespace chop::lang {

struct CheckOptions {
  bool notes = false;   // also report operators and methods no problem task reaches
  // Planned with --compat jshop2: a task use that nothing can do, which JSHOP2 1.0.3 plans
  // as a task that always fails, is a warning rather than an error; and no warning for
  // the constructs JSHOP2 1.0.3 plans differently, since they are planned as it does.
  bool jshop2 = false;
};

// Adds errors, warnings and (with notes) notes to the sink, in the order of the domain
// and problems; returns the number of errors.
std::size_t check_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options = {});

// check_model() for the callers that stop at the first error (the library's API): the
// warnings and notes go to the sink, the first error is thrown as diag::InputError.
void require_valid_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options = {});

// One screen: operators, methods, axioms, predicates; per problem its atoms and tasks.
std::string summary(const Model& model);

}  // namespace chop::lang
