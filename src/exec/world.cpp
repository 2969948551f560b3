#include "exec/world.h"

#include <algorithm>

#include "lang/printer.h"
#include "logic/engine.h"
#include "state/state.h"

namespace chop::exec {

using lang::TermId;
using lang::TermKind;
using logic::kFreeFrame;

World::World(std::vector<TermId> atoms) {
  for (TermId a : atoms) add(a);
}

bool World::add(TermId atom) {
  if (!present_.insert(atom).second) return false;
  atoms_.push_back(atom);
  return true;
}

bool World::remove(TermId atom) {
  if (!present_.erase(atom)) return false;
  atoms_.erase(std::find(atoms_.begin(), atoms_.end(), atom));
  return true;
}

void World::apply(const std::vector<AtomChange>& changes) {
  for (const auto& c : changes) {
    if (c.add) add(c.atom);
    else remove(c.atom);
  }
}

void World::apply(const WorldChange& change) {
  for (TermId a : change.del) remove(a);
  for (TermId a : change.add) add(a);
}

namespace {

struct EffectFailure {
  std::string detail;
};

// Applies an operator's effects to a scratch state, recording the changes that happen.
class EffectRecorder {
public:
  EffectRecorder(lang::TermStore& terms, logic::Engine& engine, state::State& state) : terms_(terms), engine_(engine), state_(state) {}

  TermId ground_atom(TermId t, uint32_t frame) {
    TermId a = engine_.resolve(t, frame);
    if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL || !terms_.ground(a))
      throw EffectFailure{"effect " + lang::term_text(terms_, a) + " is not a ground atom"};
    return a;
  }
  void atom(TermId a, bool adding) {
    if (adding ? state_.add(a) : state_.remove(a)) out.push_back({a, adding});
  }
  void effect(const lang::Effect& e, uint32_t frame, bool adding) {
    using K = lang::Effect::Kind;
    switch (e.kind) {
      case K::ATOM:
      case K::VAR: atom(ground_atom(e.atom, frame), adding); return;
      case K::PROTECTION: return;  // protections matter inside a plan, not in the world
      case K::FORALL: {
        std::vector<TermId> atoms;
        auto mark = engine_.mark();
        try {
          for (bool ok = engine_.solve(e.condition, frame); ok; ok = engine_.next())
            for (const auto& inner : e.effects)
              if (inner.kind != K::PROTECTION) atoms.push_back(ground_atom(inner.atom, frame));
        } catch (...) {
          engine_.restore(mark);
          throw;
        }
        for (TermId a : atoms) atom(a, adding);
        return;
      }
    }
  }
  void list(const lang::EffectList& l, uint32_t frame, bool adding) {
    if (l.is_var) {
      TermId v = engine_.resolve(l.var, frame);
      for (; terms_.kind(v) == TermKind::CONS; v = terms_.tail(v)) {
        TermId a = terms_.head(v);
        if (terms_.kind(a) != TermKind::CONS || terms_.kind(terms_.head(a)) != TermKind::SYMBOL || !terms_.ground(a))
          throw EffectFailure{"effect " + lang::term_text(terms_, a) + " is not a ground atom"};
        atom(a, adding);
      }
      return;
    }
    for (const auto& e : l.items) effect(e, frame, adding);
  }

