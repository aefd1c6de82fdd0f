// The engine's array storage (sim/column.hpp): aligned, staggered, and otherwise a vector.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <set>
#include <vector>

#include "sim/column.hpp"
#include "sim/system.hpp"

namespace gs {
namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(Column, SmallAndLargeArraysStartOnACacheLine) {
  for (std::size_t n : {1u, 7u, 1000u, 40000u, 1000000u}) {
    Column<double> c(n, 1.5);
    EXPECT_EQ(address(c.data()) % 64, 0u) << n << " doubles";
  }
  Column<WallRecord> r(3);
  EXPECT_EQ(address(r.data()) % 64, 0u);
}

TEST(Column, HoldsAndGrowsLikeAVector) {
  // Through every size class: small (aligned new), own mapping (>= 256 KiB), huge pages advised
  // (>= 4 MiB); each reallocation copies the old contents and frees the old storage.
  Column<std::int64_t> c;
  for (std::int64_t k = 0; k < 700000; ++k) c.push_back(3 * k + 1);  // 5.6 MB at the end
  ASSERT_EQ(c.size(), 700000u);
  for (std::size_t k = 0; k < c.size(); k += 9973) ASSERT_EQ(c[k], 3 * static_cast<std::int64_t>(k) + 1);
  const std::vector<std::int64_t> v = to_vector(c);
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), std::int64_t{0}), 3 * (699999LL * 700000 / 2) + 700000);
  Column<std::int64_t> d = to_column(v);
  EXPECT_TRUE(d == c);
  c.clear();
  c.shrink_to_fit();
  EXPECT_EQ(c.capacity(), 0u);
}

TEST(Column, LargeArraysStartOnDifferentCacheSets) {
  // The step loop reads some twenty arrays at the same row. If they all began at the same
  // offset within a 4 KiB page (page-aligned mappings), row k of each would fall in the same
  // L1 set (12 ways on this CPU) and evict the others. Twenty arrays made one after the other
  // must start on twenty different lines of a page.
  std::vector<Column<double>> arrays;
  for (int a = 0; a < 20; ++a) arrays.emplace_back(100000, double(a));  // 800 kB each
  std::set<std::uintptr_t> lines;
  for (const auto& c : arrays) lines.insert(address(c.data()) % 4096 / 64);
  EXPECT_EQ(lines.size(), arrays.size());
  for (int a = 0; a < 20; ++a) EXPECT_EQ(arrays[a][99999], double(a));
}

}  // namespace
}  // namespace gs
