// The stability limit of velocity Verlet is set by the stiffest mode, and for frictional disks
// that is the tangential-rotational mode, not the normal one.
//
// A disk (mass m, radius r, I = m r^2 / 2) held between two walls at rest, sticking at both
// contacts, with linear springs k_n, k_t and no damping. Its three modes (derived from the
// wall law in sim/forces.cpp; bottom wall t = (-1, 0), top wall t = (1, 0)):
//   normal      y:      two normal springs,                   omega_y^2   = 2 k_n / m
//   translation x:      s_b = -x, s_t = x, F_x = -2 k_t x,       omega_x^2   = 2 k_t / m
//   rotation    theta:  s_b = s_t = -r theta, torque = -2 r^2 k_t theta,
//                                                             omega_rot^2 = 2 r^2 k_t / I = 4 k_t / m
// Verlet advances each tangential spring like a position (s += vt dt with the half-step
// velocities), so the scheme is the standard leapfrog for each mode: stable iff omega dt < 2.
// The stiffest mode is the rotation (4 k_t = 3.83 k_n > 2 k_n for Table I), so the limit is
//   dt_c = 2 / omega_rot = sqrt(m / k_t),
// while the normal mode alone would allow sqrt(2 m / k_n) = 1.42 dt_c. In units of this
// contact's duration t_c = pi sqrt(m / k_n): dt_c = sqrt(k_n / k_t) / pi t_c = 0.325 t_c.
// (For two free disks the same algebra gives 1/m_t = 3 (1/m_i + 1/m_j), omega_t^2 = 3 k_t /
// m_eff, and dt_c = 0.375 t_c; a small disk caged by Z heavy neighbours has omega^2 ~ 2 Z k_t / m,
// dt_c ~ 0.27 t_c at Z = 6. The default dt = 0.02 t_c of the two smallest grains sits an order
// of magnitude below all of these; time.step is capped at 0.1 t_c.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "physics_fixtures.hpp"
#include "sim/verlet.hpp"

using namespace gs;

namespace {

struct Excursion {
  double spin = 0;    // max |omega| / omega0
  double height = 0;  // max |y - y0| / xi0
};

// The disk squeezed by xi0 at each wall, spun at omega0, advanced `steps` steps of dt.
Excursion spin_between_walls(double dt, int steps) {
  const double r = test::kRav, xi0 = 1e-4 * r, omega0 = 1.0;
  Model m = test::table_one_model(dt);
  test::Disk d;
  d.x = 0.5;
  d.y = r - xi0;
  d.r = r;
  d.omega = omega0;
  // Friction high enough that the contacts stick at every amplitude this test reaches while
  // stable; once unstable, the Coulomb limit caps the torque but the spin still runs away.
  System s = test::build(m, {d}, test::make_walls(1.0, 0.0, 2.0 * (r - xi0)), 1e3);
  Excursion e;
  for (int k = 0; k < steps; ++k) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    e.spin = std::max(e.spin, std::fabs(s.grains.omega[0]) / omega0);
    e.height = std::max(e.height, std::fabs(s.grains.y[0] - (r - xi0)) / xi0);
    if (!std::isfinite(s.grains.omega[0])) {
      e.spin = INFINITY;
      break;
    }
  }
  return e;
}

double critical_step() { return std::sqrt(test::disk_mass(test::kRav) / test::kKt); }

}  // namespace

TEST(Stability, RotationalModeStableJustBelowItsLimit) {
  // At 0.9 dt_c the leapfrog oscillation is bounded: its velocity amplitude exceeds the
  // continuous one by at most 1 / sqrt(1 - (omega dt / 2)^2) = 2.3; allow 3.
  const Excursion e = spin_between_walls(0.9 * critical_step(), 20000);
  EXPECT_LT(e.spin, 3.0);
  EXPECT_LT(e.height, 1e-6);  // the normal mode is not excited (no spin-normal coupling)
}

TEST(Stability, RotationalModeDivergesJustAboveItsLimitWhileTheNormalModeWouldBeStable) {
  // At 1.1 dt_c: omega_rot dt = 2.2 > 2, the leapfrog root |lambda| = 1.9 per step grows the
  // spin 1e3-fold within a few tens of steps (capped later only by the Coulomb limit). The
  // normal mode alone, omega_y dt = 1.1 sqrt(2 k_n / k_t) = 1.59 < 2, would be stable.
  const double dt = 1.1 * critical_step();
  EXPECT_LT(std::sqrt(2.0 * test::kKn / test::disk_mass(test::kRav)) * dt, 2.0);
  const Excursion e = spin_between_walls(dt, 400);
  EXPECT_GT(e.spin, 1e3);
}

TEST(Stability, LimitInUnitsOfTheContactDuration) {
  // dt_c / t_c = sqrt(k_n / k_t) / pi for this contact (t_c = pi sqrt(m / k_n)).
  const double m = test::disk_mass(test::kRav);
  const double tc = std::numbers::pi * std::sqrt(m / test::kKn);
  EXPECT_NEAR(critical_step() / tc, std::sqrt(test::kKn / test::kKt) / std::numbers::pi, 1e-12);
  EXPECT_NEAR(critical_step() / tc, 0.325, 5e-4);
}
