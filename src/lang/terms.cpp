#include "lang/terms.h"

#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstring>
#include <new>

#include <sys/mman.h>

namespace chop::lang {

namespace {

// Word-at-a-time: symbol names are short, and a large problem hashes millions of them.
uint64_t name_hash(std::string_view s) {
  uint64_t h = 0x9E3779B97F4A7C15ull ^ s.size();
  std::size_t i = 0;
  for (; i + 8 <= s.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, s.data() + i, 8);
    h = (h ^ w) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  uint64_t w = 0;
  std::memcpy(&w, s.data() + i, s.size() - i);
  h = (h ^ w) * 0x94D049BB133111EBull;
  return h ^ (h >> 29);
}

// A slot of an index: the hash's upper half (made non-zero, as 0 marks a free slot)
// above a 32-bit id. The lower half of the hash picks the first slot to probe.
uint64_t slot_of(uint64_t hash, uint32_t id) { return (hash | (1ull << 32)) >> 32 << 32 | id; }
bool slot_matches(uint64_t slot, uint64_t hash) { return (slot >> 32) == ((hash | (1ull << 32)) >> 32); }
uint32_t slot_id(uint64_t slot) { return static_cast<uint32_t>(slot); }
// Maps the hash's lower half onto [0, size) without needing a power-of-two size.
std::size_t first_slot(uint64_t hash, std::size_t size) { return static_cast<std::size_t>((hash & 0xFFFFFFFFull) * size >> 32); }

// Tables grow past three quarters full: a probe scans adjacent slots and compares
// keys only on equal hashes, so a fuller table costs little and saves memory.
bool too_full(std::size_t used, std::size_t slots) { return used * 4 >= slots * 3; }

// Room for `used` entries, sized to fit rather than to a power of two: the caller's
// count is an estimate already, and an index of millions is costly to overshoot.
std::size_t slots_for(std::size_t used, std::size_t slots) {
  if (!too_full(used, slots)) return slots;
  return used / 3 * 4 + 64;
}

template <class Hash>
void fill_index(MappedArray<uint64_t>& index, std::size_t slot_count, std::size_t count, Hash hash) {
  MappedArray<uint64_t> fresh;
  fresh.resize_zeroed(slot_count);
  // Hashes are computed a few ids ahead so that the slots' cache lines are on their way.
  constexpr std::size_t kAhead = 16;
  uint64_t ahead[kAhead];
  for (std::size_t id = 0; id < count && id < kAhead; ++id) {
    ahead[id] = hash(id);
    __builtin_prefetch(&fresh[first_slot(ahead[id], slot_count)], 1);
  }
  for (std::size_t id = 0; id < count; ++id) {
    uint64_t h = ahead[id % kAhead];
    if (id + kAhead < count) {
      ahead[id % kAhead] = hash(id + kAhead);
      __builtin_prefetch(&fresh[first_slot(ahead[id % kAhead], slot_count)], 1);
    }
    std::size_t i = first_slot(h, slot_count);
    while (fresh[i] != 0)
      if (++i == slot_count) i = 0;
    fresh[i] = slot_of(h, static_cast<uint32_t>(id));
  }
  index = std::move(fresh);
}

// The bytes of a name of at most 8 bytes as a zero-padded little-endian word, read
// with loads that stay inside the name (it may end a file mapping).
uint64_t short_key(const char* p, std::size_t len) {
  auto byte = [&](std::size_t i) { return static_cast<uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i); };
  if (len >= 4) {
    uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + len - 4, 4);
    // The two loads overlap for len < 8; the overlapping bytes land where they belong.
    return uint64_t{lo} | uint64_t{hi} << (8 * (len - 4));
  }
  if (len == 0) return 0;
  return byte(0) | byte(len / 2) | byte(len - 1);
}

uint64_t mix(uint64_t h) {
  h = (h ^ (h >> 31)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 29)) * 0x94D049BB133111EBull;
  return h ^ (h >> 32);
}

constexpr std::size_t kHugePage = 2u << 20;

