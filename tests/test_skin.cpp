// The skin criterion inside batches (SkinWatch, sim/neighbors.cpp skin_after_drift): the
// drift passes read the skin references only when a bound on the displacements comes near
// skin/2, yet the list is rebuilt at exactly the steps at which the exact criterion asks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim/kicks.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

// A gas of 64 disks at +-20 m/s between fixed walls (as in test_conservation): grains cross
// skin/2 every few dozen steps and collide, so speeds change between rebuilds.
System gas() {
  const double delta = 0.2, r_min = test::kRav * (1 - delta);
  const double dt = test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0;
  test::LoosePacking p = test::loose_packing(8, 8, 3.0 * test::kRav, delta, 12345);
  Rng rng(99);
  for (test::Disk& d : p.disks) {
    d.vx = 20.0 * (2.0 * rng.uniform() - 1.0);
    d.vy = 20.0 * (2.0 * rng.uniform() - 1.0);
  }
  return test::build(test::table_one_model(dt), p.disks, p.walls, 0.0);
}

// Whether the exact criterion (needs_rebuild's expressions) sees a grain farther than skin/2
// from the given references.
bool exact_moved(const System& s, const std::vector<double>& xr, const std::vector<double>& yr) {
  const double half = 0.5 * s.model.skin;
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    const double dx = periodic_dx(s.grains.x[k] - xr[k], s.walls.width), dy = s.grains.y[k] - yr[k];
    if (dx * dx + dy * dy > half * half) return true;
  }
  return false;
}

TEST(SkinWatch, OneStepAtATimeRebuildsExactlyWhenAGrainMovedHalfTheSkin) {
  // A batch of one step reads the references in its first pass: the decision of each step
  // can be checked against the exact criterion at the drifted positions (the positions
  // after the step: its second half kick changes velocities only).
  System s = gas();
  const double yb = s.walls.y_bottom, yt = s.walls.y_top;
  int rebuilt = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::vector<double> xr(s.x_ref.begin(), s.x_ref.end()), yr(s.y_ref.begin(), s.y_ref.end());
    const auto before = s.rebuilds;
    advance(s, yb, yt);
    const bool did = s.rebuilds != before;
    ASSERT_EQ(did, exact_moved(s, xr, yr)) << "step " << k;
    rebuilt += did;
  }
  EXPECT_GT(rebuilt, 50);  // the gas crosses skin/2 often: the test sees many decisions
}

TEST(SkinWatch, BatchesRebuildAtTheStepsSingleStepsDo) {
  // Inside a batch most passes test speeds only. Same rebuild count as single steps at every
  // batch boundary, and the same bits (rebuilds do not change forces either way).
  System single = gas(), batched = gas();
  const double yb = single.walls.y_bottom, yt = single.walls.y_top;
  const std::vector<WallTarget> batch(500, WallTarget{yb, yt});
  for (int b = 0; b < 40; ++b) {
    for (int k = 0; k < 500; ++k) advance(single, yb, yt);
    advance_steps(batched, batch);
    ASSERT_EQ(batched.rebuilds, single.rebuilds) << "after batch " << b;
    ASSERT_EQ(batched.grains.x, single.grains.x);
    ASSERT_EQ(batched.grains.vy, single.grains.vy);
  }
  EXPECT_GT(single.rebuilds, 50);
  // The watch did its job: after the last batch its bound covers every grain's displacement.
  const double half = 0.5 * batched.model.skin;
  EXPECT_LE(batched.skin_watch.bound, half);
  for (std::size_t k = 0; k < batched.grains.size(); ++k) {
    const double dx = periodic_dx(batched.grains.x[k] - batched.x_ref[k], batched.walls.width);
    const double dy = batched.grains.y[k] - batched.y_ref[k];
    EXPECT_LE(std::sqrt(dx * dx + dy * dy), batched.skin_watch.bound * (1 + 1e-9)) << "grain " << k;
  }
}

