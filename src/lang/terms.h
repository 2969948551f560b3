// Symbols and terms. Every name is interned to an integer; every term is hash-consed,
// so two ground terms are equal exactly when their ids are equal.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace chop::lang {

using SymbolId = uint32_t;
using TermId = uint32_t;

class SymbolTable {
public:
  SymbolId intern(std::string_view name);
  // Returns UINT32_MAX when the name was never interned.
  SymbolId find(std::string_view name) const;
  const std::string& name(SymbolId id) const { return names_[id]; }
  std::size_t size() const { return names_.size(); }

private:
  void grow();
  std::deque<std::string> names_;  // a deque: names keep their address as it grows
  std::vector<SymbolId> slots_;    // open addressing over symbol ids, keyed by their names
};

enum class TermKind : uint8_t {
  NIL,     // the empty list, also written nil
  SYMBOL,  // a constant: a = symbol id
  NUMBER,  // a double: num
  CONS,    // a list cell: a = head, b = tail
  VAR,     // a clause variable: a = its index in the clause
  CALL,    // (call f args...): a = function symbol id (as written), b = argument list
};

struct TermNode {
  TermKind kind;
  bool ground;  // neither a VAR nor a CALL anywhere inside: the term is its own value
  uint32_t a;
  uint32_t b;
  double num;
};

// The store of all terms of a domain and its problems. Term ids stay valid for the
// store's lifetime.
class TermStore {
public:
  TermStore();

  static constexpr TermId kNil = 0;

  TermId symbol(SymbolId s);
  TermId number(double v);
  TermId cons(TermId head, TermId tail);
  TermId var(uint32_t index);
  TermId call(SymbolId function, TermId args);
  TermId list(const std::vector<TermId>& items, TermId tail = kNil);
  // Makes room for about `n` more terms, so that reading a large problem does not
  // keep regrowing the store.
  void reserve(std::size_t n);

  const TermNode& node(TermId t) const { return nodes_[t]; }
  TermKind kind(TermId t) const { return nodes_[t].kind; }
  bool ground(TermId t) const { return nodes_[t].ground; }
  bool is_list(TermId t) const { return t == kNil || nodes_[t].kind == TermKind::CONS; }
  TermId head(TermId t) const { return nodes_[t].a; }
  TermId tail(TermId t) const { return nodes_[t].b; }
  SymbolId symbol_of(TermId t) const { return nodes_[t].a; }
  double number_of(TermId t) const { return nodes_[t].num; }

  // Elements of a proper or dotted list; `tail` receives what ends it (kNil if proper).
  std::vector<TermId> elements(TermId list, TermId* tail = nullptr) const;

  SymbolTable& symbols() { return symbols_; }
  const SymbolTable& symbols() const { return symbols_; }
  std::size_t size() const { return nodes_.size(); }

private:
  static uint64_t number_bits(double v);
  static uint64_t hash_of(TermKind kind, uint32_t a, uint32_t b, uint64_t bits);
  uint64_t hash_of(TermId t) const;
  void grow_index();
  TermId intern(const TermNode& n);

  std::vector<TermNode> nodes_;
  // Open addressing over term ids (kEmpty marks a free slot); the key of a slot is the
  // node it points to, so the table costs four bytes a slot.
  std::vector<TermId> index_;
  std::size_t index_used_ = 0;
  std::vector<TermId> symbol_terms_;  // symbol id -> its constant term, or 0 when not made yet
  std::vector<TermId> var_terms_;     // variable index -> its term
  SymbolTable symbols_;
};

// Java's Double.toString, which JSHOP2 uses for every number it prints.
std::string format_number(double v);

}  // namespace chop::lang
