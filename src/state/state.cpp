#include "state/state.h"

#include <algorithm>


namespace chop::state {

using lang::TermKind;
using lang::TermStore;

TermId term_at_path(const TermStore& ts, TermId atom, uint32_t path) {
  TermId args = ts.tail(atom);
  auto nth = [&](TermId list, uint32_t n) -> TermId {
    while (ts.kind(list) == TermKind::CONS) {
      if (n-- == 0) return ts.head(list);
      list = ts.tail(list);
    }
    return UINT32_MAX;
  };
  if (path < 3) return nth(args, path);
  TermId first = nth(args, 0);
  if (first == UINT32_MAX || ts.kind(first) != TermKind::CONS) return UINT32_MAX;
  return nth(first, path - 3);
}

namespace {
// Only constants (and other fully ground terms) are indexed; ids must fit in 29 bits.
bool indexable(const TermStore& ts, TermId t) { return t != UINT32_MAX && ts.ground(t) && t < (1u << 29); }
}  // namespace

uint32_t State::make_slot(TermId atom) {
  uint32_t s = slot_of(atom);
  if (s != kNoSlot) return s;
  s = static_cast<uint32_t>(slots_.size());
  Slot slot;
  slot.atom = atom;
  slot.pred = terms_.symbol_of(terms_.head(atom));
  uint8_t n = 0;
  TermId rest = terms_.tail(atom);
  for (; n <= kInlineArgs && terms_.kind(rest) == TermKind::CONS; rest = terms_.tail(rest), ++n)
    if (n < kInlineArgs) slot.args[n] = terms_.head(rest);
  if (n <= kInlineArgs && rest == TermStore::kNil) slot.arity = n;
  if (slot.pred >= preds_.size()) preds_.resize(slot.pred + 1);
  slot.links = static_cast<uint32_t>(links_.size());
  for (uint32_t p = 0; p < kPaths; ++p) {
    TermId v = term_at_path(terms_, atom, p);
    if (!indexable(terms_, v)) continue;
    slot.paths |= static_cast<uint8_t>(1u << p);
    links_.push_back(Link{chain_id(slot.pred, p, v, true)});
  }
  slots_.push_back(slot);
  if (atom >= slot_index_.size()) slot_index_.resize(static_cast<std::size_t>(atom) + atom / 2 + 64, kNoSlot);
  slot_index_[atom] = s;
  if (slot.arity != kNotInline) insert_inline(preds_[slot.pred], s);
  if (!preds_[slot.pred].used) {
    preds_[slot.pred].used = true;
    preds_used_.push_back(slot.pred);
  }
  return s;
}

void State::link_tail(uint32_t s) {
  Slot& x = slots_[s];
  Chain& c = preds_[x.pred].all;
  x.prev = c.tail;
  x.next = kNoSlot;
  if (c.tail != kNoSlot) slots_[c.tail].next = s;
  else c.head = s;
  c.tail = s;
  ++c.count;
  uint32_t k = x.links;
  for (uint32_t m = x.paths; m != 0; m &= m - 1, ++k) {
    uint32_t p = static_cast<uint32_t>(std::countr_zero(m));
    Link& l = links_[k];
    Chain& ch = chains_[l.chain];
    l.prev = ch.tail;
    l.next = kNoSlot;
    if (ch.tail != kNoSlot) link(ch.tail, p).next = s;
    else ch.head = s;
    ch.tail = s;
    ++ch.count;
  }
  x.present = true;
  ++present_count_;
  touch(x.pred);
}

void State::unlink(uint32_t s) {
  Slot& x = slots_[s];
  Chain& c = preds_[x.pred].all;
  if (x.prev != kNoSlot) slots_[x.prev].next = x.next;
  else c.head = x.next;
  if (x.next != kNoSlot) slots_[x.next].prev = x.prev;
  else c.tail = x.prev;
  --c.count;
  uint32_t k = x.links;
  for (uint32_t m = x.paths; m != 0; m &= m - 1, ++k) {
    uint32_t p = static_cast<uint32_t>(std::countr_zero(m));
    Link& l = links_[k];
    Chain& ch = chains_[l.chain];
    if (l.prev != kNoSlot) link(l.prev, p).next = l.next;
    else ch.head = l.next;
    if (l.next != kNoSlot) link(l.next, p).prev = l.prev;
    else ch.tail = l.prev;
    --ch.count;
  }
  x.present = false;
  --present_count_;
  touch(x.pred);
}

// Puts a removed slot back between the neighbours it had; valid because undo is LIFO.
void State::relink(uint32_t s, uint32_t saved) {
  Slot& x = slots_[s];
  x.prev = saved_[saved];
  x.next = saved_[saved + 1];
  Chain& c = preds_[x.pred].all;
  if (x.prev != kNoSlot) slots_[x.prev].next = s;
  else c.head = s;
  if (x.next != kNoSlot) slots_[x.next].prev = s;
  else c.tail = s;
  ++c.count;
  uint32_t k = x.links;
  for (uint32_t m = x.paths; m != 0; m &= m - 1, ++k) {
    uint32_t p = static_cast<uint32_t>(std::countr_zero(m));
    Link& l = links_[k];
    saved += 2;
    l.prev = saved_[saved];
    l.next = saved_[saved + 1];
    Chain& ch = chains_[l.chain];
    if (l.prev != kNoSlot) link(l.prev, p).next = s;
    else ch.head = s;
    if (l.next != kNoSlot) link(l.next, p).prev = s;
    else ch.tail = s;
    ++ch.count;
  }
  x.present = true;
  ++present_count_;
  touch(x.pred);
}

bool State::add(TermId atom) {
  uint32_t s = make_slot(atom);
  if (slots_[s].present) return false;
  see_pred(slots_[s].pred);
  link_tail(s);
  log_.push_back({Change::ADDED, s, atom, 0});
  return true;
}

bool State::remove(TermId atom) {
  uint32_t s = slot_of(atom);
  if (s == kNoSlot || !slots_[s].present) return false;
  auto saved = static_cast<uint32_t>(saved_.size());
  saved_.push_back(slots_[s].prev);
  saved_.push_back(slots_[s].next);
  const Slot& x = slots_[s];
  for (uint32_t k = x.links, end = k + static_cast<uint32_t>(std::popcount(x.paths)); k < end; ++k) {
    saved_.push_back(links_[k].prev);
    saved_.push_back(links_[k].next);
  }
  log_.push_back({Change::REMOVED, s, atom, saved});
  unlink(s);
  return true;
}

int State::protection(TermId atom) const {
  auto it = protections_.find(atom);
  return it == protections_.end() ? 0 : it->second;
}

void State::protect(TermId atom) {
  ++protections_[atom];
  log_.push_back({Change::PROTECTED, 0, atom, 0});
}

void State::unprotect(TermId atom) {
  // Like JSHOP2, removing a protection that is not there changes nothing.
  auto it = protections_.find(atom);
  if (it == protections_.end()) return;
  if (--it->second == 0) protections_.erase(it);
  log_.push_back({Change::UNPROTECTED, 0, atom, 0});
}

void State::undo_to(std::size_t mark) {
  while (log_.size() > mark) {
    const Change& c = log_.back();
    switch (c.kind) {
      case Change::ADDED: unlink(c.slot); break;
      case Change::REMOVED:
        relink(c.slot, c.saved);
        saved_.resize(c.saved);
        break;
      case Change::PROTECTED:
        if (--protections_[c.atom] == 0) protections_.erase(c.atom);
        break;
      case Change::UNPROTECTED: ++protections_[c.atom]; break;
    }
    log_.pop_back();
  }
}

uint32_t State::chain_id(SymbolId pred, uint32_t path, TermId value, bool create) {
  auto fresh = static_cast<uint32_t>(chains_.size());
  if (path == 0) {
    IdMap& first_arg = preds_[pred].first_arg;
    uint32_t id = first_arg.find(value);
    if (id != kNoSlot || !create) return id;
    first_arg.insert(value, fresh);
    chains_.emplace_back();
    return fresh;
  }
  uint32_t id = chain_ids_.insert(chain_key(pred, path, value), fresh);
  if (id == fresh) chains_.emplace_back();
  return id;
}


namespace {
constexpr uint64_t kEmptyKey = ~0ull;
}  // namespace


uint32_t State::ChainIndex::insert(uint64_t key, uint32_t value) {
  if ((used_ + 1) * 2 > keys_.size()) grow();
  std::size_t mask = keys_.size() - 1;
  for (std::size_t i = slot_for(key, mask);; i = (i + 1) & mask) {
    if (keys_[i] == key) return values_[i];
    if (keys_[i] == kEmptyKey) {
      keys_[i] = key;
      values_[i] = value;
      ++used_;
      return value;
    }
  }
}

void State::ChainIndex::grow() {
  std::vector<uint64_t> old_keys = std::move(keys_);
  std::vector<uint32_t> old_values = std::move(values_);
  std::size_t size = old_keys.empty() ? 64 : old_keys.size() * 2;
  keys_.assign(size, kEmptyKey);
  values_.assign(size, 0);
  used_ = 0;
  for (std::size_t i = 0; i < old_keys.size(); ++i)
    if (old_keys[i] != kEmptyKey) insert(old_keys[i], old_values[i]);
}


void State::IdMap::insert(uint32_t key, uint32_t value) {
  if ((used_ + 1) * 2 > entries_.size()) grow();
  std::size_t mask = entries_.size() - 1;
  std::size_t i = slot_for(key, mask);
  while (entries_[i].first != kNoSlot) i = (i + 1) & mask;
  entries_[i] = {key, value};
  ++used_;
}

void State::IdMap::grow() {
  auto old = std::move(entries_);
  entries_.assign(old.empty() ? 16 : old.size() * 2, {kNoSlot, kNoSlot});
  used_ = 0;
  for (const auto& [key, value] : old)
    if (key != kNoSlot) insert(key, value);
}




void State::insert_inline(PredIndex& p, uint32_t slot) {
  if ((p.atoms_used + 1) * 2 > p.atoms.size()) {
    auto old = std::move(p.atoms);
    p.atoms.assign(old.empty() ? 16 : old.size() * 2, kNoSlot);
    p.atoms_used = 0;
    for (uint32_t s : old)
      if (s != kNoSlot) insert_inline(p, s);
  }
  std::size_t mask = p.atoms.size() - 1;
  const Slot& x = slots_[slot];
  std::size_t i = args_hash(x.args, x.arity) & mask;
  while (p.atoms[i] != kNoSlot) i = (i + 1) & mask;
  p.atoms[i] = slot;
  ++p.atoms_used;
}




std::vector<TermId> State::atoms() const {
  std::vector<TermId> out;
  out.reserve(present_count_);
  for (SymbolId p : pred_order_)
    for (uint32_t s = first(p); s != kNoSlot; s = next(s)) out.push_back(slots_[s].atom);
  return out;
}

void State::clear() {
  slots_.clear();
  links_.clear();
  slot_index_.clear();
  chains_.clear();
  chain_ids_ = ChainIndex{};
  preds_.clear();
  pred_order_.clear();
  pred_seen_.clear();
  preds_used_.clear();
  protections_.clear();
  log_.clear();
  saved_.clear();
  present_count_ = 0;
  assigned_preds_ = 0;
  for (uint64_t& t : changed_at_) t = ++clock_;  // every cached result is stale
}

void State::revert() {
  undo_to(0);
  for (std::size_t i = std::min(assigned_preds_, pred_order_.size()); i < pred_order_.size(); ++i) pred_seen_[pred_order_[i]] = 0;
  if (pred_order_.size() > assigned_preds_) pred_order_.resize(assigned_preds_);
}

void State::assign(const std::vector<TermId>& atoms) {
  undo_to(0);
  // Dead slots (atoms held once, not now) cost memory and scans of the inline tables:
  // past twice the atoms asked for, start again from nothing.
  if (slots_.size() > 2 * atoms.size() + 4096) clear();
  // The atoms by predicate, each in its order in `atoms` (a counting sort over the
  // predicates present only: bucket_count_ is all zeros between calls).
  atom_preds_.resize(atoms.size());
  present_preds_.clear();
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    SymbolId p = pred_of(atoms[i]);
    atom_preds_[i] = p;
    if (p >= preds_.size()) preds_.resize(p + 1);
    if (p >= bucket_count_.size()) bucket_count_.resize(p + 1, 0);
    if (bucket_count_[p]++ == 0) present_preds_.push_back(p);
  }
  if (bucket_begin_.size() < bucket_count_.size()) bucket_begin_.resize(bucket_count_.size());
  uint32_t offset = 0;
  for (SymbolId p : present_preds_) {
    bucket_begin_[p] = offset;
    offset += bucket_count_[p];
  }
  bucketed_.resize(atoms.size());
  for (std::size_t i = 0; i < atoms.size(); ++i) bucketed_[bucket_begin_[atom_preds_[i]]++] = atoms[i];
  // bucket_begin_[p] is now the end of p's run; its begin is that minus its count.
  // Per predicate: keep the longest run of its chain that the wanted atoms begin with,
  // in order (greedily), unlink the rest, and append the wanted atoms after that run.
  auto settle = [&](SymbolId p) {
    uint32_t count = p < bucket_count_.size() ? bucket_count_[p] : 0;
    uint32_t end = count ? bucket_begin_[p] : 0, j = end - count;
    for (uint32_t s = preds_[p].all.head; s != kNoSlot;) {
      uint32_t following = slots_[s].next;
      if (j < end && slots_[s].atom == bucketed_[j]) ++j;
      else unlink(s);
      s = following;
    }
    for (; j < end; ++j) {
      uint32_t s = make_slot(bucketed_[j]);
      if (!slots_[s].present) link_tail(s);
    }
  };
  // Predicates that ever had a slot may have atoms to drop; the others only get theirs.
  for (std::size_t i = 0; i < preds_used_.size(); ++i) settle(preds_used_[i]);
  for (SymbolId p : present_preds_)
    if (!preds_[p].used) settle(p);
  for (SymbolId p : present_preds_) bucket_count_[p] = 0;
  // Predicates in first-seen order, as a fresh state has them.
  for (SymbolId p : pred_order_) pred_seen_[p] = 0;
  pred_order_.clear();
  for (SymbolId p : atom_preds_) see_pred(p);
  assigned_preds_ = pred_order_.size();
  log_.clear();
  saved_.clear();
}

}  // namespace chop::state
