#include "search/validator.h"

#include <cmath>

#include "lang/printer.h"
#include "logic/engine.h"
#include "state/state.h"

namespace chop::search {

using lang::TermId;
using lang::TermKind;
using lang::TermStore;
using logic::kFreeFrame;

const char* step_problem_text(StepProblem p) {
  switch (p) {
    case StepProblem::NONE: return "valid";
    case StepProblem::NOT_AN_ACTION: return "not an action (!name args...)";
    case StepProblem::NO_OPERATOR: return "no operator has this name";
    case StepProblem::NO_HEAD_MATCH: return "matches no operator head";
    case StepProblem::PRECONDITION: return "precondition does not hold";
    case StepProblem::PROTECTED: return "would delete a protected atom";
    case StepProblem::BAD_EFFECT: return "an effect cannot be applied";
    case StepProblem::COST: return "the plan cost differs from the sum of its step costs";
    case StepProblem::GOAL: return "the final state does not satisfy the problem's goal";
  }
  return "?";
}

namespace {

// Thrown inside an effect application that cannot go on (not an atom, not ground).
struct EffectFailure {
  std::string detail;
};

// One replay, an explicit stack of steps; each level owns an open engine solve.
class Replay {
public:
  Replay(const lang::Model& model, const logic::FunctionTable& functions, Compat compat)
      : domain_(model.domain), terms_(*model.terms), state_(terms_), engine_(domain_, terms_, functions, state_), compat_(compat) {}

  ValidationResult run(const std::vector<TermId>& atoms, const PlanListing& plan, uint32_t part, const lang::Expr* goal, uint32_t goal_vars);
  // The atoms the replayed steps removed (false) and added (true), in order.
  const std::vector<std::pair<TermId, bool>>& changes() const { return changes_; }

private:
  struct Level {
    const std::vector<uint32_t>* ops = nullptr;
    uint32_t alt = 0;
    uint32_t frame = 0;
    logic::Engine::Mark head_mark{};
    std::size_t state_mark = 0;
    std::size_t changes_mark = 0;
    double cost = 0.0;
  };
  void undo(const Level& lv) {
    state_.undo_to(lv.state_mark);
    changes_.resize(lv.changes_mark);
  }

  // Notes why step `i` failed, keeping the furthest step and, there, the furthest reason.
  void fail(uint32_t i, StepProblem p, std::string detail = {}) {
    if (!failed_ || i > worst_step_ || (i == worst_step_ && p > worst_)) {
      failed_ = true;
      worst_step_ = i;
      worst_ = p;
      worst_detail_ = std::move(detail);
    }
  }
  TermId ground_atom(TermId t, uint32_t frame);
  bool apply_atom(TermId atom, bool adding, bool protection);
  bool apply_effect(const lang::Effect& e, uint32_t frame, bool adding);
  bool apply_forall_as_jshop2(const lang::Effect& e, uint32_t frame, bool adding);
  bool apply_list(const lang::EffectList& list, uint32_t frame, bool adding);
  bool apply_from_prior_state(const lang::Operator& op, uint32_t frame);
  // Tries the current satisfier's effects; on success pushes nothing but leaves the state changed.
  bool apply(uint32_t i, const lang::Operator& op, Level& lv);
  // Advances level `lv` to its next operator alternative whose precondition holds.
  bool next_alternative(uint32_t i, TermId action, Level& lv);

