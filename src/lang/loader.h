// Reading domain and problem files into a model.
#pragma once

#include <string>

#include "diag/diagnostic.h"
#include "lang/model.h"

namespace chop::lang {

void load_domain_file(Model& model, const std::string& path, diag::DiagnosticSink& sink);
void load_problem_file(Model& model, const std::string& path, diag::DiagnosticSink& sink);
void load_domain_text(Model& model, const std::string& name, std::string text, diag::DiagnosticSink& sink);
void load_problem_text(Model& model, const std::string& name, std::string text, diag::DiagnosticSink& sink);

}  // namespace chop::lang
