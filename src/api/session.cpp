#include "api/session_impl.h"

#include "io/text_writer.h"
#include "lang/checks.h"
#include "lang/loader.h"
#include "lang/printer.h"

namespace chop {

namespace api {

Diagnostic to_public(const diag::Diagnostic& d) {
  Diagnostic out;
  out.severity = d.severity == diag::Severity::ERROR ? "error" : d.severity == diag::Severity::WARNING ? "warning" : "note";
  if (d.pos.known()) {
    out.file = d.pos.file->name();
    auto lc = d.pos.line_col();
    out.line = lc.line;
    out.column = lc.column;
  }
  out.message = d.message;
  out.context = d.context;
  out.rendered = diag::render(d);
  return out;
}

void rethrow_input(const diag::InputError& e) { throw Error(to_public(e.diagnostic())); }

void rethrow_planning(const search::PlanningError& e) {
  if (e.diagnostic().pos.known()) throw Error(to_public(e.diagnostic()));
  Diagnostic d;
  d.severity = "error";
  d.message = e.what();
  d.rendered = "error while planning: " + d.message + "\n";
  throw Error(d);
}

void require_checked(Session::Impl& impl, Compat compat) {
  bool& checked = impl.checked[compat == Compat::JSHOP2 ? 1 : 0];
  if (checked) return;
  lang::CheckOptions options;
  options.jshop2 = compat == Compat::JSHOP2;
  diag::DiagnosticSink warnings;  // Session::warnings() reports them
  try {
    lang::require_valid_model(impl.model, warnings, options);
  } catch (const diag::InputError& e) {
    rethrow_input(e);
  }
  checked = true;
}

void throw_plain(const std::string& message) {
  Diagnostic d;
  d.severity = "error";
  d.message = message;
  d.rendered = "error: " + message + "\n";
  throw Error(d);
}

Plan to_public(const lang::Model& model, const search::Plan& plan) {
  const auto& ts = *model.terms;
  Plan out;
  out.cost = plan.cost;
  for (const auto& s : plan.steps) {
    out.actions.push_back(lang::term_text(ts, s.action));
    out.costs.push_back(s.cost);
    Plan::Step step;
    std::vector<lang::TermId> parts = ts.elements(s.action);
    if (!parts.empty()) step.name = lang::term_text(ts, parts.front());
    for (std::size_t i = 1; i < parts.size(); ++i) step.args.push_back(lang::term_text(ts, parts[i]));
    out.steps.push_back(std::move(step));
  }
  for (const auto& n : plan.tree.nodes) {
    TreeNode t;
    t.task = lang::term_text(ts, n.task);
    t.primitive = n.primitive;
    if (!n.primitive && n.method != UINT32_MAX) {
      const lang::Method& m = model.domain.methods[n.method];
      t.method = model.name(m.name);
      lang::SymbolId label = m.branches[n.branch].label;
      t.branch = label == lang::kNoLabel ? "branch " + std::to_string(n.branch + 1) : model.name(label);
    }
    t.step = n.step == UINT32_MAX ? -1 : static_cast<int>(n.step);
    for (uint32_t c : n.children) t.children.push_back(static_cast<int>(c));
    out.tree.push_back(std::move(t));
  }
  for (uint32_t r : plan.tree.roots) out.roots.push_back(static_cast<int>(r));
  return out;
}

search::SearchLimits search_limits(const PlanOptions& options) {
  search::SearchLimits limits;
  limits.max_plans = options.max_plans;
  limits.time_limit_seconds = options.time_limit_seconds;
  limits.node_limit = options.node_limit;
  limits.max_depth = options.max_depth;
  limits.memory_limit_bytes = options.memory_limit_bytes;
  limits.optimize_cost = options.optimize_cost;
  limits.compat = options.compat == Compat::JSHOP2 ? search::Compat::JSHOP2 : search::Compat::CHOP;
  using Toggle = PlanOptions::Toggle;
  if (options.loop_detection != Toggle::AUTO) limits.loop_detection = options.loop_detection == Toggle::ON;
  if (options.prune_visited != Toggle::AUTO) limits.prune_visited = options.prune_visited == Toggle::ON;
  if (options.prune_task_repeats != Toggle::AUTO) limits.prune_task_repeats = options.prune_task_repeats == Toggle::ON;
  if (options.prune_unreachable != Toggle::AUTO) limits.prune_unreachable = options.prune_unreachable == Toggle::ON;
  if (options.search != PlanOptions::Search::AUTO)
    limits.strategy = options.search == PlanOptions::Search::ITERATIVE_DEEPENING ? search::SearchStrategy::ITERATIVE_DEEPENING : search::SearchStrategy::DEPTH_FIRST;
  return limits;
}

PlanResult to_public(const lang::Model& model, const search::SearchResult& r) {
  PlanResult out;
  out.status = static_cast<Status>(static_cast<int>(r.status));
  for (const auto& p : r.plans) out.plans.push_back(to_public(model, p));
  out.stats = {r.stats.nodes, r.stats.backtracks, r.stats.satisfier_checks, r.stats.max_depth, r.stats.seconds};
  out.stats.pruned = r.stats.pruned;
  out.stats.bound_improvements = r.stats.bound_improvements;
  out.stats.loops_pruned = r.stats.loops_pruned;
  out.stats.unreachable_pruned = r.stats.unreachable_pruned;
  out.stats.iterations = r.stats.iterations;
  out.stats.task_repeats_pruned = r.stats.task_repeats_pruned;
  out.stats.scope_limited = r.stats.scope_limited;
  out.stats.researches = r.stats.researches;
  out.optimal = r.optimal;
  return out;
}

}  // namespace api

std::string jshop2_text(const std::vector<Plan>& plans) {
  std::string out = io::jshop2_header(plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    ((out += "Plan #") += std::to_string(i + 1)) += ":\nPlan cost: ";
    (out += lang::format_number(plans[i].cost)) += "\n\n";
    for (const auto& a : plans[i].actions) out += a + '\n';
    out += "--------------------\n\n";
  }
  return out + io::jshop2_footer();
}

std::vector<std::string> Plan::chain(std::size_t action) const {
  std::vector<int> parent(tree.size(), -1);
  for (std::size_t i = 0; i < tree.size(); ++i)
    for (int c : tree[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (tree[i].step != static_cast<int>(action)) continue;
    for (int n = static_cast<int>(i); n >= 0; n = parent[static_cast<std::size_t>(n)]) {
      const TreeNode& t = tree[static_cast<std::size_t>(n)];
      out.push_back(t.primitive ? t.task : t.task + " by " + t.method + "/" + t.branch);
    }
    break;
  }
  return out;
}

Session::Session() : impl_(std::make_unique<Impl>()) {}
Session::~Session() = default;

void Session::load_domain_file(const std::string& path) {
  impl_->checked[0] = impl_->checked[1] = false;
  try {
    lang::load_domain_file(impl_->model, path, impl_->sink);
  } catch (const diag::InputError& e) {
    api::rethrow_input(e);
  }
}
void Session::load_domain_text(const std::string& name, const std::string& text) {
  impl_->checked[0] = impl_->checked[1] = false;
  try {
    lang::load_domain_text(impl_->model, name, text, impl_->sink);
  } catch (const diag::InputError& e) {
    api::rethrow_input(e);
  }
}
void Session::load_problem_file(const std::string& path) {
  impl_->checked[0] = impl_->checked[1] = false;
  try {
    lang::load_problem_file(impl_->model, path, impl_->sink);
  } catch (const diag::InputError& e) {
    api::rethrow_input(e);
  }
}
void Session::load_problem_text(const std::string& name, const std::string& text) {
  impl_->checked[0] = impl_->checked[1] = false;
  try {
    lang::load_problem_text(impl_->model, name, text, impl_->sink);
  } catch (const diag::InputError& e) {
    api::rethrow_input(e);
  }
}
std::size_t Session::problem_count() const { return impl_->model.problems.size(); }
FunctionRegistry& Session::functions() { return impl_->registry; }

std::vector<Diagnostic> Session::warnings() const {
  std::vector<Diagnostic> out;
  for (const auto& d : impl_->sink.items()) out.push_back(api::to_public(d));
  diag::DiagnosticSink findings;  // the static checks' warnings with chop's semantics, as plan() runs them
  lang::check_model(impl_->model, findings);
  for (const auto& d : findings.items())
    if (d.severity != diag::Severity::ERROR) out.push_back(api::to_public(d));
  return out;
}

PlanResult Session::plan(const PlanOptions& options, std::size_t problem) {
  if (problem >= impl_->model.problems.size()) api::throw_plain("no problem loaded with index " + std::to_string(problem));
  api::require_checked(*impl_, options.compat);
  search::SearchLimits limits = api::search_limits(options);
  search::Planner planner(impl_->model, impl_->functions);
  search::SearchResult r;
  try {
    r = planner.plan(impl_->model.problems[problem], limits);
  } catch (const search::PlanningError& e) {
    api::rethrow_planning(e);
  }
  return api::to_public(impl_->model, r);
}

}  // namespace chop
