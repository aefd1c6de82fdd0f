// The linear spring-dashpot law with a Coulomb limit (sim/contact_law.hpp, Sec. II, Table I):
// each term on its own, then the conventions of its use in compute_forces (n from j to i,
// t = (-n_y, n_x), force on i = fn n + ft t, torque -r ft on both grains, walls).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/contact_law.hpp"
#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

using test::kKn;
using test::kKt;
using test::kRav;

constexpr double kDt = 1e-7;                  // [s]
constexpr LinearLaw kLaw{kKn, kKt, 0.3};      // Table I, mu = 0.3
constexpr PairDashpots kNoDashpot{0.0, 0.0};
constexpr PairDashpots kDashpot{2.0e5, 1.0e5};  // [kg/(m s)]

TEST(ContactLaw, NormalForceIsKnTimesOverlapAtRest) {
  // At rest (vn = vt = 0) the normal force is the spring alone: fn = kn xi.
  const double xi = 1e-6;  // [m]
  double spring = 0.0;
  const ContactForce f = linear_spring_dashpot({xi, 0.0, 0.0}, kLaw, kDashpot, kDt, spring);
  EXPECT_DOUBLE_EQ(f.fn, kKn * xi);  // 1.913e5 N/m
  EXPECT_EQ(f.ft, 0.0);
  EXPECT_EQ(spring, 0.0);
}

TEST(ContactLaw, DashpotResistsApproachAndSeparation) {
  // fn = kn xi - gamma_n vn, vn > 0 separating: approaching (vn = -0.1 m/s) adds gamma_n 0.1,
  // separating slowly (vn = +0.1 m/s) removes it.
  const double xi = 1e-6, vn = 0.1;
  double spring = 0.0;
  const ContactForce in = linear_spring_dashpot({xi, -vn, 0.0}, kLaw, kDashpot, kDt, spring);
  const ContactForce out = linear_spring_dashpot({xi, +vn, 0.0}, kLaw, kDashpot, kDt, spring);
  EXPECT_DOUBLE_EQ(in.fn, kKn * xi + kDashpot.gamma_n * vn);   // 1.913e5 + 2e4
  EXPECT_DOUBLE_EQ(out.fn, kKn * xi - kDashpot.gamma_n * vn);  // 1.913e5 - 2e4
}

TEST(ContactLaw, NormalForceIsClampedAtZeroNoCohesion) {
  // Separating fast: kn xi - gamma_n vn = 1.913e5 - 2e5 * 10 < 0, so the dashpot would pull;
  // the law gives fn = 0 instead, and with fn = 0 the Coulomb limit allows no tangential force.
  const double xi = 1e-6, vn = 10.0, vt = 0.5;
  double spring = 0.0;
  const ContactForce f = linear_spring_dashpot({xi, vn, vt}, kLaw, kDashpot, kDt, spring);
  EXPECT_EQ(f.fn, 0.0);
  EXPECT_EQ(f.ft, 0.0);
  EXPECT_EQ(spring, 0.0);  // -ft / kt
}

TEST(ContactLaw, TangentialSpringAccumulatesVtDt) {
  // Sticking (mu large), no dashpot: after n steps at constant vt the spring is n vt dt and
  // ft = -kt n vt dt. n = 10, vt = 1e-3 m/s, dt = 1e-7 s: s = 1e-9 m, ft = -183.32 N/m.
  const LinearLaw sticky{kKn, kKt, 1e6};
  const double xi = 1e-6, vt = 1e-3;
  double spring = 0.0;
  ContactForce f{};
  for (int k = 0; k < 10; ++k) f = linear_spring_dashpot({xi, 0.0, vt}, sticky, kNoDashpot, kDt, spring);
  EXPECT_NEAR(spring, 10 * vt * kDt, 1e-12 * 10 * vt * kDt);
  EXPECT_NEAR(f.ft, -kKt * 10 * vt * kDt, 1e-12 * kKt * 10 * vt * kDt);
  // With the dashpot: ft = -kt s - gamma_t vt (one more step: s = 11 vt dt).
  f = linear_spring_dashpot({xi, 0.0, vt}, sticky, kDashpot, kDt, spring);
  EXPECT_NEAR(f.ft, -kKt * 11 * vt * kDt - kDashpot.gamma_t * vt, 1e-12 * std::fabs(f.ft));
}

