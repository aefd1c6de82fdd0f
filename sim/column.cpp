#include "sim/column.hpp"

#include <sys/mman.h>

#include <atomic>
#include <cstdint>

namespace gs::column_memory {
namespace {

constexpr std::size_t kLine = 64;
constexpr std::size_t kOwnMapping = std::size_t{256} << 10;  // from here on: a mapping of its own
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kAdviseHuge = std::size_t{4} << 20;    // from here on: huge pages advised
// Staggers: the n-th large array starts (1 + 17 n mod 1024) lines after a 2 MiB boundary.
// 17 is odd, so any 64 arrays in a row start on 64 different lines of a 4 KiB page (L1's set
// index) and any 1024 on different lines of 64 KiB (L2's, 1 MiB with 16 ways).
constexpr std::size_t kStaggerLines = 1024;
std::atomic<std::size_t> next_stagger{0};

// What release needs to unmap, stored in the line before the array.
struct Header {
  void* base;
  std::size_t length;
};
static_assert(sizeof(Header) <= kLine);

std::uintptr_t align_up(std::uintptr_t a, std::size_t to) { return (a + to - 1) & ~(std::uintptr_t{to} - 1); }

}  // namespace

void* acquire(std::size_t bytes) {
  if (bytes < kOwnMapping) return ::operator new(bytes, std::align_val_t{kLine});
  const std::size_t n = next_stagger.fetch_add(1, std::memory_order_relaxed);
  const std::size_t offset = kLine * (1 + (17 * n) % kStaggerLines);
  const std::size_t length = bytes + offset + kHugePage;  // room to start on a 2 MiB boundary
  void* base = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (base == MAP_FAILED) throw std::bad_alloc();
  const std::uintptr_t start = align_up(reinterpret_cast<std::uintptr_t>(base), kHugePage);
#ifdef MADV_HUGEPAGE
  // Whole huge pages inside [start, end of the array) only: the tail stays in small pages, so
  // an array's unused capacity never becomes resident as a 2 MiB page.
  if (bytes >= kAdviseHuge)
    madvise(reinterpret_cast<void*>(start), (offset + bytes) & ~(kHugePage - 1), MADV_HUGEPAGE);
#endif
  auto* p = reinterpret_cast<unsigned char*>(start + offset);
  *reinterpret_cast<Header*>(p - kLine) = Header{base, length};
  return p;
}

void release(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) return;
  if (bytes < kOwnMapping) {
    ::operator delete(p, std::align_val_t{kLine});
    return;
  }
  const Header h = *reinterpret_cast<const Header*>(static_cast<unsigned char*>(p) - kLine);
  munmap(h.base, h.length);
}

}  // namespace gs::column_memory
