// Memory for the search's long stacks (state slots and undo log, bindings, trail,
// choicepoints, frames). A long plan grows them to tens of megabytes, and on a
// virtual machine every fresh 4 KiB page costs a fault that takes microseconds: at
// 6,400 blocks the faults were a tenth of the run. Blocks from kHugeFrom bytes up
// come straight from mmap, 2 MiB-aligned and marked for transparent huge pages, so
// the kernel maps them 2 MiB at a time (one fault instead of 512) and the TLB
// covers them with few entries. Smaller blocks use the ordinary heap.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

namespace chop::state {

namespace detail {
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer checks only heap blocks: under it, everything stays on the heap.
inline constexpr std::size_t kHugeFrom = SIZE_MAX;
#else
inline constexpr std::size_t kHugeFrom = std::size_t{256} << 10;
#endif

inline std::size_t huge_length(std::size_t bytes) { return (bytes + kHugePage - 1) & ~(kHugePage - 1); }

inline void* map_huge(std::size_t bytes) {
  std::size_t length = huge_length(bytes);
  // Map one huge page more than needed and trim both ends to a 2 MiB boundary.
  void* raw = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  auto start = reinterpret_cast<std::uintptr_t>(raw);
  std::uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > start) munmap(raw, aligned - start);
  std::size_t tail = (start + length + kHugePage) - (aligned + length);
  if (tail > 0) munmap(reinterpret_cast<void*>(aligned + length), tail);
  auto* p = reinterpret_cast<void*>(aligned);
  madvise(p, length, MADV_HUGEPAGE);  // advice only: without huge pages it still works
  return p;
}
}  // namespace detail

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    std::size_t bytes = n * sizeof(T);
    if (bytes < detail::kHugeFrom) return static_cast<T*>(::operator new(bytes));
    return static_cast<T*>(detail::map_huge(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    std::size_t bytes = n * sizeof(T);
    if (bytes < detail::kHugeFrom) ::operator delete(p);
    else munmap(p, detail::huge_length(bytes));
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

// A std::vector for the search's stacks. Once one outgrows kJumpFrom it goes straight
// to a huge-page block instead of doubling through the heap: the steps in between
// would each fault their pages in, and most stacks of a real search get that big.
// (push_back, emplace_back and resize are the growing calls the search makes.)
template <typename T>
class BigVector : public std::vector<T, HugePageAllocator<T>> {
  using Base = std::vector<T, HugePageAllocator<T>>;

public:
  using Base::Base;
  void push_back(const T& v) {
    make_room(this->size() + 1);
    Base::push_back(v);
  }
  template <typename... Args>
  T& emplace_back(Args&&... args) {
    make_room(this->size() + 1);
    return Base::emplace_back(std::forward<Args>(args)...);
  }
  void resize(std::size_t n) {
    make_room(n);
    Base::resize(n);
  }
  void resize(std::size_t n, const T& v) {
    make_room(n);
    Base::resize(n, v);
  }

private:
  static constexpr std::size_t kJumpFrom = std::size_t{32} << 10;
  // From kJumpFrom on, grow to whole huge pages: the mapping holds them anyway, and
  // a 2 MiB block then serves every size up to 2 MiB without moving.
  void make_room(std::size_t n) {
    if (n <= this->capacity()) return;
    if constexpr (detail::kHugeFrom != SIZE_MAX) {
      std::size_t bytes = std::max(n, 2 * this->capacity()) * sizeof(T);
      if (n * sizeof(T) >= kJumpFrom) this->reserve(detail::huge_length(bytes) / sizeof(T));
    }
  }
};

}  // namespace chop::state
