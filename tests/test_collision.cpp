// Binary collisions of the clamped linear spring-dashpot (Table I stiffness, quartz density):
// the measured restitution and contact duration against the analytic ones of sim/model.cpp.
// Per-pair damping gamma_n = 2 zeta sqrt(k_n m_eff) makes the restitution the same for every
// pair of masses, and for a disk against a wall (m_eff = m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "tests/physics_fixtures.hpp"
#include "sim/verlet.hpp"

namespace gs {
namespace {

using test::kKn;

// What one collision gave: restitution e = (separation normal speed) / (approach normal speed)
// and the duration of the force, from first touch until the normal force vanishes [s].
struct Collision {
  double restitution = 0;
  double duration = 0;
  double omega0 = 0;  // sqrt(k_n / m_eff) [rad/s]
};

// Head-on collision of disks of radii ra (left, row i) and rb (right, row j) with relative
// speed v0 along x in the centre-of-mass frame; walls 0.5 m away, mu = 0, dt = t_c / 50
// with t_c = pi / omega0 the undamped duration of this pair.
//   Touch: the gap g0 closes at v0 with no force (the drift is exact), so t_touch = g0 / v0.
//   End: the force of step k is positive and that of step k+1 clamped; the unclamped value of
//   step k+1, kn xi - gamma_n vn, is recomputed from the state (the engine saw the same
//   half-step velocity: with no force the second half kick changes nothing) and the zero is
//   interpolated linearly between the two steps.
Collision pair_collision(double ra, double rb, double zeta, double v0, double steps_per_tc = 50.0) {
  const double ma = test::disk_mass(ra), mb = test::disk_mass(rb);
  const double m_eff = test::reduced_mass(ma, mb);
  const double omega0 = std::sqrt(kKn / m_eff);
  const double dt = std::numbers::pi / omega0 / steps_per_tc;
  Model m = test::table_one_model(dt);
  m.zeta = zeta;
  const double g0 = 5.5 * v0 * dt;  // touch in the middle of a step
  std::vector<test::Disk> disks(2);
  disks[0] = {1.0 - ra - 0.5 * g0, 0.5, ra, v0 * mb / (ma + mb), 0.0, 0.0};
  disks[1] = {1.0 + rb + 0.5 * g0, 0.5, rb, -v0 * ma / (ma + mb), 0.0, 0.0};
  System s = test::build(m, disks, test::make_walls(2.0, 0.0, 1.0), 0.0);
  // n from j (right) to i (left) = (-1, 0): vn = (v_i - v_j) . n = v_j - v_i.
  auto vn = [&] { return s.grains.vx[1] - s.grains.vx[0]; };
  Collision c;
  c.omega0 = omega0;
  double f_prev = 0.0;
  bool touched = false;
  for (int k = 1; k < 100 * steps_per_tc; ++k) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    const double f = s.pairs.fn[0];
    if (f > 0.0) touched = true;
    if (touched && f == 0.0) {
      const double f_unclamped = kKn * s.pairs.overlap[0] - pair_gamma_n(s.model, s.pairs, 0) * vn();
      const double t_end = (k - 1) * dt + dt * f_prev / (f_prev - f_unclamped);
      c.duration = t_end - g0 / v0;
      c.restitution = vn() / v0;
      return c;
    }
    f_prev = f;
  }
  ADD_FAILURE() << "the collision did not end";
  return c;
}

// A disk of radius r falling at v0 onto the bottom wall (no gravity): the same construction,
// with m_eff = m and gamma_n = 2 zeta sqrt(k_n m) (forces.cpp: the wall as an infinite mass).
Collision wall_collision(double r, double zeta, double v0) {
  const double mass = test::disk_mass(r);
  const double omega0 = std::sqrt(kKn / mass);
  const double dt = std::numbers::pi / omega0 / 50.0;
  Model m = test::table_one_model(dt);
  m.zeta = zeta;
  const double g0 = 5.5 * v0 * dt;
  std::vector<test::Disk> disks{{0.5, r + g0, r, 0.0, -v0, 0.0}};
  System s = test::build(m, disks, test::make_walls(1.0, 0.0, 1.0), 0.0);
  const double gamma_n = 2.0 * zeta * std::sqrt(kKn * mass);
  Collision c;
  c.omega0 = omega0;
  double f_prev = 0.0;
  bool touched = false;
  for (int k = 1; k < 1000; ++k) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    const double f = s.wall.fn_bottom[0];
    if (f > 0.0) touched = true;
    if (touched && f == 0.0) {
      // n = (0, 1), wall at rest: vn = v_y.
      const double f_unclamped = kKn * s.wall.overlap_bottom[0] - gamma_n * s.grains.vy[0];
      c.duration = (k - 1) * dt + dt * f_prev / (f_prev - f_unclamped) - g0 / v0;
      c.restitution = s.grains.vy[0] / v0;
      return c;
    }
    f_prev = f;
  }
  ADD_FAILURE() << "the collision did not end";
  return c;
}

