// Packing state: coordination with and without rattlers, porosity and interpenetration
// against a triangular lattice and hand-made contact sets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analyzer/packing.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::analysis {
namespace {

// A triangular lattice of disks of radius R at spacing a = 2R - xi, n columns by m rows (m
// even), filling the box W = n a by H = m a sqrt(3)/2 exactly. The box is periodic in x (as
// the simulator's) and the contacts across the top and bottom are listed too, as if it were
// periodic in y: every disk has its six neighbours and none touches a wall.
Peak triangular_lattice(int n, int m, double R, double xi) {
  Peak p;
  const double a = 2 * R - xi, h = a * std::sqrt(3.0) / 2;
  p.cycle = 1;
  p.mean_radius = R;
  p.width = n * a;
  p.y_bottom = 0.0;
  p.y_top = m * h;
  const auto index = [&](int c, int r) { return static_cast<std::int64_t>(((r + m) % m) * n + (c + n) % n); };
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) {
      p.id.push_back(index(c, r));
      p.x.push_back((c + 0.5 * (r % 2)) * a);
      p.y.push_back((r + 0.5) * h);
      p.radius.push_back(R);
    }
  const auto contact = [&](std::int64_t i, std::int64_t j, double bx, double by) {
    if (i > j) {  // i < j, branch from j to i
      std::swap(i, j);
      bx = -bx, by = -by;
    }
    const double l = std::hypot(bx, by);
    p.ci.push_back(i);
    p.cj.push_back(j);
    p.normal_force.push_back(1e6);  // bears force, whatever the overlap
    p.tangential_force.push_back(0.0);
    p.overlap.push_back(xi);
    p.branch_x.push_back(bx);
    p.branch_y.push_back(by);
    p.normal_x.push_back(bx / l);
    p.normal_y.push_back(by / l);
  };
  // Each grain's right neighbour and its two neighbours in the row above: every pair once.
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) {
      const std::int64_t g = index(c, r);
      const int left_above = r % 2 == 0 ? c - 1 : c;  // odd rows are shifted by a/2
      contact(g, index(c + 1, r), -a, 0.0);
      contact(g, index(left_above, r + 1), a / 2, -h);
      contact(g, index(left_above + 1, r + 1), -a / 2, -h);
    }
  return p;
}

TEST(Coordination, TriangularLatticeHasSixContactsPerGrain) {
  const Peak p = triangular_lattice(6, 4, 0.01, 0.0);
  ASSERT_EQ(p.contacts(), 3u * 24u);
  const Coordination c = coordination(p);
  EXPECT_DOUBLE_EQ(c.Z, 6.0);
  EXPECT_EQ(c.rattlers, 0u);
  EXPECT_DOUBLE_EQ(c.Z_without_rattlers, 6.0);
  for (std::int64_t n : c.contacts_per_grain) EXPECT_EQ(n, 6);
}

// Touching disks (no overlap) in a triangular lattice cover pi R^2 of each cell of area
// 2 sqrt(3) R^2: porosity 1 - pi / (2 sqrt 3) = 0.0931.
TEST(Porosity, TriangularLatticeHasOneMinusPiOverTwoRootThree) {
  const Peak p = triangular_lattice(6, 4, 0.01, 0.0);
  EXPECT_NEAR(void_fraction(p), 1.0 - std::numbers::pi / (2.0 * std::sqrt(3.0)), 1e-14);
  EXPECT_NEAR(void_fraction(p), 0.0931, 5e-5);
}

// Compressed to spacing d = 2R - xi (R = 0.01 m, xi = 0.001 m), each grain shares three lenses
// of area 2 R^2 acos(d / 2R) - (d/2) sqrt(4R^2 - d^2) = 4.18460e-6 m^2 in a cell of area
// d^2 sqrt(3)/2: porosity 1 - (pi R^2 - 3 x 4.18460e-6) / (d^2 sqrt(3)/2) = 0.0352798.
// (No point lies in three disks: d / sqrt 3 = 0.011 > R.)
TEST(Porosity, OverlapLensesAreCountedOnce) {
  const Peak p = triangular_lattice(6, 4, 0.01, 0.001);
  EXPECT_NEAR(void_fraction(p), 0.035279843917530807, 1e-12);
}

TEST(Porosity, LensAndSegmentAreasMatchTheirFormulas) {
  // Two unit disks one radius apart: 2 acos(1/2) - (1/2) sqrt(3) = 2 pi / 3 - sqrt(3) / 2.
  EXPECT_NEAR(lens_area(1, 1, 1), 2 * std::numbers::pi / 3 - std::sqrt(3.0) / 2, 1e-14);
  EXPECT_EQ(lens_area(1, 1, 2), 0.0);
  EXPECT_NEAR(lens_area(1, 0.25, 0.5), std::numbers::pi / 16, 1e-15);  // the small disk inside
  EXPECT_NEAR(segment_area(2, 0), 2 * std::numbers::pi, 1e-14);         // half the disk
  EXPECT_EQ(segment_area(1, 1), 0.0);
  // Unequal disks: the lens is the two caps cut by the common chord, and it is symmetric.
  EXPECT_NEAR(lens_area(1, 0.5, 1.2), lens_area(0.5, 1, 1.2), 1e-15);
}

