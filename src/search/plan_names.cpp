#include "search/plan_names.h"

namespace chop::search {

using lang::SymbolId;

std::string PlanNames::lenient_form(std::string_view name) {
  std::string out(name);
  for (char& c : out) {
    if (c == '-') c = '_';
    else if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

PlanNames::PlanNames(const lang::Model& model, const lang::ProblemPart& part, bool lenient) : model_(model), lenient_(lenient) {
  const lang::HddlInfo& info = model.domain.hddl;
  const lang::TermStore& terms = *model.terms;
  initial_.insert(part.atoms.begin(), part.atoms.end());
  for (const auto& [task, arity] : info.task_arity) tasks_.insert(task);
  for (const auto& [action, op] : info.action_symbol) actions_.insert(action);
  // Every object has a type atom of `object` (docs/hddl.md): those are the objects.
  const SymbolId object_type = terms.symbols().find("object");
  auto pred = info.type_predicate.find(object_type);
  if (pred != info.type_predicate.end())
    for (lang::TermId a : part.atoms)
      if (lang::atom_pred(terms, a) == pred->second && terms.kind(terms.tail(a)) == lang::TermKind::CONS)
        objects_.insert(terms.symbol_of(terms.head(terms.tail(a))));
  // The first declaration of a lenient form wins, as in the verifier's search.
  auto index = [&](const std::unordered_set<SymbolId>& names, std::unordered_map<std::string, SymbolId>& out) {
    for (SymbolId s : names) out.emplace(lenient_form(model.name(s)), s);
  };
  index(tasks_, tasks_lenient_);
  index(actions_, actions_lenient_);
  index(objects_, objects_lenient_);
}

PlanNames::Found PlanNames::resolve(std::string_view written, const std::unordered_set<SymbolId>& declared,
                                    const std::unordered_map<std::string, SymbolId>& by_lenient_form) const {
  Found f;
  // The model's symbols match regardless of letter case and keep the declared spelling.
  const SymbolId s = model_.terms->symbols().find(written);
  if (s != lang::kNoLabel && s != UINT32_MAX && declared.count(s) && model_.name(s) == written) {
    f.symbol = s;
    return f;
  }
  auto it = by_lenient_form.find(lenient_form(written));
  const SymbolId near = it == by_lenient_form.end() ? lang::kNoLabel : it->second;
  if (lenient_) f.symbol = near;
  else f.near = near;
  return f;
}

PlanNames::Found PlanNames::task(std::string_view written, bool primitive) const {
  return primitive ? resolve(written, actions_, actions_lenient_) : resolve(written, tasks_, tasks_lenient_);
}

bool PlanNames::is_other_kind(std::string_view written, bool primitive) const {
  const Found other = primitive ? resolve(written, tasks_, tasks_lenient_) : resolve(written, actions_, actions_lenient_);
  return other.ok();
}

PlanNames::Found PlanNames::method(std::string_view written, const std::vector<SymbolId>& labels) const {
  Found f;
  const std::string form = lenient_form(written);
  for (SymbolId l : labels)
    if (model_.name(l) == written) {
      f.symbol = l;
      return f;
    }
  for (SymbolId l : labels)
    if (lenient_form(model_.name(l)) == form) {
      if (lenient_) f.symbol = l;
      else f.near = l;
      return f;
    }
  return f;
}

PlanNames::Found PlanNames::object(std::string_view written) const { return resolve(written, objects_, objects_lenient_); }

bool PlanNames::has_type(SymbolId object, const std::vector<SymbolId>& types) const {
  const lang::HddlInfo& info = model_.domain.hddl;
  lang::TermStore& terms = *model_.terms;
  for (SymbolId t : types) {
    auto pred = info.type_predicate.find(t);
    if (pred == info.type_predicate.end()) continue;
    if (initial_.count(terms.list({terms.symbol(pred->second), terms.symbol(object)}))) return true;
  }
  return false;
}

}  // namespace chop::search
