// Builds the model from s-expressions, with errors that name file, line and column.
#pragma once

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "sexpr/reader.h"

namespace chop::lang {

// Reads `(defdomain name (items...))` into model.domain.
void build_domain(Model& model, const sexpr::Tree& tree, diag::DiagnosticSink& sink);

// Reads `(defproblem name domain state tasks [state tasks]...)` and appends it to model.problems.
void build_problem(Model& model, const sexpr::Tree& tree, diag::DiagnosticSink& sink);

}  // namespace chop::lang
