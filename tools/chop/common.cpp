#include <dlfcn.h>

#include <cstdio>

#include "commands.h"
#include "lang/jshop2_differences.h"
#include "lang/loader.h"
#include "logic/values.h"

namespace chop::tool {

void print_diagnostics(const diag::DiagnosticSink& sink) {
  for (const auto& d : sink.items()) std::fputs(diag::render(d).c_str(), stderr);
}

void print_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  for (const auto& d : diagnostics) std::fputs(d.rendered.c_str(), stderr);
}

bool load_model(lang::Model& model, const std::string& domain, const std::vector<std::string>& problems, diag::DiagnosticSink& sink) {
  try {
    lang::load_domain_file(model, domain, sink);
    for (const auto& p : problems) lang::load_problem_file(model, p, sink);
  } catch (const diag::InputError& e) {
    sink.add(e.diagnostic());
    print_diagnostics(sink);
    return false;
  }
  return true;
}

void add_compat_option(CLI::App& app, std::string& compat) {
  app.add_option("--compat", compat,
                 "chop: chop's semantics; jshop2: as JSHOP2 1.0.3 where chop differs (a method's top-level :unordered list "
                 "kept ordered, forall effects applied while enumerating), to compare with old JSHOP2 plans")
      ->check(CLI::IsMember({"chop", "jshop2"}))
      ->default_str("chop");
}

search::Compat compat_of(const std::string& compat) { return compat == "jshop2" ? search::Compat::JSHOP2 : search::Compat::CHOP; }

void warn_jshop2_differences(const lang::Model& model, diag::DiagnosticSink& sink, search::Compat compat) {
  if (compat == search::Compat::CHOP) lang::report_jshop2_differences(model, sink);
}

bool load_plugins(const std::vector<std::string>& paths, logic::FunctionTable& table) {
  logic::TableRegistry registry(table);
  return load_plugins(paths, registry);
}

bool load_plugins(const std::vector<std::string>& paths, FunctionRegistry& registry) {
  for (const auto& path : paths) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      std::fprintf(stderr, "chop: error: cannot load plugin '%s': %s\n", path.c_str(), dlerror());
      return false;
    }
    auto fn = reinterpret_cast<chop_register_fn>(dlsym(handle, "chop_register"));
    if (!fn) {
      std::fprintf(stderr, "chop: error: plugin '%s' has no 'chop_register' function\n", path.c_str());
      return false;
    }
    fn(registry);
  }
  return true;
}

}  // namespace chop::tool
