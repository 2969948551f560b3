// The world state: ground atoms kept per predicate in insertion order, with protection
// counters and an undo log. Deleting and re-inserting on undo keeps every atom at its
// old place, so enumeration order after a backtrack is exactly what it was before.
//
// Besides the per-predicate chain, every atom sits on up to kPaths index chains, one
// for each argument path that holds a constant: arguments 1 to 3, and the first three
// elements of a list in argument 1 (JSHOP2 domains keep goals as (goal (on a b))).
// Each chain is itself in insertion order, so enumerating the shortest chain that
// matches a goal gives the same atoms, in the same order, as scanning the predicate.
#pragma once

#include <bit>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "lang/terms.h"
#include "state/big_vector.h"

namespace chop::state {

using lang::SymbolId;
using lang::TermId;

inline constexpr uint32_t kNoSlot = UINT32_MAX;
inline constexpr uint32_t kPaths = 6;        // arg1, arg2, arg3, arg1[0], arg1[1], arg1[2]
inline constexpr uint32_t kPredPath = kPaths;  // "no index": the predicate's own chain

// The term at an argument path of an atom (pred args...), or UINT32_MAX if absent.
TermId term_at_path(const lang::TermStore& terms, TermId atom, uint32_t path);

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

  // Enumeration along a chain, in insertion order. `path` is kPredPath for every atom
  // of the predicate, or an argument path with the constant found there.
  uint32_t first(SymbolId pred, uint32_t path = kPredPath, TermId value = 0) const;
  uint32_t next(uint32_t slot, uint32_t path = kPredPath) const {
    return path == kPredPath ? slots_[slot].next : link(slot, path).next;
  }
  uint32_t chain_size(SymbolId pred, uint32_t path = kPredPath, TermId value = 0) const;
  TermId atom_at(uint32_t slot) const { return slots_[slot].atom; }
  void prefetch(uint32_t slot) const {
    if (slot != kNoSlot) __builtin_prefetch(&slots_[slot]);
  }

  // Atoms of at most kInlineArgs arguments keep them in their slot, so matching a goal
  // against a candidate needs no walk through the term store.
  static constexpr uint32_t kInlineArgs = 3;
  // The number of arguments kept in the slot, or -1 when the atom has more (or a
  // dotted argument list) and only its term describes it.
  int inline_arity(uint32_t slot) const { return slots_[slot].arity == kNotInline ? -1 : slots_[slot].arity; }
  const TermId* inline_args(uint32_t slot) const { return slots_[slot].args; }
  // Whether the atom (pred args[0..n)) with n <= kInlineArgs ground arguments is in
  // the state: one hash probe, no chain walk.
  bool contains(SymbolId pred, const TermId* args, uint32_t n) const;

  std::size_t size() const { return present_count_; }

  // A clock that ticks at every change of atoms, and when each predicate last changed
  // (undoing counts as a change): results derived from a predicate's atoms at time t
  // still hold while changed_at(pred) <= t.
  uint64_t now() const { return clock_; }
  uint64_t changed_at(SymbolId pred) const { return pred < changed_at_.size() ? changed_at_[pred] : 0; }
  // Every present atom, predicates in first-seen order, each in insertion order.
  std::vector<TermId> atoms() const;

