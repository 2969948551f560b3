// chop validate: replays the plans of a plan file with search::Validator.
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "exit_codes.h"
#include "io/ipc_reader.h"
#include "search/decomposition_check.h"
#include "sexpr/reader.h"
#include "search/validator.h"

namespace chop::tool {

namespace {

struct ValidateArgs {
  std::string domain, problem, plan;
  std::vector<std::string> plugins;
  bool quiet = false;
  bool lenient = false;
  std::string compat = "chop";
  CLI::App* app = nullptr;
};

// An action as printed by JSHOP2: symbols, numbers, lists, NIL; VAR<n> (a variable left
// unbound by the planner) becomes a term that matches anything.
lang::TermId action_term(lang::TermStore& terms, const sexpr::NodeRef& n) {
  switch (n.kind()) {
    case sexpr::NodeKind::NUMBER: return terms.number(n.number());
    case sexpr::NodeKind::SYMBOL: {
      std::string s = n.folded();
      if (s == "nil") return lang::TermStore::kNil;
      if (s.size() > 3 && s.compare(0, 3, "var") == 0 && s.find_first_not_of("0123456789", 3) == std::string::npos)
        return terms.var(static_cast<uint32_t>(std::stoul(s.substr(3))));
      return terms.symbol(terms.symbols().intern(s));
    }
    case sexpr::NodeKind::LIST:
    case sexpr::NodeKind::DOTTED_LIST: {
      auto items = n.children();
      lang::TermId tail = lang::TermStore::kNil;
      if (n.is_dotted()) {
        tail = action_term(terms, items.back());
        items.pop_back();
      }
      std::vector<lang::TermId> ts;
      for (auto& it : items) ts.push_back(action_term(terms, it));
      return terms.list(ts, tail);
    }
  }
  return lang::TermStore::kNil;
}

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// Reads JSHOP2's printed plan list, or one action per line. Returns false (after
// printing) on a malformed file.
bool read_plans(const std::string& path, lang::TermStore& terms, std::vector<search::PlanListing>& plans) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    // As the other readers say it: the file, then the system's reason.
    std::fprintf(stderr, "%s: error: cannot open '%s': %s\n", path.c_str(), path.c_str(), std::strerror(errno));
    return false;
  }
  std::string line;
  bool listing = false;  // JSHOP2 format: "Plan #i:" headers
  bool open = false;     // a plan is being read
  uint32_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a byte-order mark
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    std::string t = line.substr(b);
    if (t[0] == ';') continue;
    if (t.find("plan(s) were found") != std::string::npos || starts_with(t, "Time Used")) {
      listing = true;
      continue;
    }
    if (starts_with(t, "Plan #")) {
      listing = open = true;
      plans.emplace_back();
      continue;
    }
    if (starts_with(t, "Plan cost:")) {
      if (!open) {
        std::fprintf(stderr, "%s:%u: error: 'Plan cost:' outside a plan\n", path.c_str(), lineno);
        return false;
      }
      try {
        plans.back().cost = std::stod(t.substr(10));
      } catch (const std::exception&) {
        std::fprintf(stderr, "%s:%u: error: expected a number after 'Plan cost:'\n", path.c_str(), lineno);
        return false;
      }
      continue;
    }
    if (t.find_first_not_of('-') == std::string::npos) {
      open = false;
      continue;
    }
    if (t[0] != '(') {
      std::fprintf(stderr, "%s:%u: error: expected an action '(!name args...)' but found '%s'\n", path.c_str(), lineno, t.c_str());
      return false;
    }
    if (listing && !open) {
      std::fprintf(stderr, "%s:%u: error: action outside a plan (no 'Plan #' line before it)\n", path.c_str(), lineno);
      return false;
    }
    if (!listing && plans.empty()) {
      plans.emplace_back();
      open = true;
    }
    try {
      sexpr::Tree tree = sexpr::read_string(path + ":" + std::to_string(lineno), t);
      auto forms = tree.forms();
      if (forms.size() != 1) {
        std::fprintf(stderr, "%s:%u: error: expected one action on the line, found %zu forms\n", path.c_str(), lineno, forms.size());
        return false;
      }
      plans.back().actions.push_back(action_term(terms, forms[0]));
    } catch (const diag::InputError& e) {
      std::fprintf(stderr, "%s:%u: error: %s\n", path.c_str(), lineno, e.diagnostic().message.c_str());
      return false;
    }
  }
  // A file of bare actions, even an empty one, is one plan.
  if (!listing && plans.empty()) plans.emplace_back();
  return true;
}

