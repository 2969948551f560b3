#include "lang/checks.h"

#include <set>

namespace chop::lang {

void check_model(const Model& model, diag::DiagnosticSink& sink, const CheckOptions& options) {
  (void)model;
  (void)sink;
  (void)options;
}

namespace {
void count_tasks(const TaskTree& t, std::size_t& n) {
  if (t.is_atom) ++n;
  for (const auto& c : t.children) count_tasks(c, n);
}
}  // namespace

std::string summary(const Model& model) {
  const Domain& d = model.domain;
  std::set<SymbolId> preds;
  for (const auto& p : model.problems)
    for (const auto& part : p.parts)
      for (TermId a : part.atoms) preds.insert(atom_pred(*model.terms, a));
  for (const auto& ax : d.axioms) preds.insert(ax.pred);
  std::string out = "domain " + d.name + ": " + std::to_string(d.operators.size()) + " operators, " + std::to_string(d.methods.size()) +
                    " methods, " + std::to_string(d.axioms.size()) + " axioms, " + std::to_string(preds.size()) + " predicates\n";
  for (const auto& p : model.problems) {
    for (std::size_t i = 0; i < p.parts.size(); ++i) {
      std::size_t tasks = 0;
      count_tasks(p.parts[i].tasks, tasks);
      out += "problem " + p.name + (p.parts.size() > 1 ? " (part " + std::to_string(i + 1) + ")" : std::string()) + ": " +
             std::to_string(p.parts[i].atoms.size()) + " atoms, " + std::to_string(tasks) + " requested tasks\n";
    }
  }
  return out;
}

}  // namespace chop::lang