// Whether two columns hold the same bits (== would take -0.0 for +0.0).
template <class T>
bool same_bits(const Column<T>& a, const Column<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(Skin, ChangesTheListButNoBitOfTheState) {
  // A listed pair that is apart adds nothing and keeps no spring (sim/forces.cpp), so the skin
  // decides which extra pairs the list holds and how often it is rebuilt, never a force: the
  // frictional gas with a skin of 0.02 Rav and of 0.5 Rav stays bit for bit the same.
  System thin = gas(), thick = gas();
  thin.model.skin = 0.02 * test::kRav;
  thick.model.skin = 0.5 * test::kRav;
  for (System* s : {&thin, &thick}) {
    s->mu = 0.3;
    build_neighbors(*s);
  }
  const double yb = thin.walls.y_bottom, yt = thin.walls.y_top;
  const std::vector<WallTarget> batch(250, WallTarget{yb, yt});
  double listed_thin = 0, listed_thick = 0;
  for (int b = 0; b < 40; ++b) {
    advance_steps(thin, batch);
    advance_steps(thick, batch);
    listed_thin += static_cast<double>(thin.pairs.size());
    listed_thick += static_cast<double>(thick.pairs.size());
    const Grains &g = thin.grains, &h = thick.grains;
    ASSERT_TRUE(same_bits(g.x, h.x) && same_bits(g.y, h.y)) << "after batch " << b;
    ASSERT_TRUE(same_bits(g.vx, h.vx) && same_bits(g.vy, h.vy) && same_bits(g.omega, h.omega)) << "after batch " << b;
    ASSERT_TRUE(same_bits(g.fx, h.fx) && same_bits(g.fy, h.fy) && same_bits(g.torque, h.torque)) << "after batch " << b;
  }
  // The two lists differ: the thin skin lists fewer pairs and is rebuilt more often.
  EXPECT_LT(listed_thin, 0.8 * listed_thick);
  EXPECT_GT(thin.rebuilds, 2 * thick.rebuilds);
  // Frictional contacts happened (the springs carry history across rebuilds).
  double springs = 0;
  for (double sp : thin.pairs.spring) springs += std::fabs(sp);
  EXPECT_GT(springs, 0.0);
}

TEST(SkinWatch, APassWithoutTheReferencesReportsAGrainFasterThanTheWatch) {
  // The speed test of a pass that skips the references: one grain at 3 m/s, the watch at 2.
  System s = gas();
  for (std::size_t k = 0; k < s.grains.size(); ++k) s.grains.vx[k] = s.grains.vy[k] = s.grains.fx[k] = s.grains.fy[k] = 0;
  s.grains.vx[7] = 3.0;
  s.skin_watch = {0.0, 2.0};
  DriftArrays a = drift_arrays(s);
  ASSERT_FALSE(a.check);  // bound 0 + 2 m/s dt is far below skin/2
  EXPECT_EQ(kick_drift(a, 0, s.grains.size()), unsigned{kDriftFast});
  // After that pass the exact criterion decides, and the watch's speed becomes twice 3 m/s.
  EXPECT_FALSE(skin_after_drift(s, kDriftFast));
  EXPECT_DOUBLE_EQ(s.skin_watch.speed, 6.0);
  EXPECT_DOUBLE_EQ(s.skin_watch.bound, 0.25 * s.model.skin);  // 3 m/s dt is far below skin/4
  // A pass at the watch's speed or below: nothing reported, the bound grows by speed dt.
  s.grains.vx[7] = 6.0 - 1e-9;
  a = drift_arrays(s);
  ASSERT_FALSE(a.check);
  EXPECT_EQ(kick_drift(a, 0, s.grains.size()), 0u);
  const double bound = s.skin_watch.bound;
  EXPECT_FALSE(skin_after_drift(s, 0u));
  EXPECT_DOUBLE_EQ(s.skin_watch.bound, bound + 6.0 * s.model.dt);
}

}  // namespace
}  // namespace gs