void report(const char* what, const Collision& c, double e_expected, double t_expected) {
  std::printf("%s: e = %.6f (expected %.6f, rel. err %.2e), duration = %.6e s (expected %.6e, rel. err %.2e)\n",
              what, c.restitution, e_expected, c.restitution / e_expected - 1.0, c.duration, t_expected,
              c.duration / t_expected - 1.0);
}

TEST(RestitutionMap, InvertsAndHasTheUndampedLimit) {
  // zeta = 0: theta = atan2(0, -1) = pi, e = 1, duration pi / omega0; and the bisection
  // inverts the analytic map to machine precision.
  EXPECT_EQ(restitution_for_damping_ratio(0.0), 1.0);
  EXPECT_DOUBLE_EQ(contact_duration(0.0, 2.0), std::numbers::pi / 2.0);
  for (double e : {0.2, 0.5, 0.7, 0.9, 0.99})
    EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(e)), e, 1e-12);
  // The clamped dashpot never pulls, so it dissipates less than the unclamped oscillator,
  // whose e = exp(-pi zeta / sqrt(1 - zeta^2)) needs zeta = 0.11281 for e = 0.7; the clamped
  // law needs more: zeta = 0.12221 (bisection of the formula in model.cpp, done by hand).
  const double z = damping_ratio_for_restitution(0.7);
  const double z_unclamped = -std::log(0.7) / std::hypot(std::numbers::pi, std::log(0.7));
  EXPECT_NEAR(z_unclamped, 0.112808, 1e-6);
  EXPECT_NEAR(z, 0.122215, 1e-6);
}

TEST(RestitutionMap, ClampedUnderdampedContactCannotGoBelowExpMinusTwo) {
  // zeta -> 1: wd -> 0, theta / wd -> 2 (theta ~ 2 wd), e -> e^{-2} (1 + 0) = 0.1353: an
  // underdamped clamped contact cannot be more dissipative, so smaller e are refused.
  EXPECT_NEAR(restitution_for_damping_ratio(0.999999), std::exp(-2.0), 1e-5);
  EXPECT_THROW(damping_ratio_for_restitution(0.1), std::invalid_argument);
  EXPECT_NO_THROW(damping_ratio_for_restitution(0.14));
}

TEST(Collision, TwoDiskCollisionHasAnalyticRestitution) {
  // Equal disks (Rav = 0.02 m, rho = 2650), e = 0.7, v0 = 1 m/s, dt = t_c/50: the measured
  // e and duration within 1% of restitution_for_damping_ratio(zeta) = 0.7 and
  // contact_duration(zeta, omega0). (Measured: e -0.13%, duration -0.43%. The dashpot sees
  // the half-step velocity, dt/2 old: gamma v(t - dt/2) ~ gamma v + (gamma dt/2) omega0^2 xi
  // stiffens the spring by zeta omega0 dt = 0.77%, so the duration is ~0.4% short.)
  const double zeta = damping_ratio_for_restitution(0.7);
  const Collision c = pair_collision(test::kRav, test::kRav, zeta, 1.0);
  const double t_expected = contact_duration(zeta, c.omega0);
  report("equal disks, e=0.7", c, 0.7, t_expected);
  EXPECT_NEAR(c.restitution, 0.7, 0.01 * 0.7);
  EXPECT_NEAR(c.restitution, restitution_for_damping_ratio(zeta), 0.01 * 0.7);
  EXPECT_NEAR(c.duration, t_expected, 0.01 * t_expected);
}

TEST(Collision, UndampedCollisionIsElasticAndLastsHalfAPeriod) {
  // zeta = 0: the linear spring returns all the energy, e = 1 (within 1e-3), and the contact
  // is half a period of the oscillator of m_eff = m/2: pi / omega0 (within 1e-3).
  const Collision c = pair_collision(test::kRav, test::kRav, 0.0, 1.0);
  report("equal disks, undamped", c, 1.0, std::numbers::pi / c.omega0);
  EXPECT_NEAR(c.restitution, 1.0, 1e-3);
  EXPECT_NEAR(c.duration, std::numbers::pi / c.omega0, 1e-3 * std::numbers::pi / c.omega0);
}

