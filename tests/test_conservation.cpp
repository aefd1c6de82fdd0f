// Without damping or friction the step is symplectic (velocity Verlet) and the contact forces
// are conservative: a gas of disks between fixed walls keeps its energy without drift, and
// its x-momentum exactly (pair forces cancel; frictionless walls push only along y).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

// 64 disks (delta = 0.2) in an 8 x 8 box of cells of 3 Rav (area fraction ~0.35), walls fixed,
// random velocities of +-20 m/s per component, no rotation. dt = t_c/50 for the smallest pair.
struct Gas {
  System s;
  std::int64_t collisions = 0;  // contacts that began (pairs and walls), counted on samples
};

Gas make_gas() {
  const double delta = 0.2, r_min = test::kRav * (1 - delta);
  const double dt = test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0;
  test::LoosePacking p = test::loose_packing(8, 8, 3.0 * test::kRav, delta, 12345);
  Rng rng(777);
  for (test::Disk& d : p.disks) {
    d.vx = 20.0 * (2.0 * rng.uniform() - 1.0);
    d.vy = 20.0 * (2.0 * rng.uniform() - 1.0);
  }
  return {test::build(test::table_one_model(dt), p.disks, p.walls, 0.0)};
}

double total_energy(const System& s) { return kinetic_energy(s) + test::elastic_energy(s); }

double x_momentum(const System& s) {
  double p = 0.0;
  for (std::size_t k = 0; k < s.grains.size(); ++k) p += s.grains.mass[k] * s.grains.vx[k];
  return p;
}

TEST(Conservation, ElasticGasConservesEnergyWithoutDrift) {
  // Velocity Verlet keeps a shadow energy: E oscillates by O((omega0 dt)^2) ~ (pi/50)^2 of the
  // energy held in contacts, with no secular growth. Over 200k steps (~0.04 s, each disk travels
  // ~ 0.4 m = 10 diameters and collides many times) the largest excursion stays below 5e-4
  // relative and the mean of the last tenth equals that of the first tenth within 1e-5.
  // (Measured: excursion 1.2e-4, drift -3.7e-7.)
  Gas gas = make_gas();
  System& s = gas.s;
  const double e0 = total_energy(s);
  const int steps = 200000, every = 100, samples = steps / every;
  std::vector<double> e(samples);
  double worst = 0.0;
  std::int64_t in_force_prev = 0, started = 0;
  for (int q = 0; q < samples; ++q) {
    for (int k = 0; k < every; ++k) advance(s, s.walls.y_bottom, s.walls.y_top);
    e[q] = total_energy(s);
    worst = std::fmax(worst, std::fabs(e[q] / e0 - 1.0));
    const std::int64_t in_force = contacts_in_force(s);
    if (in_force > in_force_prev) started += in_force - in_force_prev;
    in_force_prev = in_force;
  }
  double first = 0.0, last = 0.0;
  const int tenth = samples / 10;
  for (int q = 0; q < tenth; ++q) {
    first += e[q] / tenth;
    last += e[samples - tenth + q] / tenth;
  }
  std::printf("energy: max rel. excursion %.3e, drift (last - first tenth) / E0 = %.3e, "
              "pair contacts seen starting >= %lld\n",
              worst, (last - first) / e0, static_cast<long long>(started));
  EXPECT_GT(started, 100);  // the gas did collide
  EXPECT_LT(worst, 5e-4);
  EXPECT_NEAR(last / first, 1.0, 1e-5);
}

TEST(Conservation, ElasticGasConservesXMomentumToRoundOff) {
  // Pair forces on i and j are exact negatives (one value, two signs) and frictionless walls
  // exert no x force, so sum m vx changes only by the rounding of v += dt/2 f/m:
  // |Delta p_x| <= ~1e-12 of sum m |vx| after 50k steps. Without friction nothing spins.
  Gas gas = make_gas();
  System& s = gas.s;
  const double p0 = x_momentum(s);
  double scale = 0.0;
  for (std::size_t k = 0; k < s.grains.size(); ++k) scale += s.grains.mass[k] * std::fabs(s.grains.vx[k]);
  for (int k = 0; k < 50000; ++k) advance(s, s.walls.y_bottom, s.walls.y_top);
  std::printf("x-momentum: |p - p0| / sum m|vx| = %.3e\n", std::fabs(x_momentum(s) - p0) / scale);
  EXPECT_NEAR(x_momentum(s), p0, 1e-12 * scale);
  for (double w : s.grains.omega) EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace gs
