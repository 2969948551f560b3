// Fuzzes the reader and the model builder: any input must either build a model or
// throw diag::InputError with a position; a model that builds must pass the checks
// without crashing and print back to text that builds the same model.
//
// The first byte chooses domain or problem; the rest is the file text.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "diag/diagnostic.h"
#include "lang/builder.h"
#include "lang/checks.h"
#include "lang/printer.h"
#include "sexpr/reader.h"

using namespace chop;

namespace {

bool build(lang::Model& model, const std::string& text, bool problem) {
  diag::DiagnosticSink sink;
  try {
    auto tree = sexpr::read_string("fuzz.jshop", text);
    if (problem) lang::build_problem(model, tree, sink);
    else lang::build_domain(model, tree, sink);
  } catch (const diag::InputError& e) {
    (void)diag::render(e.diagnostic());
    return false;
  }
  return true;
}

std::string print(const lang::Model& model, bool problem) {
  return problem ? lang::problem_text(model, model.problems.back()) : lang::domain_text(model);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  bool problem = data[0] == 'P' || (data[0] & 1);
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  lang::Model model;
  if (!build(model, text, problem)) return 0;
  diag::DiagnosticSink sink;
  lang::check_model(model, sink, lang::CheckOptions{true});
  for (const auto& d : sink.items()) (void)diag::render(d);
  (void)lang::summary(model);
  std::string first = print(model, problem);
  lang::Model again;
  if (!build(again, first, problem)) {
    std::fprintf(stderr, "printed text does not read back:\n%s\n", first.c_str());
    std::abort();
  }
  std::string second = print(again, problem);
  if (first != second) {
    std::fprintf(stderr, "round trip differs:\n%s\n---\n%s\n", first.c_str(), second.c_str());
    std::abort();
  }
  return 0;
}
