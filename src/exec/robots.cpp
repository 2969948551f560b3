#include "exec/robots.h"

#include <algorithm>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;
using lang::TermKind;

int Roster::find(lang::TermId name) const {
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].name == name) return static_cast<int>(i);
  return -1;
}

int Roster::find(std::string_view name) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string& t = robots[i].text;
    if (t.size() == name.size() && std::equal(t.begin(), t.end(), name.begin(), [](char a, char b) { return std::tolower(a) == std::tolower(b); }))
      return static_cast<int>(i);
  }
  return -1;
}

Roster read_roster(lang::TermStore& terms, const lang::Problem& problem, const lang::ProblemPart& part, std::string_view predicate) {
  Roster roster;
  lang::SymbolId pred = terms.symbols().find(predicate);
  if (pred == UINT32_MAX) return roster;
  lang::SymbolId self = terms.symbols().intern(kSelfPredicate);
  for (std::size_t i = 0; i < part.atoms.size(); ++i) {
    TermId atom = part.atoms[i];
    if (terms.kind(atom) != TermKind::CONS || terms.symbol_of(terms.head(atom)) != pred) continue;
    std::vector<TermId> items = terms.elements(atom);
    diag::SourcePos pos{problem.file, i < part.atom_offsets.size() ? part.atom_offsets[i] : 0};
    if (items.size() != 2)
      diag::fail(pos, "expected 1 argument for the robot atom '" + lang::term_text(terms, atom) + "', found " + std::to_string(items.size() - 1));
    if (terms.kind(items[1]) != TermKind::SYMBOL)
      diag::fail(pos, "expected a robot's name (a constant) in '" + lang::term_text(terms, atom) + "', found " + lang::term_text(terms, items[1]));
    if (roster.find(items[1]) >= 0) continue;
    Robot r;
    r.name = items[1];
    r.text = lang::term_text(terms, items[1]);
    r.self_atom = terms.list({terms.symbol(self), items[1]});
    roster.robots.push_back(std::move(r));
  }
  return roster;
}

bool mentions_robot(const lang::TermStore& terms, const Roster& roster, TermId term) {
  if (roster.robots.empty()) return false;
  if (terms.kind(term) == TermKind::SYMBOL) return roster.find(term) >= 0;
  if (terms.kind(term) != TermKind::CONS) return false;
  for (TermId t : terms.elements(term))
    if (mentions_robot(terms, roster, t)) return true;
  return false;
}

std::vector<TermId> with_self(const lang::TermStore& terms, std::vector<TermId> world, const Robot* robot) {
  lang::SymbolId self = terms.symbols().find(kSelfPredicate);
  if (self != UINT32_MAX)
    world.erase(std::remove_if(world.begin(), world.end(),
                               [&](TermId a) { return terms.kind(a) == TermKind::CONS && terms.symbol_of(terms.head(a)) == self; }),
                world.end());
  if (robot) world.push_back(robot->self_atom);
  return world;
}

}  // namespace chop::exec