  const lang::Domain& domain_;
  TermStore& terms_;
  state::State state_;
  logic::Engine engine_;
  Compat compat_;
  std::vector<std::pair<TermId, bool>> changes_;
  bool failed_ = false;
  uint32_t worst_step_ = 0;
  StepProblem worst_ = StepProblem::NONE;
  std::string worst_detail_;
};

// The effect code below repeats the planner's on purpose: an independent check must not
// share the code it checks, or a bug there would pass unnoticed.
TermId Replay::ground_atom(TermId t, uint32_t frame) {
  TermId a = engine_.resolve(t, frame);
  if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL)
    throw EffectFailure{"effect " + lang::term_text(terms_, a) + " is not an atom"};
  if (!terms_.ground(a)) throw EffectFailure{"effect " + lang::term_text(terms_, a) + " is not ground"};
  return a;
}

bool Replay::apply_atom(TermId atom, bool adding, bool protection) {
  if (protection) {
    if (adding) state_.protect(atom);
    else state_.unprotect(atom);
    return true;
  }
  if (adding) {
    if (state_.add(atom)) changes_.emplace_back(atom, true);
    return true;
  }
  if (state_.protection(atom) > 0) return false;
  if (state_.remove(atom)) changes_.emplace_back(atom, false);
  return true;
}

bool Replay::apply_effect(const lang::Effect& e, uint32_t frame, bool adding) {
  using K = lang::Effect::Kind;
  switch (e.kind) {
    case K::ATOM:
    case K::VAR: return apply_atom(ground_atom(e.atom, frame), adding, false);
    case K::PROTECTION: return apply_atom(ground_atom(e.atom, frame), adding, true);
    case K::FORALL: {
      if (compat_ == Compat::JSHOP2) return apply_forall_as_jshop2(e, frame, adding);
      // The condition is evaluated in the state as updated by the elements before it;
      // every satisfier is collected before any atom changes.
      std::vector<std::pair<TermId, bool>> atoms;
      auto mark = engine_.mark();
      try {
        for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
          for (const auto& inner : e.effects) atoms.emplace_back(ground_atom(inner.atom, frame), inner.kind == K::PROTECTION);
      } catch (...) {
        engine_.restore(mark);
        throw;
      }
      for (auto& [a, prot] : atoms)
        if (!apply_atom(a, adding, prot)) return false;
      return true;
    }
  }
  return true;
}

// As JSHOP2 1.0.3 applies it, and as the search does under Compat::JSHOP2: each
// satisfier's atoms change before the next satisfier is looked for, the state walked
// by position.
bool Replay::apply_forall_as_jshop2(const lang::Effect& e, uint32_t frame, bool adding) {
  auto mark = engine_.mark();
  logic::Engine::PositionalScope positional(engine_);
  try {
    for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next()) {
      for (const auto& inner : e.effects) {
        if (!apply_atom(ground_atom(inner.atom, frame), adding, inner.kind == lang::Effect::Kind::PROTECTION)) {
          engine_.restore(mark);
          return false;
        }
      }
    }
  } catch (...) {
    engine_.restore(mark);
    throw;
  }
  return true;
}

bool Replay::apply_list(const lang::EffectList& list, uint32_t frame, bool adding) {
  if (list.is_var) {
    TermId l = engine_.resolve(list.var, frame);
    if (!terms_.is_list(l)) throw EffectFailure{"the effect list variable is bound to " + lang::term_text(terms_, l) + ", not a list"};
    for (; terms_.kind(l) == TermKind::CONS; l = terms_.tail(l)) {
      TermId a = terms_.head(l);
      if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL || !terms_.ground(a))
        throw EffectFailure{"effect " + lang::term_text(terms_, a) + " is not a ground atom"};
      if (!apply_atom(a, adding, false)) return false;
    }
    return true;
  }
  for (const auto& e : list.items)
    if (!apply_effect(e, frame, adding)) return false;
  return true;
}

// HDDL effects: every condition read before any atom changes, deletions before additions.
bool Replay::apply_from_prior_state(const lang::Operator& op, uint32_t frame) {
  std::vector<TermId> del, add;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& e : (pass == 0 ? op.del : op.add).items) {
      auto& out = pass == 0 ? del : add;
      if (e.kind != lang::Effect::Kind::FORALL) {
        out.push_back(ground_atom(e.atom, frame));
        continue;
      }
      auto mark = engine_.mark();
      try {
        for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
          for (const auto& inner : e.effects) out.push_back(ground_atom(inner.atom, frame));
      } catch (...) {
        engine_.restore(mark);
        throw;
      }
    }
  for (TermId a : del)
    if (!apply_atom(a, false, false)) return false;
  for (TermId a : add) apply_atom(a, true, false);
  return true;
}

