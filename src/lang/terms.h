// Symbols and terms. Every name is interned to an integer; every term is hash-consed,
// so two ground terms are equal exactly when their ids are equal.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lang/mapped_array.h"

namespace chop::lang {

using SymbolId = uint32_t;
using TermId = uint32_t;

// The names of a symbol table, in chunks of 2^16 strings that never move (name()
// hands out references). A large problem has millions of names: a chunk after the
// first is a 2 MiB mapping of its own on a huge page, filled in order, where a
// std::deque would fault in its memory 4 KiB at a time.
class NameList {
public:
  NameList() = default;
  NameList(const NameList&) = delete;
  NameList& operator=(const NameList&) = delete;
  ~NameList();

  const std::string& operator[](std::size_t i) const { return chunks_[i >> kShift][i & kMask]; }
  std::size_t size() const { return size_; }
  void push_back(std::string_view name);
  void assign(std::size_t i, std::string_view name) { chunks_[i >> kShift][i & kMask].assign(name); }
  void truncate(std::size_t n);  // forgets the names from n on

private:
  static constexpr unsigned kShift = 16;
  static constexpr std::size_t kMask = (std::size_t{1} << kShift) - 1;
  std::vector<std::string*> chunks_;
  std::size_t size_ = 0;
};

class SymbolTable {
public:
  SymbolId intern(std::string_view name) { return fold_ ? intern_folding(name) : intern(name, hash(name)); }
  // As intern(), with `hash` = hash(name) already computed by the caller.
  SymbolId intern(std::string_view name, uint64_t hash);
  // Returns UINT32_MAX when the name was never interned.
  SymbolId find(std::string_view name) const { return fold_ ? find_folding(name) : find(name, hash(name)); }
  SymbolId find(std::string_view name, uint64_t hash) const;
  // The name as first interned (in case-insensitive mode, as first written).
  const std::string& name(SymbolId id) const { return names_[id]; }
  // HDDL's names are case-insensitive, as PDDL's are, yet a plan must name them as the
  // files write them (the competition's verifier compares them exactly). From this call
  // on, a name matches every spelling that differs from it in letter case only, and
  // keeps the spelling it was first interned with. JSHOP2 models never call it (their
  // reader folds names to lower case itself, and user function names keep their case).
  void set_case_insensitive();
  bool case_insensitive() const { return fold_; }
  // Case-insensitive mode: from now on the symbol is written `spelling`, a spelling of
  // the same name. A declaration decides how a plan writes what it declares: an object
  // named as a type of another case was declared before it (Ultralight-Cockpit's object
  // windDirectionCondition of type WindDirectionCondition) is written as the object.
  void respell(SymbolId id, std::string_view spelling);
  std::size_t size() const { return names_.size(); }
  // Forgets every symbol from `size` on (see TermStore::truncate).
  void truncate(std::size_t size);
  // Makes room for about `n` more names without regrowing the table.
  void reserve(std::size_t n);

  static uint64_t hash(std::string_view name);
  // A read-only hint for a reader about to intern many names: brings into the cache
  // the slot where the lookup of a name with this hash starts.
  void prefetch_slot(uint64_t hash) const;

private:
  // A slot of the index (open addressing, linear probing), 12 bytes. A name of up to 7
  // bytes is kept in the slot itself, so that the lookup of a short name (most names
  // of a large problem) reads the slot and nothing else; a longer one is kept as its
  // hash, and compared with the name on a match.
  struct __attribute__((packed)) Slot {
    uint64_t key;  // short: the name's bytes, zero-padded, its length in the top byte;
                   // long: its hash with the top byte kLongTag
    uint32_t id1;  // the symbol id plus one; 0 marks a free slot
  };
  static_assert(sizeof(Slot) == 12);
  static constexpr std::size_t kShortName = 7;
  static constexpr uint64_t kLongTag = 0xFF;
  static uint64_t key_of(std::string_view name, uint64_t hash);
  bool matches(const Slot& slot, uint64_t key, std::string_view name) const {
    return slot.key == key && (key >> 56 != kLongTag || same_name(names_[slot.id1 - 1], name));
  }
  bool same_name(std::string_view stored, std::string_view name) const;
  void rebuild(std::size_t slot_count);
  SymbolId intern_folding(std::string_view name);
  SymbolId find_folding(std::string_view name) const;
  NameList names_;
  MappedArray<Slot> slots_;
  bool fold_ = false;  // set_case_insensitive(): keys are of the lower-cased names
};

enum class TermKind : uint8_t {
  NIL,     // the empty list, also written nil
  SYMBOL,  // a constant: a = symbol id
  NUMBER,  // a double: num
  CONS,    // a list cell: a = head, b = tail
  VAR,     // a clause variable: a = its index in the clause
  CALL,    // (call f args...): a = function symbol id (as written), b = argument list
};

// Twelve bytes, as a large initial state holds millions of these. A NUMBER keeps the
// bits of its double in a (low half) and b (high half): read it with number_of().
struct TermNode {
  TermKind kind;
  bool ground;  // neither a VAR nor a CALL anywhere inside: the term is its own value
  uint32_t a;
  uint32_t b;
};

// The store of all terms of a domain and its problems. Term ids stay valid for the
// store's lifetime.
class TermStore {
public:
  TermStore();
  ~TermStore();

