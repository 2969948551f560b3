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

// The same from the text itself: a large initial state is built as it is read, without
// a tree of the whole file. Results, errors and positions are those of build_problem().
void build_problem_source(Model& model, const diag::SourceRef& file, diag::DiagnosticSink& sink);

}  // namespace chop::lang
