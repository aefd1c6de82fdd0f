#pragma once
// Column<T>: the engine's per-grain and per-pair arrays (std::vector with ColumnAllocator).
// What the allocator does differently from std::allocator, and why:
// - every array starts on a 64-byte boundary (a cache line, an AVX-512 register);
// - an array of 256 KiB or more gets its own mapping, and its start is staggered by a
//   different number of cache lines for each array. The step loop reads up to twenty arrays
//   at the same row k; from page-aligned starts (what malloc gives large blocks) they all
//   fall in the same cache set and evict one another, more of them than L1 and L2 have ways;
// - an array of 4 MiB or more is advised as transparent huge pages (MADV_HUGEPAGE, Linux):
//   fewer TLB misses, and the hardware prefetcher, which stops at page boundaries, streams
//   2 MiB instead of 4 KiB. The kernel may refuse; nothing depends on it but speed.
// Only addresses change: every value, so every bit of a run, is the same as with std::vector.
#include <cstddef>
#include <new>
#include <vector>

namespace gs {
namespace column_memory {
// bytes of storage aligned to 64 bytes; release gives back what acquire(bytes) gave.
void* acquire(std::size_t bytes);
void release(void* p, std::size_t bytes) noexcept;
}  // namespace column_memory

template <class T>
struct ColumnAllocator {
  static_assert(alignof(T) <= 64, "ColumnAllocator aligns to 64 bytes");
  using value_type = T;
  ColumnAllocator() noexcept = default;
  template <class U>
  ColumnAllocator(const ColumnAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(column_memory::acquire(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { column_memory::release(p, n * sizeof(T)); }
  friend bool operator==(const ColumnAllocator&, const ColumnAllocator&) noexcept { return true; }
};

template <class T>
using Column = std::vector<T, ColumnAllocator<T>>;

// Copies to and from the checkpoint library's std::vector columns.
template <class T>
std::vector<T> to_vector(const Column<T>& c) {
  return std::vector<T>(c.begin(), c.end());
}
template <class T>
Column<T> to_column(const std::vector<T>& v) {
  return Column<T>(v.begin(), v.end());
}

}  // namespace gs
