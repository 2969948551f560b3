// The domain and problem model: what a JSHOP2 file means, independent of its text.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/terms.h"

namespace chop::lang {

inline constexpr SymbolId kNoLabel = UINT32_MAX;

enum class ExprKind : uint8_t { AND, OR, NOT, IMPLY, FORALL, ASSIGN, CALL, ATOM, VAR_ATOM };

// A logical expression. Atoms are list terms `(pred args...)` that may hold variables.
struct Expr {
  ExprKind kind = ExprKind::AND;
  diag::SourcePos pos;
  SymbolId pred = 0;            // ATOM: the predicate
  TermId term = 0;              // ATOM: the atom; CALL: the call term; ASSIGN: the value; VAR_ATOM: the variable
  uint32_t var = 0;             // ASSIGN: the variable index
  std::vector<uint32_t> bound;  // FORALL: the variables it introduces
  std::vector<Expr> children;   // AND/OR: members; NOT: one; IMPLY and FORALL: condition, consequence
};

enum class SortOrder : uint8_t { LESS, GREATER, USER };

struct Precondition {
  enum class Mode : uint8_t { ALL, FIRST, SORT_BY } mode = Mode::ALL;
  Expr expr;
  uint32_t sort_var = 0;
  SortOrder order = SortOrder::LESS;
  std::string comparator;  // USER: the name as written (case kept)
  diag::SourcePos pos;
};

struct Effect {
  enum class Kind : uint8_t { ATOM, PROTECTION, FORALL, VAR } kind = Kind::ATOM;
  diag::SourcePos pos;
  TermId atom = 0;               // ATOM, PROTECTION: the atom; VAR: the variable
  std::vector<uint32_t> bound;   // FORALL
  Expr condition;                // FORALL
  std::vector<Effect> effects;   // FORALL: atoms (and protections) to add or delete
};

// A delete or add list: either elements, or one variable bound to a list of atoms.
struct EffectList {
  bool is_var = false;
  TermId var = 0;
  std::vector<Effect> items;
  diag::SourcePos pos;
};

// A clause's variables, numbered in order of first appearance (head first).
struct VarTable {
  std::vector<std::string> names;  // without the leading '?'
  uint32_t count() const { return static_cast<uint32_t>(names.size()); }
};

struct Operator {
  SymbolId name = 0;
  TermId head = 0;  // (!name args...)
  uint32_t arity = 0;
  diag::SourcePos pos;
  Precondition pre;
  EffectList del, add;
  TermId cost = 0;  // defaults to the number 1
  VarTable vars;
  // HDDL: the conditions of conditional and forall effects are read in the state
  // before the action, as PDDL says, instead of JSHOP2's state as updated so far.
  bool effects_from_prior_state = false;
};

// A task list as written in a method or problem.
struct TaskTree {
  bool is_atom = false;
  bool ordered = true;
  bool immediate = false;
  SymbolId name = 0;  // atom: the task name
  TermId task = 0;    // atom: (name args...)
  uint32_t arity = 0;
  diag::SourcePos pos;
  std::vector<TaskTree> children;  // list: members
  // HDDL partial order (ordered false): predecessors[k] lists the members that must be
  // done before member k may start. Empty: no constraint (JSHOP2's :unordered).
  std::vector<std::vector<uint32_t>> predecessors;
  std::vector<SymbolId> ids;  // HDDL: the subtask id of each member, as written
  bool partial() const { return !ordered && !predecessors.empty(); }
};

struct MethodBranch {
  SymbolId label = kNoLabel;
  Precondition pre;
  // HDDL: the precondition with the conditions below it that hold when the method is
  // applied with every task list above it ordered (lang/hddl_pullup.h); the search reads
  // it there, `pre` elsewhere. Unset: the same as `pre`.
  std::optional<Precondition> pre_in_order;
  TaskTree tasks;
  diag::SourcePos pos;
};

struct Method {
  SymbolId name = 0;
  TermId head = 0;
  uint32_t arity = 0;
  diag::SourcePos pos;
  std::vector<MethodBranch> branches;
  VarTable vars;
};

struct AxiomBranch {
  SymbolId label = kNoLabel;
  Expr expr;
  diag::SourcePos pos;
};

struct Axiom {
  SymbolId pred = 0;
  TermId head = 0;
  uint32_t arity = 0;
  diag::SourcePos pos;
  std::vector<AxiomBranch> branches;
  VarTable vars;
};

// What an HDDL domain declares beyond the shared model, for reading its problems,
// checking IPC plans and converting back.
struct HddlInfo {
  std::vector<std::string> requirements;                    // as written, e.g. ":typing"
  std::unordered_map<SymbolId, std::vector<SymbolId>> type_parents;  // type -> its direct supertypes
  std::vector<SymbolId> types;                              // in declaration order
  std::unordered_map<SymbolId, SymbolId> type_predicate;    // type -> predicate of its type atoms
  std::vector<std::pair<SymbolId, SymbolId>> constants;     // (object, type) of :constants
  std::unordered_map<SymbolId, uint32_t> predicate_arity;
  std::unordered_map<SymbolId, uint32_t> task_arity;        // compound tasks of :tasks
  std::unordered_map<SymbolId, SymbolId> action_symbol;     // action name -> operator name "!name"
  // Compound task or operator ("!name") -> the types of each parameter, as declared
  // (several for an `either`): what a plan's arguments are checked against.
  std::unordered_map<SymbolId, std::vector<std::vector<SymbolId>>> parameter_types;
  // By method index: the method's precondition and constraints as written, with its
  // parameters' type tests, without the atoms the search pulls up from its subtasks.
  // A plan's check reads this one: HDDL lets it hold anywhere before the method's
  // first action, where a pulled-up action precondition need not.
  std::vector<Precondition> method_preconditions;
};

enum class Language : uint8_t { JSHOP2, HDDL };

struct Domain {
  Language language = Language::JSHOP2;
  HddlInfo hddl;  // HDDL only
  std::string name;
  diag::SourcePos pos;
  std::vector<Operator> operators;
  std::vector<Method> methods;
  std::vector<Axiom> axioms;
  // Lookup by name, in domain order.
  std::unordered_map<SymbolId, std::vector<uint32_t>> operators_by_name;
  std::unordered_map<SymbolId, std::vector<uint32_t>> methods_by_name;
  std::unordered_map<SymbolId, std::vector<uint32_t>> axioms_by_pred;
};

// One (initial state, task list) pair of a problem.
struct ProblemPart {
  std::vector<TermId> atoms;               // ground atoms (pred args...), in file order
  std::vector<uint32_t> atom_offsets;      // source offset of each atom, for messages
  TaskTree tasks;
  diag::SourcePos pos;
  // HDDL :goal: must hold in the state a plan leaves, else the plan is rejected.
  std::optional<Expr> goal;
  VarTable goal_vars;
};

struct Problem {
  Language language = Language::JSHOP2;
  std::string name;
  std::string domain_name;
  diag::SourcePos pos;
  diag::SourceRef file;
  std::vector<ProblemPart> parts;
};

// A loaded domain with its problems, sharing one term store.
struct Model {
  std::shared_ptr<TermStore> terms = std::make_shared<TermStore>();
  Domain domain;
  std::vector<Problem> problems;

  const std::string& name(SymbolId s) const { return terms->symbols().name(s); }
};

// Predicate symbol of an atom term (pred args...).
inline SymbolId atom_pred(const TermStore& ts, TermId atom) { return ts.symbol_of(ts.head(atom)); }

bool is_primitive_name(const std::string& name);  // starts with '!'

}  // namespace chop::lang
