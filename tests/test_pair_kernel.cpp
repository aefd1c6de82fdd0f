// The two versions of the pair kernel (sim/pair_kernel.hpp) do the same IEEE operations in
// the same order, so a run gives the same bits with either: compared state by state over a
// compression (contacts forming and opening, sliding, spin, pairs across the periodic seam,
// groups of 8 pairs with a partial last group), then over the same number of steps of
// loading at the walls. On a CPU without AVX-512 only the portable version exists; the test
// says so and skips.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/measure.hpp"
#include "sim/pair_kernel.hpp"
#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

struct KernelChoice {
  PairKernel saved = pair_kernel();
  ~KernelChoice() { pair_kernel() = saved; }
};

// 64 disks (delta = 0.3), mu = 0.3, e = 0.7, compressed from a loose placement to 22%
// porosity by walls at 20 m/s each (as tests/test_tile.cpp), then 2000 steps more.
System run_with(PairKernel kernel) {
  pair_kernel() = kernel;
  const double delta = 0.3, r_min = test::kRav * (1 - delta);
  Model m = test::table_one_model(test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0);
  m.zeta = damping_ratio_for_restitution(0.7);
  m.tfrac = 1.0;
  const test::LoosePacking p = test::loose_packing(8, 8, 2.8 * test::kRav, delta, 99);
  System s = test::build(m, p.disks, p.walls, 0.3);
  test::compress_to_porosity(s, 0.22, 20.0, 200000);
  for (int k = 0; k < 2000; ++k) advance(s, s.walls.y_bottom, s.walls.y_top);
  return s;
}

TEST(PairKernel, Avx512AndPortableGiveTheSameBits) {
  if (!avx512_pair_kernel_available()) GTEST_SKIP() << "this CPU (or build) has no AVX-512 pair kernel";
  KernelChoice restore;
  const System fast = run_with(PairKernel::Auto);
  const System portable = run_with(PairKernel::Portable);
  ASSERT_GT(contacts_in_force(fast), 32);
  ASSERT_NE(fast.pairs.size() % 8, 0u) << "no partial group of 8: the masked tail would go untested";
  bool sliding = false, seam = false;
  for (std::size_t p = 0; p < fast.pairs.size(); ++p) {
    sliding = sliding || (fast.pairs.overlap[p] > 0.0 && std::fabs(fast.pairs.ft[p]) >= 0.3 * fast.pairs.fn[p] * (1 - 1e-12));
    seam = seam || (fast.pairs.overlap[p] > 0.0 &&
                    std::fabs(fast.grains.x[fast.pairs.i[p]] - fast.grains.x[fast.pairs.j[p]]) > 0.5 * fast.walls.width);
  }
  EXPECT_TRUE(sliding) << "no contact at the Coulomb limit";
  EXPECT_TRUE(seam) << "no contact across the periodic seam";
  EXPECT_EQ(fast.step, portable.step);
  EXPECT_EQ(fast.grains.x, portable.grains.x);
  EXPECT_EQ(fast.grains.y, portable.grains.y);
  EXPECT_EQ(fast.grains.vx, portable.grains.vx);
  EXPECT_EQ(fast.grains.vy, portable.grains.vy);
  EXPECT_EQ(fast.grains.omega, portable.grains.omega);
  EXPECT_EQ(fast.grains.fx, portable.grains.fx);
  EXPECT_EQ(fast.grains.torque, portable.grains.torque);
  EXPECT_EQ(fast.pairs.spring, portable.pairs.spring);
  EXPECT_EQ(fast.pairs.fn, portable.pairs.fn);
  EXPECT_EQ(fast.pairs.ft, portable.pairs.ft);
  EXPECT_EQ(fast.pairs.overlap, portable.pairs.overlap);
}

TEST(PairKernel, TheRecordsFollowTheGrains) {
  // The AVX-512 kernel reads (x, y, vx, vy) from System::xv: after any step it must hold the
  // grains' own values (a stale record would give wrong forces, silently).
  KernelChoice restore;
  System s = run_with(PairKernel::Auto);
  ASSERT_EQ(s.xv.size(), 4 * s.grains.size());
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    EXPECT_EQ(s.xv[4 * k], s.grains.x[k]);
    EXPECT_EQ(s.xv[4 * k + 1], s.grains.y[k]);
    // The records hold the half-step velocities the dashpots saw: v(t + dt) less the second
    // half kick, up to the rounding of that subtraction.
    const double kick = 0.5 * s.model.dt * s.grains.fx[k] / s.grains.mass[k];
    EXPECT_NEAR(s.xv[4 * k + 2], s.grains.vx[k] - kick, 1e-14 * (std::fabs(s.grains.vx[k]) + std::fabs(kick))) << k;
    const double kick_y = 0.5 * s.model.dt * s.grains.fy[k] / s.grains.mass[k];
    EXPECT_NEAR(s.xv[4 * k + 3], s.grains.vy[k] - kick_y, 1e-14 * (std::fabs(s.grains.vy[k]) + std::fabs(kick_y))) << k;
  }
}

}  // namespace
}  // namespace gs
