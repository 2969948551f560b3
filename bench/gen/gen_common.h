// Shared helpers for the benchmark problem generators: a seeded random
// source that gives the same problems on every platform, and argument parsing.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace chop_bench {

// SplitMix64: tiny, fast, and (unlike std distributions) fully specified,
// so a seed names the same problem everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 1) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  bool chance(unsigned percent) { return below(100) < percent; }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

 private:
  std::uint64_t state_;
};

inline long parse_count(const char* text, const char* what) {
  char* end = nullptr;
  long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0) {
    std::fprintf(stderr, "error: %s must be a non-negative integer, found '%s'\n", what, text);
    std::exit(2);
  }
  return value;
}

// Random towers over the given blocks: each block starts a new tower with
// probability 1/6, so towers average about six blocks.
inline std::vector<std::vector<std::string>> random_towers(std::vector<std::string> blocks, Rng& rng) {
  rng.shuffle(blocks);
  std::vector<std::vector<std::string>> towers;
  for (auto& b : blocks) {
    if (towers.empty() || rng.below(6) == 0) towers.emplace_back();
    towers.back().push_back(std::move(b));
  }
  return towers;
}

}  // namespace chop_bench
