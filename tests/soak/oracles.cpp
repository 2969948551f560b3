#include "oracles.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>

#include "diag/diagnostic.h"
#include "io/text_writer.h"
#include "lang/builder.h"
#include "lang/checks.h"
#include "lang/jshop2_differences.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "logic/functions.h"
#include "search/planner.h"
#include "search/validator.h"
#include "sexpr/reader.h"

namespace chop::soak {

namespace {

// Limits that keep every run small: recursion and unordered lists make the plan space
// of a generated problem unbounded, and the node limit is what ends such searches.
// The time limit is far above what the node limit allows: reaching it is a hang.
search::SearchLimits base_limits() {
  search::SearchLimits l;
  l.node_limit = 1000;
  l.max_depth = 60;
  l.time_limit_seconds = 20;
  return l;
}

enum class ProblemReader { STREAMING, TREE };

struct Loaded {
  std::unique_ptr<lang::Model> model = std::make_unique<lang::Model>();
  std::string error;  // rendered input error, empty when it loaded
};

Loaded load(const std::string& domain, const std::string& problem, ProblemReader reader) {
  Loaded l;
  diag::DiagnosticSink sink;
  try {
    lang::load_domain_text(*l.model, "soak-domain.jshop", domain, sink);
    if (reader == ProblemReader::STREAMING) {
      lang::load_problem_text(*l.model, "soak-problem.jshop", problem, sink);
    } else {
      auto tree = sexpr::read_string("soak-problem.jshop", problem);
      lang::build_problem(*l.model, tree, sink);
    }
  } catch (const diag::InputError& e) {
    l.error = diag::render(e.diagnostic());
  }
  return l;
}

struct Run {
  search::SearchStatus status = search::SearchStatus::COMPLETE;
  std::vector<search::Plan> plans;
  std::vector<std::string> plan_texts;  // each plan as printed, cost line included
  std::vector<std::vector<std::string>> step_texts;  // each plan's actions as printed
  std::string text;                     // the whole output with the status
  std::string error;                    // a planning error's message
};

const char* status_name(search::SearchStatus s) {
  switch (s) {
    case search::SearchStatus::COMPLETE: return "complete";
    case search::SearchStatus::TIME_LIMIT: return "time limit";
    case search::SearchStatus::NODE_LIMIT: return "node limit";
    case search::SearchStatus::DEPTH_LIMIT: return "depth limit";
    case search::SearchStatus::INCOMPLETE: return "incomplete";
    case search::SearchStatus::MEMORY_LIMIT: return "memory limit";
  }
  return "?";
}

Run run(const lang::Model& model, const logic::FunctionTable& functions, search::SearchLimits limits) {
  Run r;
  search::Planner planner(model, functions);
  try {
    search::SearchResult result = planner.plan(model.problems.front(), limits);
    r.status = result.status;
    r.plans = std::move(result.plans);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    r.plan_texts.push_back(io::jshop2_plan(*model.terms, r.plans[i], i + 1));
    auto& steps = r.step_texts.emplace_back();
    for (const auto& st : r.plans[i].steps) steps.push_back(lang::term_text(*model.terms, st.action));
  }
  r.text = io::jshop2_text(*model.terms, r.plans) + "status: " + status_name(r.status) + "\n" + r.error;
  return r;
}

class Checker {
public:
  Checker(const Generated& g, Tally& tally) : g_(g), tally_(tally) {}

  std::vector<Finding> check() {
    ++tally_.problems;
    Loaded streamed = load(g_.domain, g_.problem, ProblemReader::STREAMING);
    if (!streamed.error.empty()) return fail("load", streamed.error);
    const lang::Model& model = *streamed.model;
    diag::DiagnosticSink checks;
    lang::check_model(model, checks, lang::CheckOptions{true});
    for (const auto& d : checks.items()) (void)diag::render(d);

    search::SearchLimits all_limits = base_limits();
    all_limits.max_plans = 0;
    Run all = run(model, functions_, all_limits);
    if (!all.error.empty()) return fail("planning error", all.error);
    if (all.status == search::SearchStatus::TIME_LIMIT) fail("hang", "all plans: the time limit was reached before the node limit");
    if (!all.plans.empty()) ++tally_.with_plans;

    check_plans(model, all);
    check_determinism(all);
    check_tree_reader(all);
    check_prefixes(model, all);
    check_optimum(model, all);
    check_round_trip(model, all);
    check_compat(model, all);
    return findings_;
  }

private:
  std::vector<Finding> fail(const std::string& check, const std::string& detail) {
    findings_.push_back({check, detail});
    ++tally_.findings;
    return findings_;
  }

