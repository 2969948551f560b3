// The world state: ground atoms kept per predicate in insertion order, indexed by
// predicate and by (predicate, first argument), with protection counters and an undo
// log. Deleting and re-inserting on undo keeps every atom at its old place, so
// enumeration order after a backtrack is exactly what it was before.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "lang/terms.h"

namespace chop::state {

using lang::SymbolId;
using lang::TermId;

inline constexpr uint32_t kNoSlot = UINT32_MAX;

class State {
public:
  explicit State(const lang::TermStore& terms) : terms_(terms) {}

  bool contains(TermId atom) const {
    uint32_t s = slot_of(atom);
    return s != kNoSlot && slots_[s].present;
  }
  bool add(TermId atom);     // false when already present (nothing changes)
  bool remove(TermId atom);  // false when absent
  int protection(TermId atom) const;
  void protect(TermId atom);
  void unprotect(TermId atom);

  // Undo log position; undo_to() reverts every change made since.
  std::size_t mark() const { return log_.size(); }
  void undo_to(std::size_t mark);

  // Enumeration, in insertion order. Slots stay valid across add/remove/undo.
  uint32_t first(SymbolId pred) const;
  uint32_t first_with_arg(SymbolId pred, TermId arg) const;
  uint32_t next(uint32_t slot) const { return slots_[slot].next; }
  uint32_t next_with_arg(uint32_t slot) const { return slots_[slot].arg_next; }
  TermId atom_at(uint32_t slot) const { return slots_[slot].atom; }

  std::size_t size() const { return present_count_; }
  // Every present atom, predicates in first-seen order, each in insertion order.
  std::vector<TermId> atoms() const;

private:
  struct Slot {
    TermId atom;
    SymbolId pred;
    uint64_t arg_key;
    uint32_t prev = kNoSlot, next = kNoSlot;
    uint32_t arg_prev = kNoSlot, arg_next = kNoSlot;
    bool present = false;
  };
  struct Chain {
    uint32_t head = kNoSlot, tail = kNoSlot;
  };
  struct Change {
    enum Kind : uint8_t { ADDED, REMOVED, PROTECTED, UNPROTECTED } kind;
    uint32_t slot;  // ADDED/REMOVED: the slot; PROTECTED/UNPROTECTED: unused
    TermId atom;
    uint32_t prev, next, arg_prev, arg_next;  // REMOVED: links to restore
  };

  uint32_t slot_of(TermId atom) const { return atom < slot_index_.size() ? slot_index_[atom] : kNoSlot; }
  uint32_t make_slot(TermId atom);
  static uint64_t arg_key(SymbolId pred, TermId arg) { return (static_cast<uint64_t>(pred) << 32) | arg; }
  void link_tail(uint32_t s);
  void unlink(uint32_t s);
  void relink(uint32_t s, const Change& c);

  const lang::TermStore& terms_;
  std::vector<Slot> slots_;
  std::vector<uint32_t> slot_index_;  // atom term id -> slot
  std::vector<Chain> by_pred_;        // predicate symbol -> chain
  std::unordered_map<uint64_t, Chain> by_arg_;
  std::vector<SymbolId> pred_order_;  // predicates in first-seen order
  std::vector<char> pred_seen_;       // predicate symbol -> already in pred_order_
  std::unordered_map<TermId, int> protections_;
  std::vector<Change> log_;
  std::size_t present_count_ = 0;
};

}  // namespace chop::state