// A plan in the competition's format: the whole decomposition is checked. Returns false
// when the file is not in that format.
bool validate_ipc(const std::string& path, lang::Model& model, const logic::FunctionTable& functions, bool quiet, bool lenient, int& code) {
  diag::SourceRef file;
  try {
    file = sexpr::read_source_file(path);
  } catch (const diag::InputError&) {
    return false;  // read_plans() says that the file cannot be read
  }
  if (!io::is_ipc_plan(file->text())) return false;
  search::IpcPlan plan;
  try {
    plan = io::read_ipc_plan(file);
  } catch (const diag::InputError& e) {
    std::fputs(diag::render(e.diagnostic()).c_str(), stderr);
    code = INPUT_ERROR;
    return true;
  }
  search::DecompositionOptions options;
  options.lenient = lenient;
  search::DecompositionResult r = search::check_decomposition(model, model.problems.front(), plan, functions, options);
  if (!quiet)
    for (const auto& w : r.warnings) std::fputs(diag::render(w).c_str(), stderr);
  if (r.valid) {
    if (!quiet) std::printf("plan: valid (%zu actions, %zu decompositions)\n", plan.actions.size(), plan.decompositions.size());
    code = SUCCESS;
    return true;
  }
  std::printf("plan: invalid\n");
  std::fputs(diag::render(r.error).c_str(), stdout);
  code = INVALID_PLAN;
  return true;
}

}  // namespace

Command validate_command() {
  auto a = std::make_shared<ValidateArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("validate",
                                "Replay the plans of PLAN from the problem's initial state and report the first step that does not apply "
                                "(exit 0 valid, 2 invalid, 20 input error)");
    a->app->add_option("domain", a->domain, "Domain file, JSHOP2 or HDDL")->required();
    a->app->add_option("problem", a->problem, "Problem file, JSHOP2 or HDDL")->required();
    a->app->add_option("plan", a->plan,
                       "Plans as JSHOP2 prints them, one action per line, or one plan in the HTN competition's format ('==>' ... '<=='), "
                       "whose whole decomposition is checked")
        ->required();
    a->app->add_option("--plugin", a->plugins, "Shared library exporting chop_register() with user functions and comparators");
    a->app->add_flag("-q,--quiet", a->quiet, "Print nothing when the plans are valid");
    a->app->add_flag("--lenient", a->lenient,
                     "Competition format: accept names that differ from the declared ones in letter case, or write '_' for '-' "
                     "(the competition verifier's lenient mode); by default names must be written as declared");
    add_compat_option(*a->app, a->compat);
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a]() -> int {
    lang::Model model;
    diag::DiagnosticSink sink;
    if (!load_model(model, a->domain, {a->problem}, sink)) return INPUT_ERROR;
    search::Compat compat = compat_of(a->compat);
    if (!check_before_planning(model, sink, compat)) return INPUT_ERROR;
    logic::FunctionTable functions;
    if (!load_plugins(a->plugins, functions)) return USAGE_ERROR;
    if (int code = 0; validate_ipc(a->plan, model, functions, a->quiet, a->lenient, code)) return code;
    std::vector<search::PlanListing> plans;
    if (!read_plans(a->plan, *model.terms, plans)) return INPUT_ERROR;
    if (plans.empty()) {
      std::fprintf(stderr, "chop: error: '%s' holds no plan to validate\n", a->plan.c_str());
      return INPUT_ERROR;
    }
    search::Validator validator(model, functions, compat);
    int code = SUCCESS;
    for (std::size_t i = 0; i < plans.size(); ++i) {
      search::ValidationResult r = validator.validate(model.problems.front(), plans[i]);
      std::string who = plans.size() > 1 ? "plan #" + std::to_string(i + 1) : std::string("plan");
      if (r.valid) {
        if (!a->quiet) std::printf("%s: valid (%zu steps)\n", who.c_str(), plans[i].actions.size());
      } else {
        std::printf("%s: invalid: %s\n", who.c_str(), r.message.c_str());
        code = INVALID_PLAN;
      }
    }
    return code;
  };
  return c;
}

}  // namespace chop::tool
