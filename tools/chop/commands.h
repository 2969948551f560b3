// The subcommands of the chop tool.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "chop/chop.h"
#include "logic/functions.h"
#include "search/compat.h"

namespace chop::tool {

struct Command {
  std::function<void(CLI::App&)> add;
  std::function<bool()> selected;
  std::function<int()> run;
};

// The one-line summary of `chop serve` in `chop --help` and `chop serve --help`.
inline constexpr const char* SERVE_SUMMARY =
    "Run the executive live behind an HTTP server: requests from people, actions to the robot's skills, a live page";

// Shared by the subcommands.
void print_diagnostics(const diag::DiagnosticSink& sink);
// Loads the domain and problems, printing diagnostics; returns false on an input error.
bool load_model(lang::Model& model, const std::string& domain, const std::vector<std::string>& problems, diag::DiagnosticSink& sink);
// dlopens each plugin and lets it register its functions; prints and returns false on failure.
bool load_plugins(const std::vector<std::string>& paths, logic::FunctionTable& table);
bool load_plugins(const std::vector<std::string>& paths, FunctionRegistry& registry);
// Prints the diagnostics of the public API (warnings, or an error's) to stderr.
void print_diagnostics(const std::vector<Diagnostic>& diagnostics);

// --compat chop|jshop2 on a subcommand: which semantics to plan or replay with where
// chop differs from JSHOP2 1.0.3.
void add_compat_option(CLI::App& app, std::string& compat);
search::Compat compat_of(const std::string& compat);
// With chop's semantics, a warning at each construct JSHOP2 1.0.3 plans differently.
void warn_jshop2_differences(const lang::Model& model, diag::DiagnosticSink& sink, search::Compat compat);

Command check_command();
Command plan_command();
Command validate_command();
Command run_command();
Command serve_command();  // in chop-serve only (tools/chop/serve_launcher.h)
Command convert_command();

}  // namespace chop::tool