  static constexpr TermId kNil = 0;

  TermId symbol(SymbolId s);
  TermId number(double v);
  TermId cons(TermId head, TermId tail);
  TermId var(uint32_t index);
  TermId call(SymbolId function, TermId args);
  TermId list(const std::vector<TermId>& items, TermId tail = kNil);
  // The list of items [first, last) ending in `tail`.
  TermId list(const TermId* first, const TermId* last, TermId tail = kNil);
  // As list(), for items the caller knows to be ground (constants read where variables
  // are rejected): the store does not read each item's node to find out.
  TermId ground_list(const TermId* first, const TermId* last, TermId tail = kNil);
  // Makes room for about `n` more terms, so that reading a large problem does not
  // keep regrowing the store.
  void reserve(std::size_t n);
  // Forgets every term from `size` on, and every symbol from `symbol_count` on: a
  // reader that gave up half-way leaves the store as it found it.
  void truncate(std::size_t size, std::size_t symbol_count);

  // Builds lists of constants in bulk, for the initial state of a large problem. For
  // each k < count, out[k] is the list (c1 ... cn) of the constants of the next
  // lengths[k] names of `names` (taken as written: no case folding). Every symbol,
  // constant and cell is made in the order that intern(), symbol() and ground_list()
  // would make them, list after list; only the table lookups of all the lists are
  // started together, so that their cache misses overlap.
  void ground_name_lists(const std::string_view* names, const uint32_t* lengths, std::size_t count, TermId* out);

  const TermNode& node(TermId t) const { return nodes_[t]; }
  TermKind kind(TermId t) const { return nodes_[t].kind; }
  bool ground(TermId t) const { return nodes_[t].ground; }
  bool is_list(TermId t) const { return t == kNil || nodes_[t].kind == TermKind::CONS; }
  TermId head(TermId t) const { return nodes_[t].a; }
  TermId tail(TermId t) const { return nodes_[t].b; }
  SymbolId symbol_of(TermId t) const { return nodes_[t].a; }
  double number_of(TermId t) const;

  // Elements of a proper or dotted list; `tail` receives what ends it (kNil if proper).
  std::vector<TermId> elements(TermId list, TermId* tail = nullptr) const;

  SymbolTable& symbols() { return symbols_; }
  const SymbolTable& symbols() const { return symbols_; }
  std::size_t size() const { return nodes_.size(); }

private:
  static uint64_t hash_of(TermKind kind, uint32_t a, uint32_t b);
  void rebuild_index(std::size_t slot_count);
  TermId intern(TermKind kind, bool ground, uint32_t a, uint32_t b);
  void prefetch_slot(TermKind kind, uint32_t a, uint32_t b) const;
  // The id in the first slot whose hash matches (head . tail), nodes not compared;
  // UINT32_MAX if none. Brings that node into the cache.
  TermId likely_cons(TermId head, TermId tail) const;
  struct Bulk;  // scratch space of ground_name_lists()
  std::unique_ptr<Bulk> bulk_;

  MappedArray<TermNode> nodes_;
  // Open addressing over term ids: a slot holds the upper half of the term's hash
  // beside its id, so a probe looks at a node only when the hashes agree; 0 is free.
  MappedArray<uint64_t> index_;
  std::vector<TermId> symbol_terms_;  // symbol id -> its constant term, or 0 when not made yet
  std::vector<TermId> var_terms_;     // variable index -> its term
  SymbolTable symbols_;
};

// Java's Double.toString, which JSHOP2 uses for every number it prints.
std::string format_number(double v);

}  // namespace chop::lang