// A mapping of `bytes` (a multiple of 2 MiB) that starts on a 2 MiB boundary, so that
// huge pages can back all of it.
void* map_huge(std::size_t bytes) {
  void* p = mmap(nullptr, bytes + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  auto start = reinterpret_cast<std::uintptr_t>(p);
  auto aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > start) munmap(p, aligned - start);
  munmap(reinterpret_cast<void*>(aligned + bytes), start + kHugePage - aligned);
  madvise(reinterpret_cast<void*>(aligned), bytes, MADV_HUGEPAGE);
  return reinterpret_cast<void*>(aligned);
}
}  // namespace

void NameList::push_back(std::string_view name) {
  std::size_t k = size_ & kMask;
  if (k == 0 && (size_ >> kShift) == chunks_.size()) {
    constexpr std::size_t bytes = sizeof(std::string) << kShift;
    // The first chunk takes ordinary memory: most tables never need a second.
    void* p = chunks_.empty() ? ::operator new(bytes) : map_huge(bytes);
    chunks_.push_back(static_cast<std::string*>(p));
  }
  new (&chunks_[size_ >> kShift][k]) std::string(name);
  ++size_;
}

void NameList::truncate(std::size_t n) {
  while (size_ > n) {
    --size_;
    chunks_[size_ >> kShift][size_ & kMask].~basic_string();
  }
  // Chunks left empty are given back, but for the first.
  std::size_t keep = size_ == 0 ? 1 : ((size_ - 1) >> kShift) + 1;
  while (chunks_.size() > keep) {
    munmap(chunks_.back(), sizeof(std::string) << kShift);
    chunks_.pop_back();
  }
}

NameList::~NameList() {
  truncate(0);
  if (!chunks_.empty()) ::operator delete(chunks_[0]);
}

uint64_t SymbolTable::hash(std::string_view name) {
  if (name.size() <= kShortName) return mix(key_of(name, 0) * 0x9E3779B97F4A7C15ull);
  return name_hash(name);
}

uint64_t SymbolTable::key_of(std::string_view name, uint64_t hash) {
  if (name.size() <= kShortName) return short_key(name.data(), name.size()) | uint64_t{name.size()} << 56;
  return hash | kLongTag << 56;
}

namespace {
bool has_upper(std::string_view s) {
  for (char c : s)
    if (c >= 'A' && c <= 'Z') return true;
  return false;
}
std::string lower_cased(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}
bool equal_folded(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}
}  // namespace

bool SymbolTable::same_name(std::string_view stored, std::string_view name) const { return fold_ ? equal_folded(stored, name) : stored == name; }

void SymbolTable::respell(SymbolId id, std::string_view spelling) {
  // Same length and same folded bytes: the slot's key stays right, and the stored
  // string keeps its buffer, so views of it stay valid.
  if (fold_ && names_[id] != spelling && equal_folded(names_[id], spelling)) names_.assign(id, spelling);
}

void SymbolTable::set_case_insensitive() {
  if (fold_) return;
  fold_ = true;
  if (!slots_.empty()) rebuild(slots_.size());
}

// Case-insensitive mode: the slot's key and hash are those of the lower-cased name
// (a short name's key holds its bytes, so those are folded too); the name is kept as
// written.
SymbolId SymbolTable::intern_folding(std::string_view name) {
  if (!has_upper(name)) return intern(name, hash(name));
  const std::string folded = lower_cased(name);
  if (slots_.empty() || too_full(names_.size() + 1, slots_.size())) rebuild(slots_.empty() ? 256 : slots_.size() * 2);
  const uint64_t h = hash(folded);
  const uint64_t key = key_of(folded, h);
  std::size_t n = slots_.size();
  for (std::size_t i = first_slot(h, n);; i = i + 1 == n ? 0 : i + 1) {
    Slot& slot = slots_[i];
    if (slot.id1 == 0) {
      auto id = static_cast<SymbolId>(names_.size());
      names_.push_back(name);
      slot = {key, id + 1};
      return id;
    }
    if (matches(slot, key, name)) return slot.id1 - 1;
  }
}

