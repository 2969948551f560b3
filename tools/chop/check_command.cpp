#include <cstdio>
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "lang/checks.h"

namespace chop::tool {

namespace {
struct CheckArgs {
  std::string domain;
  std::vector<std::string> problems;
  bool notes = false;
  std::string compat = "chop";
  CLI::App* app = nullptr;
};
}  // namespace

Command check_command() {
  auto a = std::make_shared<CheckArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("check", "Read a domain and problems, run the static checks, print a summary");
    a->app->add_option("domain", a->domain, "JSHOP2 domain file")->required();
    a->app->add_option("problems", a->problems, "JSHOP2 problem files");
    a->app->add_flag("-W,--notes", a->notes, "Also report operators and methods that no problem task reaches");
    add_compat_option(*a->app, a->compat);
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a] {
    lang::Model model;
    diag::DiagnosticSink sink;
    if (!load_model(model, a->domain, a->problems, sink)) return int(INPUT_ERROR);
    lang::CheckOptions opts;
    opts.notes = a->notes;
    opts.jshop2 = compat_of(a->compat) == search::Compat::JSHOP2;
    const bool valid = lang::check_model(model, sink, opts) == 0;
    print_diagnostics(sink);
    if (!valid) return int(INPUT_ERROR);
    std::fputs(lang::summary(model).c_str(), stdout);
    return int(SUCCESS);
  };
  return c;
}

}  // namespace chop::tool