  // Every plan replays in the validator with its claimed cost, the sum of its steps.
  void check_plans(const lang::Model& model, const Run& r) {
    search::Validator validator(model, functions_);
    for (std::size_t i = 0; i < r.plans.size(); ++i) {
      const search::Plan& plan = r.plans[i];
      ++tally_.plans;
      search::PlanListing listing;
      double sum = 0;
      for (const auto& step : plan.steps) {
        listing.actions.push_back(step.action);
        sum += step.cost;
      }
      listing.cost = plan.cost;
      if (std::fabs(sum - plan.cost) > 1e-9 * std::max(1.0, std::fabs(sum)))
        fail("cost", "plan " + std::to_string(i + 1) + " claims " + std::to_string(plan.cost) + ", its steps sum to " + std::to_string(sum));
      auto v = validator.validate_part(model.problems.front().parts[plan.part].atoms, listing, plan.part);
      if (!v.valid) fail("validate", "plan " + std::to_string(i + 1) + ": " + v.message + "\n" + r.plan_texts[i]);
      else if (std::fabs(v.cost - plan.cost) > 1e-9 * std::max(1.0, std::fabs(plan.cost)))
        fail("validate", "plan " + std::to_string(i + 1) + ": the validator sums " + std::to_string(v.cost));
    }
  }

  void check_determinism(const Run& all) {
    Loaded again = load(g_.domain, g_.problem, ProblemReader::STREAMING);
    search::SearchLimits l = base_limits();
    l.max_plans = 0;
    Run second = run(*again.model, functions_, l);
    if (second.text != all.text) fail("determinism", "a second run printed other plans:\n" + all.text + "---\n" + second.text);
  }

  void check_tree_reader(const Run& all) {
    Loaded tree = load(g_.domain, g_.problem, ProblemReader::TREE);
    if (!tree.error.empty()) {
      fail("readers", "the tree reader rejects what the streaming reader read: " + tree.error);
      return;
    }
    search::SearchLimits l = base_limits();
    l.max_plans = 0;
    Run r = run(*tree.model, functions_, l);
    if (r.text != all.text) fail("readers", "the tree reader's problem plans differently:\n" + all.text + "---\n" + r.text);
  }

  // The plans of one (state, task list) pair: --plans N counts within each pair.
  static std::vector<std::size_t> of_part(const Run& r, uint32_t part) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < r.plans.size(); ++i)
      if (r.plans[i].part == part) out.push_back(i);
    return out;
  }

  // --plans 1 and --plans N give the first plans of --plans all, pair by pair.
  void check_prefixes(const lang::Model& model, const Run& all) {
    for (uint64_t n : {uint64_t{1}, uint64_t{3}}) {
      search::SearchLimits l = base_limits();
      l.max_plans = n;
      Run some = run(model, functions_, l);
      std::string what = "--plans " + std::to_string(n);
      if (!some.error.empty()) {
        fail("prefix", what + ": " + some.error);
        continue;
      }
      // A node limit ends the whole run, so the pairs after the one that reached it
      // have no plans in --plans all: compare those only when it went to the end.
      bool stopped = all.status == search::SearchStatus::NODE_LIMIT || all.status == search::SearchStatus::TIME_LIMIT;
      std::size_t parts = stopped ? 1 : model.problems.front().parts.size();
      for (uint32_t part = 0; part < parts; ++part) {
        auto mine = of_part(some, part), theirs = of_part(all, part);
        bool prefix = mine.size() <= theirs.size();
        for (std::size_t k = 0; prefix && k < mine.size(); ++k) prefix = some.plans[mine[k]].steps.size() == all.plans[theirs[k]].steps.size() && same_plan(some, mine[k], all, theirs[k]);
        if (!prefix) fail("prefix", what + " is not a prefix of all plans in pair " + std::to_string(part + 1) + ":\n" + some.text + "---\n" + all.text);
        // Complete: fewer than asked means every plan there is.
        if (all.status == search::SearchStatus::COMPLETE && mine.size() != std::min<std::size_t>(n, theirs.size()))
          fail("prefix", what + " found " + std::to_string(mine.size()) + " of " + std::to_string(theirs.size()) + " plans in pair " + std::to_string(part + 1));
      }
    }
  }

  // The same steps and cost (plan numbers differ between runs with several pairs).
  static bool same_plan(const Run& a, std::size_t i, const Run& b, std::size_t j) {
    const auto& x = a.plans[i];
    const auto& y = b.plans[j];
    if (x.cost != y.cost || x.steps.size() != y.steps.size()) return false;
    for (std::size_t k = 0; k < x.steps.size(); ++k)
      if (a.step_texts[i][k] != b.step_texts[j][k]) return false;
    return true;
  }