  // Makes this state hold exactly `atoms` as a fresh state that added them in that order
  // would (each predicate's atoms in their order there, predicates first seen in their
  // order there), changing only what differs from what it holds once the changes since
  // the last assign() are undone; the undo log then starts empty, so undo_to(0) comes
  // back here. Planning from a state a few atoms away from the last one then costs those
  // atoms, not the whole state (state/reusable_state.h).
  void assign(const std::vector<TermId>& atoms);
  // Back to what the last assign() made: undo_to(0), and the predicates first seen since
  // forgotten again.
  void revert();
  // Slots made so far (present or not): every atom this state has ever held.
  std::size_t slot_count() const { return slots_.size(); }

private:
  static constexpr uint8_t kNotInline = 0xff;
  struct Slot {
    TermId atom;
    SymbolId pred;
    uint32_t prev = kNoSlot, next = kNoSlot;
    uint32_t links = 0;       // first of its index links in links_, one per bit of `paths`
    uint8_t arity = kNotInline;
    bool present = false;
    uint8_t paths = 0;        // the argument paths that hold a constant, a bit each
    TermId args[kInlineArgs] = {};
  };
  struct Link {
    uint32_t chain;  // index into chains_
    uint32_t prev = kNoSlot, next = kNoSlot;
  };
  // The link of slot s on path p (p must be one of its paths). Most atoms have a
  // constant on one or two paths only, so slots keep just those links.
  Link& link(uint32_t s, uint32_t p) { return links_[slots_[s].links + std::popcount(slots_[s].paths & ((1u << p) - 1))]; }
  const Link& link(uint32_t s, uint32_t p) const {
    return links_[slots_[s].links + std::popcount(slots_[s].paths & ((1u << p) - 1))];
  }
  struct Chain {
    uint32_t head = kNoSlot, tail = kNoSlot, count = 0;
  };
  struct Change {
    enum Kind : uint8_t { ADDED, REMOVED, PROTECTED, UNPROTECTED } kind;
    uint32_t slot;
    TermId atom;
    uint32_t saved;  // REMOVED: offset in saved_ of the links to restore
  };

  uint32_t slot_of(TermId atom) const { return atom < slot_index_.size() ? slot_index_[atom] : kNoSlot; }
  uint32_t make_slot(TermId atom);
  static std::size_t slot_for(uint64_t key, std::size_t mask);
  static uint64_t chain_key(SymbolId pred, uint32_t path, TermId value) {
    return (static_cast<uint64_t>(pred) << 32) ^ (static_cast<uint64_t>(path) << 29) ^ value;
  }
  const Chain* find_chain(SymbolId pred, uint32_t path, TermId value) const;
  void link_tail(uint32_t s);
  void unlink(uint32_t s);
  void relink(uint32_t s, uint32_t saved);

  const lang::TermStore& terms_;
  BigVector<Slot> slots_;
  BigVector<Link> links_;              // the index links of each slot, in path order
  BigVector<uint32_t> slot_index_;     // atom term id -> slot
  BigVector<Chain> chains_;            // index chains
  // Open-addressing map chain key -> index in chains_ (lookups are on the hot path).
  class ChainIndex {
  public:
    uint32_t find(uint64_t key) const;
    uint32_t insert(uint64_t key, uint32_t value);  // returns the existing value if present
  private:
    void grow();
    std::vector<uint64_t> keys_;
    std::vector<uint32_t> values_;
    std::size_t used_ = 0;
  };
  ChainIndex chain_ids_;  // chains of paths 1 and up
  // Open addressing from a 32-bit key to a 32-bit value (kNoSlot: absent).
  class IdMap {
  public:
    uint32_t find(uint32_t key) const;
    void insert(uint32_t key, uint32_t value);  // key must be absent
  private:
    void grow();
    std::vector<std::pair<uint32_t, uint32_t>> entries_;  // key kNoSlot marks a free entry
    std::size_t used_ = 0;
  };
  // Per predicate: its chain, the chains of its first argument, and its inline atoms.
  // Each predicate's tables are small, so the lookups that scans like (clear ?x)
  // (not (dont-move ?x)) make for every candidate mostly stay in cache.
  struct PredIndex {
    Chain all;
    bool used = false;           // has had a slot (listed in preds_used_)
    IdMap first_arg;             // first argument -> index chain
    std::vector<uint32_t> atoms;  // open addressing over slots with inline arguments
    std::size_t atoms_used = 0;
  };
  std::vector<PredIndex> preds_;  // predicate symbol -> its index
  static uint64_t args_hash(const TermId* args, uint32_t n);
  uint32_t find_inline(const PredIndex& p, const TermId* args, uint32_t n) const;
  void insert_inline(PredIndex& p, uint32_t slot);
  uint32_t chain_id(SymbolId pred, uint32_t path, TermId value, bool create);
  std::vector<SymbolId> pred_order_;   // predicates in first-seen order
  std::vector<char> pred_seen_;
  void see_pred(SymbolId pred) {
    if (pred >= pred_seen_.size()) pred_seen_.resize(pred + 1, 0);
    if (!pred_seen_[pred]) {
      pred_seen_[pred] = 1;
      pred_order_.push_back(pred);
    }
  }
  SymbolId pred_of(TermId atom) const {
    uint32_t s = slot_of(atom);
    return s != kNoSlot ? slots_[s].pred : terms_.symbol_of(terms_.head(atom));
  }
  void clear();
  // assign()'s scratch: the predicates that ever had a slot, and the atoms by predicate.
  std::vector<SymbolId> preds_used_;
  std::vector<uint32_t> bucket_count_, bucket_begin_;
  std::vector<SymbolId> atom_preds_, present_preds_;
  std::size_t assigned_preds_ = 0;  // pred_order_'s length when assign() returned
  std::vector<TermId> bucketed_;
  std::unordered_map<TermId, int> protections_;
  BigVector<Change> log_;
  BigVector<uint32_t> saved_;        // links saved by REMOVED changes
  std::size_t present_count_ = 0;
  uint64_t clock_ = 0;
  std::vector<uint64_t> changed_at_;  // predicate symbol -> clock at its last change
  void touch(SymbolId pred) {
    if (pred >= changed_at_.size()) changed_at_.resize(pred + 1, 0);
    changed_at_[pred] = ++clock_;
  }
};