SymbolId SymbolTable::find_folding(std::string_view name) const {
  if (!has_upper(name)) return find(name, hash(name));
  const std::string folded = lower_cased(name);
  return find(folded, hash(folded));
}

SymbolId SymbolTable::intern(std::string_view name, uint64_t h) {
  if (fold_ && has_upper(name)) return intern_folding(name);
  if (slots_.empty() || too_full(names_.size() + 1, slots_.size())) rebuild(slots_.empty() ? 256 : slots_.size() * 2);
  const uint64_t key = key_of(name, h);
  std::size_t n = slots_.size();
  for (std::size_t i = first_slot(h, n);; i = i + 1 == n ? 0 : i + 1) {
    Slot& slot = slots_[i];
    if (slot.id1 == 0) {
      auto id = static_cast<SymbolId>(names_.size());
      names_.push_back(name);
      slot = {key, id + 1};
      return id;
    }
    if (matches(slot, key, name)) return slot.id1 - 1;
  }
}

SymbolId SymbolTable::find(std::string_view name, uint64_t h) const {
  if (slots_.empty()) return UINT32_MAX;
  const uint64_t key = key_of(name, h);
  std::size_t n = slots_.size();
  for (std::size_t i = first_slot(h, n);; i = i + 1 == n ? 0 : i + 1) {
    const Slot& slot = slots_[i];
    if (slot.id1 == 0) return UINT32_MAX;
    if (matches(slot, key, name)) return slot.id1 - 1;
  }
}

void SymbolTable::rebuild(std::size_t slot_count) {
  MappedArray<Slot> fresh;
  fresh.resize_zeroed(slot_count);
  for (std::size_t id = 0; id < names_.size(); ++id) {
    const std::string& written = names_[id];
    const std::string folded = fold_ && has_upper(written) ? lower_cased(written) : std::string();
    const std::string_view name = folded.empty() ? std::string_view(written) : std::string_view(folded);
    uint64_t h = hash(name);
    std::size_t i = first_slot(h, slot_count);
    while (fresh[i].id1 != 0)
      if (++i == slot_count) i = 0;
    fresh[i] = {key_of(name, h), static_cast<uint32_t>(id + 1)};
  }
  slots_ = std::move(fresh);
}

void SymbolTable::reserve(std::size_t n) {
  std::size_t want = slots_for(names_.size() + n, slots_.size());
  if (want != slots_.size()) rebuild(want);
}

void SymbolTable::prefetch_slot(uint64_t hash) const {
  if (!slots_.empty()) __builtin_prefetch(&slots_[first_slot(hash, slots_.size())]);
}

void SymbolTable::truncate(std::size_t size) {
  if (size >= names_.size()) return;
  names_.truncate(size);
  rebuild(slots_.size());
}

namespace {
uint64_t number_bits(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 are one number
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}
}  // namespace

TermStore::TermStore() {
  nodes_.push_back({TermKind::NIL, true, 0, 0});
  rebuild_index(1024);
}

void TermStore::reserve(std::size_t n) {
  nodes_.reserve(nodes_.size() + n);
  std::size_t want = slots_for(nodes_.size() + n, index_.size());
  if (want != index_.size()) rebuild_index(want);
}

void TermStore::truncate(std::size_t size, std::size_t symbol_count) {
  if (size < nodes_.size()) {
    nodes_.truncate(size);
    for (TermId& t : symbol_terms_)
      if (t >= size) t = 0;
    for (TermId& t : var_terms_)
      if (t >= size) t = 0;
    rebuild_index(index_.size());
  }
  if (symbol_terms_.size() > symbol_count) symbol_terms_.resize(symbol_count);
  symbols_.truncate(symbol_count);
}