TEST(Collision, UnequalDisksHaveTheSameRestitution) {
  // Radii 0.01 and 0.03 m (mass ratio 9): gamma_n = 2 zeta sqrt(kn m_eff) with this pair's
  // m_eff = 9/10 m_small gives the same damping ratio, hence e = 0.7 (within 1%) and the
  // duration contact_duration(zeta, sqrt(kn/m_eff)).
  const double zeta = damping_ratio_for_restitution(0.7);
  const Collision c = pair_collision(0.01, 0.03, zeta, 1.0);
  const double t_expected = contact_duration(zeta, c.omega0);
  report("radii 0.01/0.03, e=0.7", c, 0.7, t_expected);
  EXPECT_NEAR(c.restitution, 0.7, 0.01 * 0.7);
  EXPECT_NEAR(c.duration, t_expected, 0.01 * t_expected);
  // And it matches the equal-disk collision to the discretisation error (both at t_c/50).
  const Collision equal = pair_collision(test::kRav, test::kRav, zeta, 1.0);
  EXPECT_NEAR(c.restitution, equal.restitution, 1e-3);
}

TEST(Collision, DiscretisationErrorIsFirstOrderInTheTimeStep) {
  // The half-step dashpot makes the error O(zeta omega0 dt): halving dt halves the duration
  // error (ratio 2 within 10%), and at t_c/200 both errors are below 0.15%.
  const double zeta = damping_ratio_for_restitution(0.7);
  auto duration_error = [&](double steps) {
    const Collision c = pair_collision(test::kRav, test::kRav, zeta, 1.0, steps);
    return c.duration / contact_duration(zeta, c.omega0) - 1.0;
  };
  const double e50 = duration_error(50), e100 = duration_error(100), e200 = duration_error(200);
  std::printf("duration error at t_c/50, /100, /200: %.3e %.3e %.3e\n", e50, e100, e200);
  EXPECT_NEAR(e50 / e100, 2.0, 0.2);
  EXPECT_NEAR(e100 / e200, 2.0, 0.2);
  EXPECT_LT(std::fabs(e200), 1.5e-3);
  const Collision fine = pair_collision(test::kRav, test::kRav, zeta, 1.0, 200);
  EXPECT_NEAR(fine.restitution, 0.7, 1.5e-3 * 0.7);
}

TEST(Collision, RestitutionOfTheLinearLawIsIndependentOfImpactSpeed) {
  // The linear law has no force scale: xi(t) scales with v0, so e is the same at 0.1, 1 and
  // 10 m/s (to the rounding of positions, ~1e-9 relative at 0.1 m/s).
  const double zeta = damping_ratio_for_restitution(0.7);
  const double e1 = pair_collision(test::kRav, test::kRav, zeta, 1.0).restitution;
  for (double v0 : {0.1, 10.0})
    EXPECT_NEAR(pair_collision(test::kRav, test::kRav, zeta, v0).restitution, e1, 1e-7);
}

TEST(Collision, DiskAgainstWallHasTheRestitutionOfItsOwnMass) {
  // Wall: an infinite mass, m_eff = m and gamma_n = 2 zeta sqrt(kn m): e = 0.7 (within 1%),
  // duration contact_duration(zeta, sqrt(kn/m)) = sqrt 2 times that of two equal disks.
  const double zeta = damping_ratio_for_restitution(0.7);
  const Collision c = wall_collision(test::kRav, zeta, 1.0);
  const double t_expected = contact_duration(zeta, c.omega0);
  report("disk on wall, e=0.7", c, 0.7, t_expected);
  EXPECT_NEAR(c.restitution, 0.7, 0.01 * 0.7);
  EXPECT_NEAR(c.duration, t_expected, 0.01 * t_expected);
  const Collision elastic = wall_collision(test::kRav, 0.0, 1.0);
  report("disk on wall, undamped", elastic, 1.0, std::numbers::pi / elastic.omega0);
  EXPECT_NEAR(elastic.restitution, 1.0, 1e-3);
  EXPECT_NEAR(elastic.duration, std::numbers::pi / elastic.omega0, 1e-3 * std::numbers::pi / elastic.omega0);
}

}  // namespace
}  // namespace gs
