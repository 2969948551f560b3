// The keys of loop detection (search/planner.cpp): a search node's 128-bit key, kept as a
// sum over the node's elements, and the open-addressing set of the keys seen.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace chop::search {

// A search node's key is a 128-bit sum over its elements: the state's atoms, its
// protections and the remaining network's tasks, each mapped through two keyed mixers.
// A sum is kept incrementally in O(1) a change and undone by restoring saved values.
// Two different nodes get the same key with probability about 2^-128 per pair (the
// summands are pseudo-random and independent in each half); a search of 10^9 nodes on
// paths of 10^6 compares fewer than 2^50 pairs, so a wrong prune has odds below 2^-78.
// That is why a repeat is trusted on its key and no snapshot of the node is kept.
struct NodeKey {
  uint64_t a = 0, b = 0;
  bool operator==(const NodeKey& o) const { return a == o.a && b == o.b; }
};
struct NodeKeyHash {
  std::size_t operator()(const NodeKey& k) const { return static_cast<std::size_t>(k.a); }
};

// The keys of loop detection: open addressing in one array (linear probing, at most
// three quarters full), so that a search that has seen millions of nodes frees them in one go
// when it ends (a node-per-key set took seconds to free after a long search, which
// overran --time-limit) and a lookup touches one cache line. The all-zero key marks an
// empty slot; a real key that happens to be zero is kept aside in `has_zero_`.
class KeySet {
public:
  // Adds `k`; false if it was there already.
  bool insert(const NodeKey& k) {
    if (is_zero(k)) return !std::exchange(has_zero_, true);
    if (too_full(size_ + 1)) grow();
    std::size_t i = slot_of(k);
    for (; !is_zero(slots_[i]); i = (i + 1) & mask_)
      if (slots_[i] == k) return false;
    slots_[i] = k;
    ++size_;
    return true;
  }
  // Removes `k` if present, shifting back the keys of its probe run so that no lookup
  // stops early at the hole.
  void erase(const NodeKey& k) {
    if (is_zero(k)) {
      has_zero_ = false;
      return;
    }
    if (slots_.empty()) return;
    std::size_t i = slot_of(k);
    for (; !(slots_[i] == k); i = (i + 1) & mask_)
      if (is_zero(slots_[i])) return;
    for (std::size_t j = (i + 1) & mask_; !is_zero(slots_[j]); j = (j + 1) & mask_) {
      const std::size_t home = slot_of(slots_[j]);
      // slots_[j] may move to the hole at i unless its home lies cyclically in (i, j].
      if (((j - home) & mask_) >= ((j - i) & mask_)) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i] = NodeKey{};
    --size_;
  }
  // The bytes the table the next insert would grow into takes (0 if it would not grow):
  // the old table is freed once its keys have moved, so growing costs this much more.
  std::size_t growth_bytes() const { return too_full(size_ + 1) ? (slots_.empty() ? 1024 : slots_.size() * 2) * sizeof(NodeKey) : 0; }

private:
  // At most three quarters full: a key costs 21 to 43 bytes, and a probe for a key not
  // there (most are new) scans a few slots of one or two cache lines.
  bool too_full(std::size_t keys) const { return keys * 4 > slots_.size() * 3; }
  static bool is_zero(const NodeKey& k) { return k.a == 0 && k.b == 0; }
  std::size_t slot_of(const NodeKey& k) const { return static_cast<std::size_t>(k.a ^ (k.b >> 7)) & mask_; }
  void grow() {
    std::vector<NodeKey> old(slots_.empty() ? 1024 : slots_.size() * 2);
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const NodeKey& k : old)
      if (!is_zero(k)) insert(k);
  }
  std::vector<NodeKey> slots_;
  std::size_t mask_ = 0, size_ = 0;
  bool has_zero_ = false;
};

inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
// Element families (state atom, protection, task at a position, structure) get distinct tags.
enum : uint64_t { kAtomTag = 1, kProtectTag = 2, kTaskTag = 3, kListTag = 4, kCallTag = 5 };
inline NodeKey element_key(uint64_t tag, uint64_t x, uint64_t y = 0) {
  uint64_t base = (tag << 60) ^ (x * 0x9E3779B97F4A7C15ull) ^ (y * 0xC2B2AE3D27D4EB4Full);
  return {mix64(base ^ 0x243F6A8885A308D3ull), mix64(base ^ 0x13198A2E03707344ull) * 0xA4093822299F31D1ull + 1};
}
inline void add_key(NodeKey& k, const NodeKey& e) {
  k.a += e.a;
  k.b += e.b;
}
inline void sub_key(NodeKey& k, const NodeKey& e) {
  k.a -= e.a;
  k.b -= e.b;
}

}  // namespace chop::search
