// chop convert: writes an HDDL domain and problem as JSHOP2 files, or a JSHOP2 domain
// and problem as HDDL files, that plan to the same plans. What the target language
// cannot say is an error naming each construct and its position.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "exit_codes.h"
#include "lang/hddl_printer.h"
#include "lang/printer.h"

namespace chop::tool {

namespace {

struct ConvertArgs {
  std::string to, domain, problem, output;
  CLI::App* app = nullptr;
};

// The HDDL constructs JSHOP2 has no way to write, one diagnostic each.
std::vector<diag::Diagnostic> inexpressible(const lang::Model& model) {
  std::vector<diag::Diagnostic> out;
  auto add = [&](const diag::SourcePos& pos, std::string message) { out.push_back(diag::Diagnostic{diag::Severity::ERROR, pos, std::move(message), {}}); };
  for (const auto& op : model.domain.operators)
    if (op.effects_from_prior_state)
      add(op.pos, "action '" + model.name(op.name).substr(1) + "' has conditional or forall effects, which JSHOP2 reads in the state as updated so far, not before the action");
  for (const auto& m : model.domain.methods)
    for (const auto& b : m.branches)
      if (b.tasks.partial()) add(m.pos, "method '" + model.name(b.label) + "' orders its subtasks partially, which JSHOP2 cannot write (only all or none ordered)");
  for (const auto& p : model.problems)
    for (const auto& part : p.parts) {
      if (part.goal) add(part.goal->pos, "problem '" + p.name + "' has a ':goal', which JSHOP2 problems cannot state");
      if (part.tasks.partial()) add(p.pos, "problem '" + p.name + "' orders its tasks partially, which JSHOP2 cannot write");
    }
  return out;
}

bool write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) std::fprintf(stderr, "chop: error: cannot write '%s'\n", path.string().c_str());
  return static_cast<bool>(out);
}

}  // namespace

Command convert_command() {
  auto a = std::make_shared<ConvertArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("convert", "Write an HDDL domain (and problem) as JSHOP2 files, or JSHOP2 as HDDL, that plan to the same plans (docs/hddl.md)");
    a->app->add_option("--to", a->to, "The language to write: jshop2 (from HDDL) or hddl (from JSHOP2)")->required()->check(CLI::IsMember({"jshop2", "hddl"}));
    a->app->add_option("domain", a->domain, "Domain file")->required();
    a->app->add_option("problem", a->problem, "Problem file");
    a->app->add_option("-o,--output", a->output, "Folder for domain.EXT and problem.EXT (default: both to standard output)");
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a]() -> int {
    lang::Model model;
    diag::DiagnosticSink sink;
    std::vector<std::string> problems;
    if (!a->problem.empty()) problems.push_back(a->problem);
    if (!load_model(model, a->domain, problems, sink)) return INPUT_ERROR;
    // What chop rejects is not converted: the other language's reader would reject it too, or plan it otherwise.
    if (!check_before_planning(model, sink, search::Compat::CHOP)) return INPUT_ERROR;
    const bool to_hddl = a->to == "hddl";
    if ((model.domain.language == lang::Language::HDDL) == to_hddl) {
      std::fprintf(stderr, "chop: error: '%s' is written in %s already\n", a->domain.c_str(), to_hddl ? "HDDL" : "JSHOP2");
      return USAGE_ERROR;
    }
    std::string domain, problem;
    std::vector<diag::Diagnostic> errors;
    if (to_hddl) {
      lang::HddlText text = lang::hddl_text(model);
      errors = std::move(text.unsupported);
      domain = std::move(text.domain);
      if (!text.problems.empty()) problem = std::move(text.problems.front());
    } else {
      errors = inexpressible(model);
      domain = lang::domain_text(model);
      if (!model.problems.empty()) problem = lang::problem_text(model, model.problems.front());
    }
    if (!errors.empty()) {
      for (const auto& d : errors) std::fputs(diag::render(d).c_str(), stderr);
      return INPUT_ERROR;
    }
    if (a->output.empty()) {
      std::fputs(domain.c_str(), stdout);
      if (!problem.empty()) std::fputs(problem.c_str(), stdout);
      return SUCCESS;
    }
    std::filesystem::create_directories(a->output);
    const std::filesystem::path dir = a->output;
    const std::string ext = to_hddl ? ".hddl" : ".jshop";
    if (!write_file(dir / ("domain" + ext), domain)) return INPUT_ERROR;
    if (!problem.empty() && !write_file(dir / ("problem" + ext), problem)) return INPUT_ERROR;
    return SUCCESS;
  };
  return c;
}

}  // namespace chop::tool