// Nine grains: a triangle 0-1-2; a chain 0-3-4-5 hanging off it; grain 6 held by grain 2 and
// the bottom wall; grain 7 alone; grain 8 touching 2 and touching 1 without force.
// Force-bearing grain-grain contacts: 0-1, 1-2, 0-2, 0-3, 3-4, 4-5, 2-6, 2-8: Z = 16/9.
// Removal: 5 (1 contact), 7 (0), 8 (1) first; then 4 is left with 1; then 3 with 1; then 0
// keeps 1 and 2 and nothing else falls. Rattlers 3, 4, 5, 7, 8; the backbone 0, 1, 2, 6 has
// the contacts 0-1, 1-2, 0-2, 2-6: Z without rattlers = 2 x 4 / 4 = 2. Grain 6 stays
// because its wall contact counts.
TEST(Coordination, RattlersAreRemovedUntilEveryGrainHasTwoContacts) {
  Peak p;
  p.mean_radius = 0.01;
  p.width = 1.0;
  p.y_top = 1.0;
  for (int g = 0; g < 9; ++g) {
    p.id.push_back(g);
    p.x.push_back(0.1 * g);
    p.y.push_back(0.5);
    p.radius.push_back(0.01);
  }
  const auto contact = [&](std::int64_t i, std::int64_t j, double fn) {
    p.ci.push_back(i);
    p.cj.push_back(j);
    p.normal_force.push_back(fn);
    p.tangential_force.push_back(0);
    p.overlap.push_back(1e-5);
    p.branch_x.push_back(0.02);
    p.branch_y.push_back(0);
    p.normal_x.push_back(1);
    p.normal_y.push_back(0);
  };
  contact(0, 1, 1e5);
  contact(0, 2, 1e5);
  contact(0, 3, 1e5);
  contact(1, 2, 1e5);
  contact(1, 8, 0.0);  // touching, no force
  contact(2, 6, 1e5);
  contact(2, 8, 1e5);
  contact(3, 4, 1e5);
  contact(4, 5, 1e5);
  p.wall_grain = {6};
  p.wall_side = {0};
  p.wall_normal_force = {1e5};
  p.wall_tangential_force = {0};
  p.wall_overlap = {1e-5};

  const Coordination c = coordination(p);
  EXPECT_EQ(c.contacts, 8u);
  EXPECT_DOUBLE_EQ(c.Z, 16.0 / 9.0);
  EXPECT_EQ(c.rattlers, 5u);
  const std::vector<bool> expected{false, false, false, true, true, true, false, true, true};
  EXPECT_EQ(c.rattler, expected);
  EXPECT_EQ(c.backbone_contacts, 4u);
  EXPECT_DOUBLE_EQ(c.Z_without_rattlers, 2.0);
}

// Two contacts and one wall contact of overlap 1e-4 m with Rav = 0.01 m: xi_av = 1e-4 m over the
// grain-grain contacts, 0.01 Rav.
TEST(Interpenetration, IsTheMeanOverlapOfTheGrainContacts) {
  const Peak p = test::small_peak(1);
  const Interpenetration x = interpenetration(p);
  EXPECT_EQ(x.contacts, 2u);
  EXPECT_DOUBLE_EQ(x.mean, 1e-4);
  Report r;
  add_packing(p, 0.5, r);
  EXPECT_DOUBLE_EQ(r.scalars.at("packing").at("xi_av_over_Rav").value, 0.01);
  EXPECT_EQ(r.scalars.at("packing").at("porosity_sample").value, 0.5);
  EXPECT_EQ(r.tables.at("packing/grains").rows(), 3u);
}

// A disk cut by the wall it touches loses the segment beyond it: one disk of radius R = 1 with
// overlap 1 (its centre on the wall) in a 4 x 4 box covers pi / 2, porosity 1 - pi / 32.
TEST(Porosity, PartBeyondAWallIsNotCovered) {
  Peak p;
  p.width = 4;
  p.y_top = 4;
  p.id = {0};
  p.x = {2};
  p.y = {0};
  p.radius = {1};
  p.wall_grain = {0};
  p.wall_side = {0};
  p.wall_normal_force = {1};
  p.wall_tangential_force = {0};
  p.wall_overlap = {1};
  EXPECT_NEAR(void_fraction(p), 1 - std::numbers::pi / 32, 1e-15);
}

}  // namespace
}  // namespace gs::analysis