TEST(ContactLaw, CoulombLimitTruncatesAndSpringCarriesTheSlidingForce) {
  // Sliding: trial ft* = -kt s - gamma_t vt exceeds mu fn; then |ft| = mu fn with the sign of
  // ft*, and the spring is reset to s = -ft/kt so that it alone carries the sliding force.
  // xi = 1e-6 m: fn = 1.913e5, mu fn = 5.739e4 N/m; s0 = 1e-6 m: kt s0 = 1.8332e5 > mu fn.
  const double xi = 1e-6;
  for (double sign : {+1.0, -1.0}) {
    double spring = sign * 1e-6;
    const double vt = sign * 1e-3;
    const ContactForce f = linear_spring_dashpot({xi, 0.0, vt}, kLaw, kDashpot, kDt, spring);
    const double limit = kLaw.mu * kKn * xi;
    EXPECT_DOUBLE_EQ(std::fabs(f.ft), limit);
    EXPECT_EQ(std::signbit(f.ft), sign > 0);  // opposes the spring and the sliding
    EXPECT_DOUBLE_EQ(spring, -f.ft / kKt);
    // Next step at rest: the reset spring gives the limit force again (and no more).
    const ContactForce g = linear_spring_dashpot({xi, 0.0, 0.0}, kLaw, kDashpot, kDt, spring);
    EXPECT_DOUBLE_EQ(g.ft, f.ft);
  }
}

TEST(ContactLaw, HistoryErasedWhenApart) {
  // xi <= 0: no force and the spring is erased, whatever it held.
  for (double xi : {0.0, -1e-6}) {
    double spring = 3e-7;
    const ContactForce f = linear_spring_dashpot({xi, -1.0, 1.0}, kLaw, kDashpot, kDt, spring);
    EXPECT_EQ(f.fn, 0.0);
    EXPECT_EQ(f.ft, 0.0);
    EXPECT_EQ(spring, 0.0);
  }
}

// ---------------------------------------------------------------------------------------
// The law inside compute_forces.

constexpr double kDtSys = 1e-7;

TEST(ContactForces, PairForceIsFnAlongNormalFromJToIPlusFtAlongT) {
  // Disk 0 (row i) at the upper right of disk 1 (row j), bond at 30 degrees, overlap 1e-6 m;
  // disk 0 slides along +t relative to disk 1 (t = (-n_y, n_x)), no spin, no damping.
  // One evaluation: s = vt dt (sticking: mu = 1), so fn = kn xi, ft = -kt vt dt, and the force
  // on i is fn n + ft t, on j the opposite; torque -r ft on both; Newton's third law.
  const double r = kRav, xi = 1e-6, d = 2 * r - xi, th = std::numbers::pi / 6, vt = 0.01;
  const double nx = std::cos(th), ny = std::sin(th), tx = -ny, ty = nx;
  const Model m = test::table_one_model(kDtSys);
  const Walls w = test::make_walls(1.0, 0.0, 1.0);
  std::vector<test::Disk> disks(2);
  disks[0] = {0.5 + d * nx, 0.5 + d * ny, r, vt * tx, vt * ty, 0.0};
  disks[1] = {0.5, 0.5, r};
  System s = test::build(m, disks, w, 1.0);
  ASSERT_EQ(s.pairs.size(), 1u);
  const double fn = kKn * xi, ft = -kKt * vt * kDtSys;
  const double tol = 1e-8 * fn;  // xi is recovered from positions of size 0.5 m: ~1e-10 relative
  EXPECT_NEAR(s.pairs.fn[0], fn, tol);
  EXPECT_NEAR(s.pairs.ft[0], ft, 1e-8 * std::fabs(ft));
  EXPECT_NEAR(pair_normal(s, 0).nx, nx, 1e-12);
  EXPECT_NEAR(pair_normal(s, 0).ny, ny, 1e-12);
  EXPECT_NEAR(s.grains.fx[0], fn * nx + ft * tx, tol);
  EXPECT_NEAR(s.grains.fy[0], fn * ny + ft * ty, tol);
  EXPECT_EQ(s.grains.fx[1], -s.grains.fx[0]);
  EXPECT_EQ(s.grains.fy[1], -s.grains.fy[0]);
  EXPECT_DOUBLE_EQ(s.grains.torque[0], -r * s.pairs.ft[0]);
  EXPECT_DOUBLE_EQ(s.grains.torque[1], -r * s.pairs.ft[0]);
  // The tangential force on i opposes i's sliding relative to j (vt > 0 along t).
  EXPECT_LT(s.pairs.ft[0], 0.0);
}

