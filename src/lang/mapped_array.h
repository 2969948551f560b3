// A growable array of plain values in a memory mapping of its own.
//
// The term store and the symbol table hold millions of entries that are reached in
// random order while a large problem is read. In a std::vector they cost a TLB miss
// per access (4 KiB pages) and, while growing, a moment with the old and the new copy
// both alive. Here the array asks for transparent huge pages and grows with mremap,
// which moves page mappings instead of copying bytes. Fresh memory reads as zero.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace chop::lang {

// Asks for transparent huge pages over the whole pages of [p, p + bytes), memory of a
// large buffer allocated elsewhere (a std::vector's): filled in order, it then costs a
// page fault per 2 MiB rather than per 4 KiB. Only a hint.
inline void advise_huge_pages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t kPage = 4096;
  auto begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) / kPage * kPage;
  auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / kPage * kPage;
  if (end > begin + (2u << 20)) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

template <class T>
class MappedArray {
  static_assert(std::is_trivially_copyable_v<T>, "elements are moved as bytes");

public:
  MappedArray() = default;
  MappedArray(const MappedArray&) = delete;
  MappedArray& operator=(const MappedArray&) = delete;
  MappedArray(MappedArray&& o) noexcept { swap(o); }
  MappedArray& operator=(MappedArray&& o) noexcept {
    MappedArray(std::move(o)).swap(*this);
    return *this;
  }
  ~MappedArray() {
    if (data_) munmap(data_, bytes(capacity_));
  }

  void swap(MappedArray& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T& back() { return data_[size_ - 1]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

  void push_back(const T& v) {
    if (size_ == capacity_) reserve(capacity_ < 1024 ? 1024 : capacity_ * 2);
    data_[size_++] = v;
  }

  // Address space only: pages that are never written cost no memory.
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    std::size_t new_bytes = bytes(n);
    void* p;
    if (data_) {
      p = mremap(data_, bytes(capacity_), new_bytes, MREMAP_MAYMOVE);
    } else {
      p = mmap(nullptr, new_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    }
    if (p == MAP_FAILED) throw std::bad_alloc();
    // Only a hint: without transparent huge pages the array still works.
    if (new_bytes >= kHugePage) madvise(p, new_bytes, MADV_HUGEPAGE);
    data_ = static_cast<T*>(p);
    capacity_ = new_bytes / sizeof(T);
  }

  // Sets the size to `n`; new elements are zero bytes (the mapping is fresh memory).
  void resize_zeroed(std::size_t n) {
    reserve(n);
    if (n < size_) std::memset(static_cast<void*>(data_ + n), 0, (size_ - n) * sizeof(T));
    size_ = n;
  }

  // Drops elements from the end; their memory reads as zero when the array grows again.
  void truncate(std::size_t n) {
    if (n < size_) resize_zeroed(n);
  }

private:
  static constexpr std::size_t kPage = 4096;
  static constexpr std::size_t kHugePage = 2u << 20;
  static std::size_t bytes(std::size_t n) { return (n * sizeof(T) + kPage - 1) / kPage * kPage; }

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace chop::lang
