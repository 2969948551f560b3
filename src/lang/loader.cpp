#include "lang/loader.h"

#include "lang/builder.h"
#include "sexpr/reader.h"

namespace chop::lang {

void load_domain_file(Model& model, const std::string& path, diag::DiagnosticSink& sink) {
  build_domain(model, sexpr::read_file(path), sink);
}
void load_problem_file(Model& model, const std::string& path, diag::DiagnosticSink& sink) {
  build_problem_source(model, sexpr::read_source_file(path), sink);
}
void load_domain_text(Model& model, const std::string& name, std::string text, diag::DiagnosticSink& sink) {
  build_domain(model, sexpr::read_string(name, std::move(text)), sink);
}
void load_problem_text(Model& model, const std::string& name, std::string text, diag::DiagnosticSink& sink) {
  build_problem_source(model, std::make_shared<diag::SourceFile>(name, std::move(text)), sink);
}

}  // namespace chop::lang