bool Replay::apply(uint32_t i, const lang::Operator& op, Level& lv) {
  lv.state_mark = state_.mark();
  lv.changes_mark = changes_.size();
  try {
    bool applied = op.effects_from_prior_state ? apply_from_prior_state(op, lv.frame) : apply_list(op.del, lv.frame, false) && apply_list(op.add, lv.frame, true);
    if (!applied) {
      undo(lv);
      fail(i, StepProblem::PROTECTED);
      return false;
    }
    lv.cost = engine_.eval_number(op.cost, lv.frame, "the operator's cost");
  } catch (const EffectFailure& ef) {
    undo(lv);
    fail(i, StepProblem::BAD_EFFECT, ef.detail);
    return false;
  } catch (const logic::EvalError& ee) {
    undo(lv);
    fail(i, StepProblem::BAD_EFFECT, ee.what());
    return false;
  }
  return true;
}

bool Replay::next_alternative(uint32_t i, TermId action, Level& lv) {
  for (; lv.alt < lv.ops->size(); ++lv.alt) {
    const lang::Operator& op = domain_.operators[(*lv.ops)[lv.alt]];
    lv.head_mark = engine_.mark();
    lv.frame = engine_.alloc_frame(op.vars.count());
    if (!engine_.unify(op.head, lv.frame, action, kFreeFrame)) {
      fail(i, StepProblem::NO_HEAD_MATCH);
      engine_.restore(lv.head_mark);
      continue;
    }
    // Any satisfier will do: :sort-by only orders them, and with :first the first
    // satisfier under the action's bindings is the one the planner took.
    bool first_only = op.pre.mode == lang::Precondition::Mode::FIRST;
    bool ok = false;
    try {
      ok = engine_.solve(op.pre.expr, lv.frame, first_only);
    } catch (const logic::EvalError& ee) {
      engine_.restore(lv.head_mark);
      fail(i, StepProblem::PRECONDITION, ee.what());
      continue;
    }
    if (!ok) {
      fail(i, StepProblem::PRECONDITION);
      engine_.restore(lv.head_mark);
      continue;
    }
    // Find a satisfier whose effects apply.
    while (true) {
      if (apply(i, op, lv)) return true;
      bool more = false;
      try {
        more = engine_.next();
      } catch (const logic::EvalError& ee) {
        fail(i, StepProblem::PRECONDITION, ee.what());
      }
      if (!more) break;
    }
    engine_.restore(lv.head_mark);
  }
  return false;
}