TEST(ContactForces, SpinsEnterTheSlidingVelocity) {
  // Two disks side by side (n = (1, 0) from j to i, t = (0, 1)), both spinning ccw at w:
  // the contact point of i (on its left) moves down at r w, that of j (on its right) moves up
  // at r w, so vt = -(r_i w_i + r_j w_j) = -2 r w and the spring after one evaluation is
  // -2 r w dt; ft = +kt 2 r w dt > 0 opposes that sliding; torques -r ft < 0 on both slow the spins.
  const double r = kRav, xi = 1e-6, w0 = 5.0;
  const Model m = test::table_one_model(kDtSys);
  std::vector<test::Disk> disks(2);
  disks[0] = {0.5 + 2 * r - xi, 0.5, r, 0.0, 0.0, w0};
  disks[1] = {0.5, 0.5, r, 0.0, 0.0, w0};
  System s = test::build(m, disks, test::make_walls(1.0, 0.0, 1.0), 1.0);
  const double ft = kKt * 2 * r * w0 * kDtSys;
  EXPECT_NEAR(s.pairs.spring[0], -2 * r * w0 * kDtSys, 1e-12 * 2 * r * w0 * kDtSys);
  EXPECT_NEAR(s.pairs.ft[0], ft, 1e-9 * ft);
  EXPECT_LT(s.grains.torque[0], 0.0);
  EXPECT_LT(s.grains.torque[1], 0.0);
  // Force on i along t = (0, 1): up; on j down.
  EXPECT_NEAR(s.grains.fy[0], ft, 1e-9 * ft);
  EXPECT_NEAR(s.grains.fy[1], -ft, 1e-9 * ft);
}

TEST(ContactForces, WallsPushInwardAndFrictionOpposesSliding) {
  // Bottom wall (n = (0, 1), t = (-1, 0)): a disk overlapping it by xi, sliding in +x at v:
  // vt = v t_x = -v, s = -v dt, ft = kt v dt; force on the disk (ft t_x, fn) = (-kt v dt, kn xi):
  // friction in -x, opposite to the sliding, and torque -r ft < 0 (clockwise: the friction
  // at the bottom point starts the disk rolling in +x).
  // Top wall (n = (0, -1), t = (1, 0)): the same disk mirrored; vt = +v, ft = -kt v dt, force
  // (ft, -fn) = (-kt v dt, -kn xi): friction again in -x, torque -r ft > 0 (counter-clockwise,
  // rolling in +x under a ceiling).
  const double r = kRav, xi = 1e-6, v = 0.01, H = 1.0;
  const Model m = test::table_one_model(kDtSys);
  std::vector<test::Disk> disks(2);
  disks[0] = {0.25, r - xi, r, v, 0.0, 0.0};
  disks[1] = {0.75, H - r + xi, r, v, 0.0, 0.0};
  System s = test::build(m, disks, test::make_walls(1.0, 0.0, H), 1.0);
  const double fn = kKn * xi, f = kKt * v * kDtSys;
  EXPECT_NEAR(s.wall.fn_bottom[0], fn, 1e-8 * fn);
  EXPECT_NEAR(s.wall.fn_top[1], fn, 1e-8 * fn);
  EXPECT_NEAR(s.grains.fy[0], fn, 1e-8 * fn);
  EXPECT_NEAR(s.grains.fy[1], -fn, 1e-8 * fn);
  EXPECT_NEAR(s.grains.fx[0], -f, 1e-9 * f);
  EXPECT_NEAR(s.grains.fx[1], -f, 1e-9 * f);
  EXPECT_NEAR(s.grains.torque[0], -r * f, 1e-9 * r * f);
  EXPECT_NEAR(s.grains.torque[1], +r * f, 1e-9 * r * f);
  // A disk spinning ccw on the bottom wall, not translating: its bottom point moves in +x
  // (w z x (0, -r) = (r w, 0)), so friction is in -x and the torque opposes the spin.
  std::vector<test::Disk> spinner{{0.5, r - xi, r, 0.0, 0.0, 5.0}};
  System t = test::build(m, spinner, test::make_walls(1.0, 0.0, H), 1.0);
  EXPECT_LT(t.grains.fx[0], 0.0);
  EXPECT_LT(t.grains.torque[0], 0.0);
  EXPECT_NEAR(t.grains.fx[0], -kKt * r * 5.0 * kDtSys, 1e-9 * kKt * r * 5.0 * kDtSys);
}

TEST(ContactForces, WallLoadCountsCompressionPositive) {
  // The wall_load of the two disks above: each wall carries kn xi.
  const double r = kRav, xi = 2e-6, H = 1.0;
  const Model m = test::table_one_model(kDtSys);
  std::vector<test::Disk> disks(2);
  disks[0] = {0.25, r - xi, r};
  disks[1] = {0.75, H - r + xi, r};
  System s = test::build(m, disks, test::make_walls(1.0, 0.0, H), 0.3);
  const WallLoad l = wall_load(s);
  EXPECT_NEAR(l.bottom, kKn * xi, 1e-8 * kKn * xi);
  EXPECT_NEAR(l.top, kKn * xi, 1e-8 * kKn * xi);
}

}  // namespace
}  // namespace gs