  // Branch and bound finds, for each pair, the cheapest plan, one of those --plans all lists.
  void check_optimum(const lang::Model& model, const Run& all) {
    if (all.status != search::SearchStatus::COMPLETE) return;
    ++tally_.complete;
    ++tally_.optimum_checked;
    search::SearchLimits l = base_limits();
    l.max_plans = 1;
    l.optimize_cost = true;
    Run best = run(model, functions_, l);
    if (!best.error.empty()) {
      fail("optimum", best.error);
      return;
    }
    for (uint32_t part = 0; part < model.problems.front().parts.size(); ++part) {
      auto mine = of_part(best, part), theirs = of_part(all, part);
      std::string where = " in pair " + std::to_string(part + 1);
      if (theirs.empty()) {
        if (!mine.empty()) fail("optimum", "branch and bound found a plan where there is none" + where + ":\n" + best.text);
        continue;
      }
      if (mine.size() != 1) {
        fail("optimum", "branch and bound found " + std::to_string(mine.size()) + " plans" + where + ", status " + status_name(best.status));
        continue;
      }
      double cheapest = all.plans[theirs.front()].cost;
      for (std::size_t j : theirs) cheapest = std::min(cheapest, all.plans[j].cost);
      double cost = best.plans[mine.front()].cost;
      if (std::fabs(cost - cheapest) > 1e-9 * std::max(1.0, cheapest))
        fail("optimum", "branch and bound cost " + std::to_string(cost) + ", cheapest of all plans " + std::to_string(cheapest) + where + "\n" + best.text + "---\n" + all.text);
      bool listed = std::any_of(theirs.begin(), theirs.end(), [&](std::size_t j) { return same_plan(best, mine.front(), all, j); });
      if (!listed) fail("optimum", "branch and bound's plan is not among all plans" + where + ":\n" + best.text);
    }
  }

  // --compat jshop2 changes the plans only where chop warns that JSHOP2 1.0.3 plans
  // differently; its plans replay under the same semantics.
  void check_compat(const lang::Model& model, const Run& all) {
    search::SearchLimits l = base_limits();
    l.max_plans = 0;
    l.compat = search::Compat::JSHOP2;
    Run j = run(model, functions_, l);
    if (!j.error.empty()) {
      fail("compat", "--compat jshop2: " + j.error);
      return;
    }
    diag::DiagnosticSink differences;
    lang::report_jshop2_differences(model, differences);
    if (differences.items().empty()) {
      ++tally_.compat_same;
      if (j.text != all.text) fail("compat", "no construct is warned about, yet --compat jshop2 plans differently:\n" + all.text + "---\n" + j.text);
      return;
    }
    ++tally_.compat_differs;
    search::Validator validator(model, functions_, search::Compat::JSHOP2);
    for (std::size_t i = 0; i < j.plans.size(); ++i) {
      ++tally_.plans;
      search::PlanListing listing;
      for (const auto& step : j.plans[i].steps) listing.actions.push_back(step.action);
      listing.cost = j.plans[i].cost;
      auto v = validator.validate_part(model.problems.front().parts[j.plans[i].part].atoms, listing, j.plans[i].part);
      if (!v.valid) fail("compat", "--compat jshop2 plan " + std::to_string(i + 1) + " does not replay under the same semantics: " + v.message + "\n" + j.plan_texts[i]);
    }
  }

  // Printed model text reads back to a model that prints the same and plans the same.
  void check_round_trip(const lang::Model& model, const Run& all) {
    std::string domain = lang::domain_text(model);
    std::string problem = lang::problem_text(model, model.problems.front());
    Loaded back = load(domain, problem, ProblemReader::STREAMING);
    if (!back.error.empty()) {
      fail("round trip", "printed text does not read back: " + back.error + "\n" + domain + problem);
      return;
    }
    std::string domain2 = lang::domain_text(*back.model);
    std::string problem2 = lang::problem_text(*back.model, back.model->problems.front());
    if (domain2 != domain) fail("round trip", "domain text is not a fixed point:\n" + domain + "---\n" + domain2);
    if (problem2 != problem) fail("round trip", "problem text is not a fixed point:\n" + problem + "---\n" + problem2);
    search::SearchLimits l = base_limits();
    l.max_plans = 0;
    Run r = run(*back.model, functions_, l);
    if (r.text != all.text) fail("round trip", "the printed model plans differently:\n" + all.text + "---\n" + r.text);
  }

  const Generated& g_;
  Tally& tally_;
  logic::FunctionTable functions_;
  std::vector<Finding> findings_;
};

}  // namespace

std::vector<Finding> check_problem(const Generated& g, Tally& tally) { return Checker(g, tally).check(); }

}  // namespace chop::soak
