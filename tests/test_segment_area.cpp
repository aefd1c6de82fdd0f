// The areas behind the void fraction the samples record (sim/measure.cpp): the circular
// segment of a disk and the lens of two overlapping disks. Thin segments use a series (exact
// to rounding for u = delta / r <= 0.3) instead of the closed form, which cancels there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/measure.hpp"
#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

// An independent reference in 64-bit-mantissa long double: the segment of half-angle theta
// has area (r^2 / 2) (phi - sin phi) with phi = 2 theta = 4 asin(sqrt(u / 2)) (no cancellation
// in phi), and phi - sin phi = sum_{k>=1} (-1)^(k+1) phi^(2k+1) / (2k+1)! summed term by term
// for phi < 1 (the series in phi, not the series in u under test); directly above.
long double reference(long double r, long double delta) {
  const long double u = delta / r;
  const long double phi = 4.0L * std::asin(std::sqrt(u / 2.0L));
  long double f = 0.0L;
  if (phi < 1.0L) {
    long double term = phi * phi * phi / 6.0L;  // k = 1
    for (int k = 1; k < 30; ++k) {
      f += term;
      term *= -phi * phi / ((2.0L * k + 2.0L) * (2.0L * k + 3.0L));
    }
  } else {
    f = phi - std::sin(phi);
  }
  return 0.5L * r * r * f;
}

TEST(SegmentArea, ThinAndThickSegmentsMatchAnExtendedPrecisionReference) {
  const double r = 0.02;  // [m]: Rav of the paper
  for (double u : {1e-5, 1e-4, 3e-4, 1e-3, 3e-3, 0.0199, 0.02, 0.0201, 1e-2, 0.03, 0.0499, 0.05, 0.0501, 0.1, 0.2, 0.2999, 0.3, 0.3001, 0.5, 1.0, 1.5, 1.99}) {
    const double a = segment_area_of_height(r, u * r);
    const long double ref = reference(r, static_cast<long double>(u) * r);
    EXPECT_NEAR(a / static_cast<double>(ref), 1.0, 1e-14) << "u = " << u;
  }
}

TEST(SegmentArea, LeadingTermAndLimits) {
  // A -> (4/3) sqrt(2) r^2 u^(3/2) (1 - 3u/20) as u -> 0 (the series' first two terms: c_1 = 4/3,
  // c_2 = -1/5); half the disk at delta = r; the whole disk at delta = 2r; nothing at delta = 0.
  const double r = 1.0, u = 1e-6;
  EXPECT_NEAR(segment_area_of_height(r, u) / ((4.0 / 3.0) * std::sqrt(2.0) * std::pow(u, 1.5) * (1 - 0.15 * u)), 1.0, 1e-12);
  EXPECT_NEAR(segment_area_of_height(r, r), 0.5 * std::numbers::pi, 1e-15);
  EXPECT_DOUBLE_EQ(segment_area_of_height(r, 2.0 * r), std::numbers::pi);
  EXPECT_EQ(segment_area_of_height(r, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(segment_area(r, 0.0), 0.5 * std::numbers::pi);  // by distance h from the centre
}

TEST(LensArea, SmallOverlapsOfUnequalDisksMatchTheReference) {
  // Two disks of radii 0.01 and 0.03 m (delta = 0.5 of the paper) overlapping by xi: the lens
  // is the sum of the two segments of heights xi (d + r2 - r1) / (2d) and xi (d + r1 - r2) / (2d).
  // From the overlap, not from d: d = r1 + r2 - xi rounded to double would carry an error of
  // ulp(0.04) ~ 7e-18 m into xi, 7e-11 of xi = 1e-7 m.
  const double r1 = 0.01, r2 = 0.03;
  for (double xi : {1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
    const long double X = xi, D = static_cast<long double>(r1) + r2 - X;
    const long double ref = reference(r1, X * (D + r2 - r1) / (2.0L * D)) + reference(r2, X * (D + r1 - r2) / (2.0L * D));
    EXPECT_NEAR(lens_area_of_overlap(r1, r2, xi) / static_cast<double>(ref), 1.0, 1e-14) << "xi = " << xi;
  }
  // Equal disks at d = r: the lens is 2 pi / 3 - sqrt(3) / 2 of r^2 (thick: the closed form).
  EXPECT_NEAR(lens_area(1, 1, 1), 2 * std::numbers::pi / 3 - std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(lens_area(1, 0.25, 0.5), std::numbers::pi / 16, 1e-15);  // the small disk inside
  EXPECT_EQ(lens_area(1, 1, 2), 0.0);
}

}  // namespace
}  // namespace gs

namespace gs {
namespace {

TEST(VoidFraction, TheVectorisedLensLoopGivesTheScalarFormulasBits) {
  // void_fraction sums the lenses of a branch-free loop (thin segments by the series) and the
  // scalar lens_area_of_overlap elsewhere: on a compressed polydisperse packing with overlaps
  // up to a few % of the radii, the sum equals the one of the scalar formula, bit for bit.
  const double delta = 0.5, r_min = test::kRav * (1 - delta);
  Model m = test::table_one_model(test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0);
  m.zeta = damping_ratio_for_restitution(0.7);
  m.tfrac = 1.0;
  const test::LoosePacking p = test::loose_packing(8, 8, 2.0 * test::kRav * (1 + delta), delta, 7);
  System s = test::build(m, p.disks, p.walls, 0.3);
  test::compress_to_porosity(s, 0.12, 20.0, 400000);
  const Grains& g = s.grains;
  double covered = 0.0, worst = 0.0;
  int contacts = 0;
  for (double r : g.radius) covered += std::numbers::pi * r * r;
  for (std::size_t q = 0; q < s.pairs.size(); ++q) {
    if (s.pairs.overlap[q] <= 0.0) continue;
    const double r1 = g.radius[s.pairs.i[q]], r2 = g.radius[s.pairs.j[q]];
    covered -= lens_area_of_overlap(r1, r2, s.pairs.overlap[q]);
    worst = std::max(worst, s.pairs.overlap[q] / std::min(r1, r2));
    ++contacts;
  }
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (s.wall.overlap_bottom[k] > 0.0) covered -= segment_area_of_height(g.radius[k], s.wall.overlap_bottom[k]);
    if (s.wall.overlap_top[k] > 0.0) covered -= segment_area_of_height(g.radius[k], s.wall.overlap_top[k]);
  }
  ASSERT_GT(contacts, 60);
  std::printf("contacts %d, largest overlap / r_min of a pair %.3g\n", contacts, worst);
  EXPECT_EQ(void_fraction(s), 1.0 - covered / (s.walls.width * s.walls.gap()));
}

}  // namespace
}  // namespace gs
