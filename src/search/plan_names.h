// The names a plan in the competition's format writes, resolved against an HDDL model
// as the competition's verifier resolves them. Strict: a name must be written as the
// domain or problem declares it (the verifier compares them as strings). Lenient (its
// `--lenient`): a name that matches no declaration exactly may match one after both are
// lower-cased and every `-` is read as `_` (what HyperTensioN's output needs).
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "lang/model.h"

namespace chop::search {

class PlanNames {
public:
  PlanNames(const lang::Model& model, const lang::ProblemPart& part, bool lenient);

  struct Found {
    lang::SymbolId symbol = lang::kNoLabel;  // kNoLabel: no declaration matches
    lang::SymbolId near = lang::kNoLabel;    // strict, not found: the declaration it would match leniently
    bool ok() const { return symbol != lang::kNoLabel; }
  };
  // A compound task (primitive false) or an action (primitive true; the written
  // action name's symbol, see HddlInfo::action_symbol for its operator).
  Found task(std::string_view written, bool primitive) const;
  // Whether the name is declared as the other kind (an action written as a compound task, ...).
  bool is_other_kind(std::string_view written, bool primitive) const;
  // A method among `labels` (the branch labels of the task's methods).
  Found method(std::string_view written, const std::vector<lang::SymbolId>& labels) const;
  // An object of the problem or a constant of the domain.
  Found object(std::string_view written) const;
  // Whether the object is of one of `types` (or of a subtype).
  bool has_type(lang::SymbolId object, const std::vector<lang::SymbolId>& types) const;

  const std::string& spelling(lang::SymbolId s) const { return model_.name(s); }

  // Lower case, `-` as `_`: the verifier's lenient form of a name.
  static std::string lenient_form(std::string_view name);

private:
  Found resolve(std::string_view written, const std::unordered_set<lang::SymbolId>& declared,
                const std::unordered_map<std::string, lang::SymbolId>& by_lenient_form) const;

  const lang::Model& model_;
  bool lenient_;
  std::unordered_set<lang::TermId> initial_;  // the type atoms are read from here
  std::unordered_set<lang::SymbolId> tasks_, actions_, objects_;
  std::unordered_map<std::string, lang::SymbolId> tasks_lenient_, actions_lenient_, objects_lenient_;
};

}  // namespace chop::search