double TermStore::number_of(TermId t) const {
  const TermNode& n = nodes_[t];
  uint64_t bits = static_cast<uint64_t>(n.b) << 32 | n.a;
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// Inlined: every term made or looked up hashes its node once.
__attribute__((always_inline)) inline uint64_t TermStore::hash_of(TermKind kind, uint32_t a, uint32_t b) {
  uint64_t h = (static_cast<uint64_t>(a) << 32 | b) * 0x9E3779B97F4A7C15ull;
  h ^= (static_cast<uint64_t>(kind) + 1) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 32);
}

void TermStore::prefetch_slot(TermKind kind, uint32_t a, uint32_t b) const {
  __builtin_prefetch(&index_[first_slot(hash_of(kind, a, b), index_.size())]);
}

TermId TermStore::likely_cons(TermId head, TermId tail) const {
  uint64_t h = hash_of(TermKind::CONS, head, tail);
  std::size_t n = index_.size();
  for (std::size_t i = first_slot(h, n);; i = i + 1 == n ? 0 : i + 1) {
    uint64_t slot = index_[i];
    if (slot == 0) return UINT32_MAX;
    if (slot_matches(slot, h)) {
      __builtin_prefetch(&nodes_[slot_id(slot)]);
      return slot_id(slot);
    }
  }
}

// ---- bulk building --------------------------------------------------------------------
// Building a list of constants looks up each name and then each cell in tables far
// larger than the cache, and each lookup waits for the one before. For a batch of lists,
// the passes below work out which entries the build will read or fill and touch them a
// stage at a time, so that the misses overlap. The passes only read, and what they find
// about cells is a guess (hashes are not checked against nodes); the build that follows
// makes everything in order and checks it all.

struct TermStore::Bulk {
  static constexpr uint32_t kUnknown = UINT32_MAX;
  struct Element {  // one name of a list of the batch
    std::string_view name;
    uint64_t hash;
    SymbolId symbol;  // its id, if interned already
    TermId term;      // its constant, if made already
  };
  struct List {
    uint32_t first, count;
    uint32_t known_cells;  // cells, innermost first, found in the store
    TermId outer_known;    // the outermost of these (kNil if none)
  };
  std::vector<Element> elements;
  std::vector<List> lists;
  std::vector<TermId> items;
  // Symbols and terms the batch will make, as predicted: a small open-addressed map
  // from a key to the id it will get, emptied for each batch by a new stamp.
  struct Predicted {
    uint64_t key;
    uint32_t id;
    uint32_t stamp;
  };
  std::array<Predicted, 2048> predicted{};
  uint32_t stamp = 0;

  // The entry for `key`; `inserted` tells whether it is new in this batch.
  uint32_t& predict(uint64_t key, bool& inserted) {
    std::size_t i = (key * 0x9E3779B97F4A7C15ull) >> 53;
    for (;; i = (i + 1) & (predicted.size() - 1)) {
      Predicted& p = predicted[i];
      if (p.stamp != stamp) {
        p = {key, kUnknown, stamp};
        inserted = true;
        return p.id;
      }
      if (p.key == key) {
        inserted = false;
        return p.id;
      }
    }
  }
};

TermStore::~TermStore() = default;