ValidationResult Replay::run(const std::vector<TermId>& atoms, const PlanListing& plan, uint32_t part, const lang::Expr* goal, uint32_t goal_vars) {
  for (TermId a : atoms) state_.add(a);
  const auto n = static_cast<uint32_t>(plan.actions.size());
  std::vector<Level> levels;
  levels.reserve(n);
  double sum = 0.0;
  ValidationResult r;
  r.part = part;
  // Each iteration either enters step `levels.size()` or, after a failure, resumes the
  // deepest level with its next satisfier or alternative.
  bool resume = false;
  while (true) {
    if (!resume && levels.size() == n && goal) {
      const auto mark = engine_.mark();
      const bool holds = engine_.solve(*goal, engine_.alloc_frame(goal_vars), true);
      engine_.restore(mark);
      if (!holds) {
        fail(n, StepProblem::GOAL);
        resume = true;
      }
    }
    if (!resume && levels.size() == n) {
      if (!plan.cost || lang::format_number(*plan.cost) == lang::format_number(sum)) {
        r.valid = true;
        r.cost = sum;
        return r;
      }
      fail(n, StepProblem::COST, "the listing says " + lang::format_number(*plan.cost) + ", the steps add up to " + lang::format_number(sum));
      resume = true;
    }
    if (!resume) {
      auto i = static_cast<uint32_t>(levels.size());
      TermId action = plan.actions[i];
      Level lv;
      if (terms_.kind(action) != TermKind::CONS || terms_.kind(terms_.head(action)) != TermKind::SYMBOL) {
        fail(i, StepProblem::NOT_AN_ACTION);
        resume = true;
        continue;
      }
      auto it = domain_.operators_by_name.find(terms_.symbol_of(terms_.head(action)));
      if (it == domain_.operators_by_name.end()) {
        fail(i, StepProblem::NO_OPERATOR);
        resume = true;
        continue;
      }
      lv.ops = &it->second;
      if (!next_alternative(i, action, lv)) {
        resume = true;
        continue;
      }
      sum += lv.cost;
      levels.push_back(lv);
      continue;
    }
    // Backtrack into the deepest level: undo its effects, then its next satisfier.
    if (levels.empty()) break;
    auto i = static_cast<uint32_t>(levels.size() - 1);
    Level& lv = levels.back();
    sum -= lv.cost;
    undo(lv);
    const lang::Operator& op = domain_.operators[(*lv.ops)[lv.alt]];
    bool found = false;
    while (true) {
      bool more = false;
      try {
        more = engine_.next();
      } catch (const logic::EvalError& ee) {
        fail(i, StepProblem::PRECONDITION, ee.what());
      }
      if (!more) break;
      if (apply(i, op, lv)) {
        found = true;
        break;
      }
    }
    if (!found) {
      engine_.restore(lv.head_mark);
      ++lv.alt;
      found = next_alternative(i, plan.actions[i], lv);
    }
    if (found) {
      sum += lv.cost;
      resume = false;
    } else {
      levels.pop_back();
    }
  }
  r.valid = false;
  r.step = worst_step_;
  r.problem = worst_;
  if (worst_ == StepProblem::GOAL) {
    r.message = step_problem_text(worst_);
  } else if (worst_ == StepProblem::COST) {
    r.message = std::string(step_problem_text(worst_)) + ": " + worst_detail_;
  } else {
    r.message = "step " + std::to_string(worst_step_ + 1) + " " + lang::term_text(terms_, plan.actions[worst_step_]) + ": " + step_problem_text(worst_);
    if (!worst_detail_.empty()) r.message += " (" + worst_detail_ + ")";
  }
  return r;
}

}  // namespace

Validator::Validator(const lang::Model& model, const logic::FunctionTable& functions, Compat compat)
    : model_(model), functions_(functions), compat_(compat) {}

ValidationResult Validator::validate_part(const std::vector<TermId>& atoms, const PlanListing& plan, uint32_t part, const lang::Expr* goal,
                                          uint32_t goal_vars) const {
  Replay replay(model_, functions_, compat_);
  return replay.run(atoms, plan, part, goal, goal_vars);
}

ActionReplay Validator::replay_action(const std::vector<TermId>& atoms, TermId action) const {
  Replay replay(model_, functions_, compat_);
  ActionReplay out;
  PlanListing one;
  one.actions = {action};
  ValidationResult r = replay.run(atoms, one, 0, nullptr, 0);
  out.applies = r.valid;
  out.message = r.message;
  if (r.valid)
    for (const auto& [atom, added] : replay.changes()) (added ? out.added : out.deleted).push_back(atom);
  return out;
}

ValidationResult Validator::validate(const lang::Problem& problem, const PlanListing& plan) const {
  ValidationResult best;
  bool have = false;
  for (uint32_t i = 0; i < problem.parts.size(); ++i) {
    const lang::ProblemPart& pp = problem.parts[i];
    ValidationResult r = validate_part(pp.atoms, plan, i, pp.goal ? &*pp.goal : nullptr, pp.goal_vars.count());
    if (r.valid) return r;
    if (!have || r.step > best.step) {
      best = std::move(r);
      have = true;
    }
  }
  if (!have) best.message = "the problem has no initial state";
  return best;
}

}  // namespace chop::search
