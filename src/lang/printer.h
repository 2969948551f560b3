// Prints terms the way JSHOP2 prints them, and the model back as JSHOP2 text.
#pragma once

#include <string>

#include "lang/model.h"

namespace chop::lang {

// Symbols in lower case, numbers as Java doubles, the empty list as NIL, a dotted
// tail as " . tail", an unbound variable as VAR<n>.
std::string term_text(const TermStore& terms, TermId t);
void append_term(std::string& out, const TermStore& terms, TermId t);

// The domain and each problem as JSHOP2 source that reads back to the same model.
std::string domain_text(const Model& model);
std::string problem_text(const Model& model, const Problem& problem);

}  // namespace chop::lang