  std::vector<AtomChange> out;

private:
  lang::TermStore& terms_;
  logic::Engine& engine_;
  state::State& state_;
};

// The effects of `action` in `state` (which holds the world; left changed).
std::optional<ActionEffects> effects_in(const lang::Model& model, const logic::FunctionTable& functions, state::State& state, TermId action,
                                        std::string* why) {
  lang::TermStore& terms = *model.terms;
  auto say = [&](std::string s) {
    if (why) *why = std::move(s);
    return std::nullopt;
  };
  if (terms.kind(action) != TermKind::CONS || terms.kind(terms.head(action)) != TermKind::SYMBOL)
    return say(lang::term_text(terms, action) + " is not an action");
  auto it = model.domain.operators_by_name.find(terms.symbol_of(terms.head(action)));
  if (it == model.domain.operators_by_name.end()) return say("no operator does " + lang::term_text(terms, action));
  logic::Engine engine(model.domain, terms, functions, state);
  std::string problem = "no operator head matches " + lang::term_text(terms, action);
  for (uint32_t oi : it->second) {
    const lang::Operator& op = model.domain.operators[oi];
    auto head_mark = engine.mark();
    uint32_t frame = engine.alloc_frame(op.vars.count());
    if (!engine.unify(op.head, frame, action, kFreeFrame)) {
      engine.restore(head_mark);
      continue;
    }
    problem = "the precondition of " + lang::term_text(terms, action) + " does not hold";
    try {
      for (bool ok = engine.solve(op.pre.expr, frame, op.pre.mode == lang::Precondition::Mode::FIRST); ok; ok = engine.next()) {
        auto state_mark = state.mark();
        EffectRecorder rec(terms, engine, state);
        try {
          rec.list(op.del, frame, false);
          rec.list(op.add, frame, true);
          ActionEffects fx;
          fx.cost = engine.eval_number(op.cost, frame, "the operator's cost");
          fx.changes = std::move(rec.out);
          return fx;
        } catch (const EffectFailure& ef) {
          problem = ef.detail;
          state.undo_to(state_mark);
        }
      }
    } catch (const logic::EvalError& e) {
      problem = e.what();
    }
    engine.restore(head_mark);
  }
  return say(problem);
}

// Why `task` cannot be done in `state` (which holds the world; left changed).
std::string explain_in(const lang::Model& model, const logic::FunctionTable& functions, state::State& state, TermId task,
                       const std::string& fallback) {
  lang::TermStore& terms = *model.terms;
  std::string text = lang::term_text(terms, task);
  if (terms.kind(task) != TermKind::CONS || terms.kind(terms.head(task)) != TermKind::SYMBOL) return text + " is not a task";
  lang::SymbolId name = terms.symbol_of(terms.head(task));
  if (model.domain.operators_by_name.count(name)) {
    std::string why;
    if (!effects_in(model, functions, state, task, &why)) return why;
    return fallback;
  }
  auto it = model.domain.methods_by_name.find(name);
  if (it == model.domain.methods_by_name.end()) return "no method or operator does '" + model.name(name) + "'";
  logic::Engine engine(model.domain, terms, functions, state);
  bool head = false;
  try {
    for (uint32_t mi : it->second) {
      const lang::Method& m = model.domain.methods[mi];
      auto mark = engine.mark();
      uint32_t frame = engine.alloc_frame(m.vars.count());
      if (engine.unify(m.head, frame, task, kFreeFrame)) {
        head = true;
        for (const auto& b : m.branches) {
          if (engine.solve(b.pre.expr, frame, true)) {
            engine.restore(mark);
            return fallback;
          }
        }
      }
      engine.restore(mark);
    }
  } catch (const logic::UserFunctionError&) {
    return fallback;  // the planner's message says the same with the task and the place
  } catch (const logic::EvalError& e) {
    return e.what();
  }
  if (!head) return "no method head matches " + text;
  return "no method for " + text + " applies in the current state (no branch's precondition holds)";
}

// A state holding `world`: built from its atoms, or the world's kept one when it is free.
class WorldState {
public:
  WorldState(const lang::TermStore& terms, const World& world) {
    state::ReusableState& kept = world.kept_state(terms);
    if (kept.take()) {
      kept_ = &kept;
      state_ = &kept.hold(world.atoms());
    } else {
      own_.emplace(terms);
      for (TermId a : world.atoms()) own_->add(a);
      state_ = &*own_;
    }
  }
  ~WorldState() {
    if (kept_) kept_->release();
  }
  WorldState(const WorldState&) = delete;
  WorldState& operator=(const WorldState&) = delete;
  state::State& state() { return *state_; }

private:
  state::ReusableState* kept_ = nullptr;
  std::optional<state::State> own_;
  state::State* state_ = nullptr;
};

state::State built_from(const lang::TermStore& terms, const std::vector<TermId>& world) {
  state::State state(terms);
  for (TermId a : world) state.add(a);
  return state;
}

}  // namespace

std::optional<ActionEffects> action_effects(const lang::Model& model, const logic::FunctionTable& functions,
                                            const std::vector<TermId>& world, TermId action, std::string* why) {
  state::State state = built_from(*model.terms, world);
  return effects_in(model, functions, state, action, why);
}

std::optional<ActionEffects> action_effects(const lang::Model& model, const logic::FunctionTable& functions, const World& world, TermId action,
                                            std::string* why) {
  WorldState state(*model.terms, world);
  return effects_in(model, functions, state.state(), action, why);
}

std::string explain_failure(const lang::Model& model, const logic::FunctionTable& functions, const std::vector<TermId>& world, TermId task,
                            const std::string& fallback) {
  state::State state = built_from(*model.terms, world);
  return explain_in(model, functions, state, task, fallback);
}

std::string explain_failure(const lang::Model& model, const logic::FunctionTable& functions, const World& world, TermId task,
                            const std::string& fallback) {
  WorldState state(*model.terms, world);
  return explain_in(model, functions, state.state(), task, fallback);
}

}  // namespace chop::exec