void TermStore::ground_name_lists(const std::string_view* names, const uint32_t* lengths, std::size_t count, TermId* out) {
  if (!bulk_) bulk_ = std::make_unique<Bulk>();
  Bulk& b = *bulk_;
  constexpr uint32_t kUnknown = Bulk::kUnknown;
  b.lists.clear();
  std::size_t total = 0;
  for (std::size_t k = 0; k < count; ++k) {
    b.lists.push_back({static_cast<uint32_t>(total), lengths[k], 0, kNil});
    total += lengths[k];
  }
  b.elements.resize(total);
  // 1. Hash each name and fetch the slot where its lookup starts.
  for (std::size_t k = 0; k < total; ++k) {
    Bulk::Element& e = b.elements[k];
    e.name = names[k];
    e.hash = SymbolTable::hash(e.name);
    symbols_.prefetch_slot(e.hash);
  }
  // 2. Symbol ids, exact; fetch their constants.
  for (Bulk::Element& e : b.elements) {
    e.symbol = symbols_.find(e.name, e.hash);
    e.term = kUnknown;
    if (e.symbol != kUnknown && e.symbol < symbol_terms_.size()) __builtin_prefetch(&symbol_terms_[e.symbol]);
  }
  for (Bulk::Element& e : b.elements)
    if (e.symbol != kUnknown && e.symbol < symbol_terms_.size() && symbol_terms_[e.symbol] != 0) e.term = symbol_terms_[e.symbol];
  // 3. Cells that exist already, innermost first: each level needs the one below.
  for (uint32_t level = 0;; ++level) {
    bool any = false;
    for (Bulk::List& l : b.lists) {
      if (l.known_cells != level || level >= l.count) continue;
      TermId head = b.elements[l.first + l.count - 1 - level].term;
      if (head == kUnknown) continue;
      prefetch_slot(TermKind::CONS, head, l.outer_known);
      any = true;
    }
    if (!any) break;
    for (Bulk::List& l : b.lists) {
      if (l.known_cells != level || level >= l.count) continue;
      TermId head = b.elements[l.first + l.count - 1 - level].term;
      if (head == kUnknown) continue;
      TermId cell = likely_cons(head, l.outer_known);
      if (cell == kUnknown) continue;
      l.outer_known = cell;
      l.known_cells = level + 1;
    }
  }
  // 4. Replay the order of creation to predict the ids of new symbols and terms, and
  // fetch the slots where the new ones will be entered.
  ++b.stamp;
  uint32_t next_symbol = static_cast<uint32_t>(symbols_.size());
  uint32_t next_term = static_cast<uint32_t>(nodes_.size());
  for (const Bulk::List& l : b.lists) {
    b.items.clear();
    for (uint32_t k = l.first; k < l.first + l.count; ++k) {
      const Bulk::Element& e = b.elements[k];
      bool inserted;
      SymbolId s = e.symbol;
      if (s == kUnknown) {  // a new symbol, unless the batch made it already
        uint32_t& id = b.predict(e.hash, inserted);
        if (inserted) id = next_symbol++;
        s = id;
      }
      TermId t = e.term;
      if (t == kUnknown) {
        uint32_t& id = b.predict(uint64_t{1} << 63 | s, inserted);
        if (inserted) {
          id = next_term++;
          prefetch_slot(TermKind::SYMBOL, s, 0);
        }
        t = id;
      }
      b.items.push_back(t);
    }
    TermId tail = l.outer_known;
    for (uint32_t level = l.known_cells; level < l.count; ++level) {
      TermId head = b.items[l.count - 1 - level];
      bool inserted;
      uint32_t& id = b.predict(uint64_t{head} << 32 | tail, inserted);
      if (inserted) {
        id = next_term++;
        prefetch_slot(TermKind::CONS, head, tail);
      }
      tail = id;
    }
  }
  // 5. The build: each list's names in order, each interned and made a constant, then
  // its cells innermost first, exactly as intern(), symbol() and ground_list() do.
  for (std::size_t k = 0; k < count; ++k) {
    const Bulk::List& l = b.lists[k];
    b.items.clear();
    for (uint32_t i = l.first; i < l.first + l.count; ++i) {
      const Bulk::Element& e = b.elements[i];
      if (e.term != kUnknown) {
        b.items.push_back(e.term);
        continue;
      }
      SymbolId s = e.symbol != kUnknown ? e.symbol : symbols_.intern(e.name, e.hash);
      b.items.push_back(symbol(s));
    }
    out[k] = ground_list(b.items.data(), b.items.data() + b.items.size());
  }
}

void TermStore::rebuild_index(std::size_t slot_count) {
  fill_index(index_, slot_count, nodes_.size(), [&](std::size_t id) {
    const TermNode& n = nodes_[id];
    return hash_of(n.kind, n.a, n.b);
  });
}

