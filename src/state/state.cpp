#include "state/state.h"

namespace chop::state {

uint32_t State::make_slot(TermId atom) {
  uint32_t s = slot_of(atom);
  if (s != kNoSlot) return s;
  s = static_cast<uint32_t>(slots_.size());
  Slot slot;
  slot.atom = atom;
  slot.pred = terms_.symbol_of(terms_.head(atom));
  TermId rest = terms_.tail(atom);
  TermId first_arg = rest == lang::TermStore::kNil ? lang::TermStore::kNil : terms_.head(rest);
  slot.arg_key = arg_key(slot.pred, first_arg);
  slots_.push_back(slot);
  if (atom >= slot_index_.size()) slot_index_.resize(static_cast<std::size_t>(atom) + atom / 2 + 64, kNoSlot);
  slot_index_[atom] = s;
  if (slot.pred >= by_pred_.size()) by_pred_.resize(slot.pred + 1);
  if (slot.pred >= pred_seen_.size()) pred_seen_.resize(slot.pred + 1, 0);
  if (!pred_seen_[slot.pred]) {
    pred_seen_[slot.pred] = 1;
    pred_order_.push_back(slot.pred);
  }
  return s;
}

void State::link_tail(uint32_t s) {
  Slot& x = slots_[s];
  Chain& c = by_pred_[x.pred];
  x.prev = c.tail;
  x.next = kNoSlot;
  if (c.tail != kNoSlot) slots_[c.tail].next = s;
  else c.head = s;
  c.tail = s;
  Chain& a = by_arg_[x.arg_key];
  x.arg_prev = a.tail;
  x.arg_next = kNoSlot;
  if (a.tail != kNoSlot) slots_[a.tail].arg_next = s;
  else a.head = s;
  a.tail = s;
  x.present = true;
  ++present_count_;
}

void State::unlink(uint32_t s) {
  Slot& x = slots_[s];
  Chain& c = by_pred_[x.pred];
  if (x.prev != kNoSlot) slots_[x.prev].next = x.next;
  else c.head = x.next;
  if (x.next != kNoSlot) slots_[x.next].prev = x.prev;
  else c.tail = x.prev;
  Chain& a = by_arg_[x.arg_key];
  if (x.arg_prev != kNoSlot) slots_[x.arg_prev].arg_next = x.arg_next;
  else a.head = x.arg_next;
  if (x.arg_next != kNoSlot) slots_[x.arg_next].arg_prev = x.arg_prev;
  else a.tail = x.arg_prev;
  x.present = false;
  --present_count_;
}

// Puts a removed slot back between the neighbours it had; valid because undo is LIFO.
void State::relink(uint32_t s, const Change& ch) {
  Slot& x = slots_[s];
  x.prev = ch.prev;
  x.next = ch.next;
  x.arg_prev = ch.arg_prev;
  x.arg_next = ch.arg_next;
  Chain& c = by_pred_[x.pred];
  if (x.prev != kNoSlot) slots_[x.prev].next = s;
  else c.head = s;
  if (x.next != kNoSlot) slots_[x.next].prev = s;
  else c.tail = s;
  Chain& a = by_arg_[x.arg_key];
  if (x.arg_prev != kNoSlot) slots_[x.arg_prev].arg_next = s;
  else a.head = s;
  if (x.arg_next != kNoSlot) slots_[x.arg_next].arg_prev = s;
  else a.tail = s;
  x.present = true;
  ++present_count_;
}

bool State::add(TermId atom) {
  uint32_t s = make_slot(atom);
  if (slots_[s].present) return false;
  link_tail(s);
  log_.push_back({Change::ADDED, s, atom, 0, 0, 0, 0});
  return true;
}

bool State::remove(TermId atom) {
  uint32_t s = slot_of(atom);
  if (s == kNoSlot || !slots_[s].present) return false;
  const Slot& x = slots_[s];
  log_.push_back({Change::REMOVED, s, atom, x.prev, x.next, x.arg_prev, x.arg_next});
  unlink(s);
  return true;
}

int State::protection(TermId atom) const {
  auto it = protections_.find(atom);
  return it == protections_.end() ? 0 : it->second;
}

void State::protect(TermId atom) {
  ++protections_[atom];
  log_.push_back({Change::PROTECTED, 0, atom, 0, 0, 0, 0});
}

void State::unprotect(TermId atom) {
  // Like JSHOP2, removing a protection that is not there changes nothing.
  auto it = protections_.find(atom);
  if (it == protections_.end()) return;
  if (--it->second == 0) protections_.erase(it);
  log_.push_back({Change::UNPROTECTED, 0, atom, 0, 0, 0, 0});
}

void State::undo_to(std::size_t mark) {
  while (log_.size() > mark) {
    const Change& c = log_.back();
    switch (c.kind) {
      case Change::ADDED: unlink(c.slot); break;
      case Change::REMOVED: relink(c.slot, c); break;
      case Change::PROTECTED:
        if (--protections_[c.atom] == 0) protections_.erase(c.atom);
        break;
      case Change::UNPROTECTED: ++protections_[c.atom]; break;
    }
    log_.pop_back();
  }
}

uint32_t State::first(SymbolId pred) const { return pred < by_pred_.size() ? by_pred_[pred].head : kNoSlot; }

uint32_t State::first_with_arg(SymbolId pred, TermId arg) const {
  auto it = by_arg_.find(arg_key(pred, arg));
  return it == by_arg_.end() ? kNoSlot : it->second.head;
}

std::vector<TermId> State::atoms() const {
  std::vector<TermId> out;
  out.reserve(present_count_);
  for (SymbolId p : pred_order_)
    for (uint32_t s = first(p); s != kNoSlot; s = next(s)) out.push_back(slots_[s].atom);
  return out;
}

}  // namespace chop::state