// The lookups of the satisfier's inner loop, defined here so that they inline there.

inline std::size_t State::slot_for(uint64_t key, std::size_t mask) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
}

inline uint32_t State::ChainIndex::find(uint64_t key) const {
  if (keys_.empty()) return kNoSlot;
  std::size_t mask = keys_.size() - 1;
  for (std::size_t i = slot_for(key, mask);; i = (i + 1) & mask) {
    if (keys_[i] == key) return values_[i];
    if (keys_[i] == ~0ull) return kNoSlot;
  }
}

inline uint32_t State::IdMap::find(uint32_t key) const {
  if (entries_.empty()) return kNoSlot;
  std::size_t mask = entries_.size() - 1;
  for (std::size_t i = slot_for(key, mask);; i = (i + 1) & mask) {
    if (entries_[i].first == key) return entries_[i].second;
    if (entries_[i].first == kNoSlot) return kNoSlot;
  }
}

inline uint64_t State::args_hash(const TermId* args, uint32_t n) {
  uint64_t h = n;
  for (uint32_t i = 0; i < n; ++i) h = (h ^ args[i]) * 0x9E3779B97F4A7C15ull;
  return h ^ (h >> 29);
}

inline uint32_t State::find_inline(const PredIndex& p, const TermId* args, uint32_t n) const {
  if (p.atoms.empty()) return kNoSlot;
  std::size_t mask = p.atoms.size() - 1;
  for (std::size_t i = args_hash(args, n) & mask;; i = (i + 1) & mask) {
    uint32_t s = p.atoms[i];
    if (s == kNoSlot) return kNoSlot;
    const Slot& x = slots_[s];
    if (x.arity != n) continue;
    bool same = true;  // a plain loop: n is at most kInlineArgs
    for (uint32_t k = 0; k < n && same; ++k) same = x.args[k] == args[k];
    if (same) return s;
  }
}

inline bool State::contains(SymbolId pred, const TermId* args, uint32_t n) const {
  if (pred >= preds_.size()) return false;
  uint32_t s = find_inline(preds_[pred], args, n);
  return s != kNoSlot && slots_[s].present;
}

inline const State::Chain* State::find_chain(SymbolId pred, uint32_t path, TermId value) const {
  if (pred >= preds_.size()) return nullptr;
  if (path == kPredPath) return &preds_[pred].all;
  if (value >= (1u << 29)) return nullptr;
  uint32_t id = path == 0 ? preds_[pred].first_arg.find(value) : chain_ids_.find(chain_key(pred, path, value));
  return id == kNoSlot ? nullptr : &chains_[id];
}

inline uint32_t State::first(SymbolId pred, uint32_t path, TermId value) const {
  const Chain* c = find_chain(pred, path, value);
  return c ? c->head : kNoSlot;
}

inline uint32_t State::chain_size(SymbolId pred, uint32_t path, TermId value) const {
  const Chain* c = find_chain(pred, path, value);
  return c ? c->count : 0;
}

}  // namespace chop::state
