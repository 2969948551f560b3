// Static checks JSHOP2 never makes: unknown tasks, arity mismatches, unbound effect
// variables, non-ground initial atoms, variables used once, unreachable elements.
#pragma once

#include <string>

#include "diag/diagnostic.h"
#include "lang/model.h"

namespace chop::lang {

struct CheckOptions {
  bool notes = false;  // also report operators and methods no problem task reaches
};

// Adds errors, warnings and (with notes) notes to the sink.
void check_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options = {});

// One screen: operators, methods, axioms, predicates; per problem its atoms and tasks.
std::string summary(const Model& model);

}  // namespace chop::lang