TermId TermStore::intern(TermKind kind, bool ground, uint32_t a, uint32_t b) {
  uint64_t h = hash_of(kind, a, b);
  std::size_t n = index_.size();
  for (std::size_t i = first_slot(h, n);; i = i + 1 == n ? 0 : i + 1) {
    uint64_t slot = index_[i];
    if (slot == 0) {
      auto id = static_cast<TermId>(nodes_.size());
      nodes_.push_back({kind, ground, a, b});
      index_[i] = slot_of(h, id);
      if (too_full(nodes_.size(), n)) rebuild_index(n * 2);
      return id;
    }
    if (slot_matches(slot, h)) {
      const TermNode& m = nodes_[slot_id(slot)];
      if (m.kind == kind && m.a == a && m.b == b) return slot_id(slot);
    }
  }
}

TermId TermStore::symbol(SymbolId s) {
  if (s < symbol_terms_.size() && symbol_terms_[s] != 0) return symbol_terms_[s];
  TermId t = intern(TermKind::SYMBOL, true, s, 0);
  if (s >= symbol_terms_.size()) symbol_terms_.resize(s + 1, 0);
  symbol_terms_[s] = t;
  return t;
}

TermId TermStore::number(double v) {
  uint64_t bits = number_bits(v);
  return intern(TermKind::NUMBER, true, static_cast<uint32_t>(bits), static_cast<uint32_t>(bits >> 32));
}

TermId TermStore::cons(TermId head, TermId tail) {
  return intern(TermKind::CONS, nodes_[head].ground && nodes_[tail].ground, head, tail);
}

TermId TermStore::var(uint32_t index) {
  if (index < var_terms_.size() && var_terms_[index] != 0) return var_terms_[index];
  TermId t = intern(TermKind::VAR, false, index, 0);
  if (index >= var_terms_.size()) var_terms_.resize(index + 1, 0);
  var_terms_[index] = t;
  return t;
}

TermId TermStore::call(SymbolId function, TermId args) {
  return intern(TermKind::CALL, false, function, args);  // never "ground": it must be evaluated
}

TermId TermStore::list(const std::vector<TermId>& items, TermId tail) { return list(items.data(), items.data() + items.size(), tail); }

TermId TermStore::list(const TermId* first, const TermId* last, TermId tail) {
  TermId t = tail;
  while (last != first) t = cons(*--last, t);
  return t;
}

TermId TermStore::ground_list(const TermId* first, const TermId* last, TermId tail) {
  assert(nodes_[tail].ground);
  TermId t = tail;
  while (last != first) {
    --last;
    assert(nodes_[*last].ground);
    t = intern(TermKind::CONS, true, *last, t);
  }
  return t;
}

std::vector<TermId> TermStore::elements(TermId list, TermId* tail) const {
  std::vector<TermId> out;
  while (nodes_[list].kind == TermKind::CONS) {
    out.push_back(nodes_[list].a);
    list = nodes_[list].b;
  }
  if (tail) *tail = list;
  return out;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  // Shortest digits that read back to the same double, as Java prints them.
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string sci(buf, res.ptr);  // d[.ddd]e[+-]xx
  bool negative = sci[0] == '-';
  if (negative) sci.erase(0, 1);
  auto epos = sci.find('e');
  std::string mantissa = sci.substr(0, epos);
  int exponent = std::stoi(sci.substr(epos + 1));
  std::string digits;
  for (char c : mantissa)
    if (c != '.') digits += c;
  std::string out = negative ? "-" : "";
  double mag = std::fabs(v);
  if (mag >= 1e-3 && mag < 1e7) {
    if (exponent >= 0) {
      std::string intpart = digits.substr(0, std::min<std::size_t>(digits.size(), exponent + 1));
      while (intpart.size() < static_cast<std::size_t>(exponent + 1)) intpart += '0';
      std::string frac = digits.size() > static_cast<std::size_t>(exponent + 1) ? digits.substr(exponent + 1) : "0";
      out += intpart + "." + frac;
    } else {
      out += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    }
  } else {
    out += digits.substr(0, 1) + "." + (digits.size() > 1 ? digits.substr(1) : "0") + "E" + std::to_string(exponent);
  }
  return out;
}

}  // namespace chop::lang
