// Without damping or friction the step is symplectic (velocity Verlet) and the contact forces
// are conservative: a gas of disks between fixed walls keeps its energy without drift, and
// its x-momentum exactly (pair forces cancel; frictionless walls push only along y).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/physics_fixtures.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"

namespace gs {
namespace {

// 64 disks (delta = 0.2) in an 8 x 8 box of cells of 3 Rav (area fraction ~0.35), walls fixed,
// random velocities of +-20 m/s per component, no rotation. dt = t_c/50 for the smallest pair.
struct Gas {
  System s;
  std::int64_t collisions = 0;  // contacts that began (pairs and walls), counted on samples
};

Gas make_gas(std::uint64_t seed = 777) {
  const double delta = 0.2, r_min = test::kRav * (1 - delta);
  const double dt = test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0;
  test::LoosePacking p = test::loose_packing(8, 8, 3.0 * test::kRav, delta, 12345);
  Rng rng(seed);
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

// Energy of one gas over 200k steps (~0.04 s: each disk travels ~0.4 m = 10 diameters and
// collides many times), sampled every 100 steps: the largest relative excursion from E0 and
// the drift (mean of the last tenth - mean of the first tenth) / E0.
struct EnergyRecord {
  double worst = 0, drift = 0;
  std::int64_t started = 0;  // pair contacts seen starting (a lower bound of the collisions)
};

EnergyRecord energy_record(System& s, int steps) {
  const double e0 = total_energy(s);
  const int every = 100, samples = steps / every;
  std::vector<double> e(samples);
  EnergyRecord r;
  std::int64_t in_force_prev = 0;
  for (int q = 0; q < samples; ++q) {
    for (int k = 0; k < every; ++k) advance(s, s.walls.y_bottom, s.walls.y_top);
    e[q] = total_energy(s);
    r.worst = std::fmax(r.worst, std::fabs(e[q] / e0 - 1.0));
    const std::int64_t in_force = contacts_in_force(s);
    if (in_force > in_force_prev) r.started += in_force - in_force_prev;
    in_force_prev = in_force;
  }
  double first = 0.0, last = 0.0;
  const int tenth = samples / 10;
  for (int q = 0; q < tenth; ++q) {
    first += e[q] / tenth;
    last += e[samples - tenth + q] / tenth;
  }
  r.drift = (last - first) / e0;
  return r;
}

TEST(Conservation, ElasticGasConservesEnergyWithoutDrift) {
  // Velocity Verlet keeps a shadow energy: E oscillates by O((omega0 dt)^2) ~ (pi/50)^2 of the
  // energy held in contacts, with no secular growth. But each collision's onset and end (the
  // force's kink at xi = 0) leaves a small energy error of either sign, so over a few hundred
  // collisions one gas's energy random-walks: measured over 8 gases (velocity seeds 777-784)
  // the drift of single gases ranges over +-3e-4 of E0 whatever the rounding of the normal
  // (a single seed is no test of drift: seed 777 gave -3.7e-7 with n = d/|d| by two
  // divisions, 8e-5 with one reciprocal). Without secular growth the drifts scatter about 0:
  // every gas stays within 5e-4 (excursion and drift) and the mean drift of the 8 lies within
  // 3 standard errors of 0. A real secular drift fails both: the control below (forces at t
  // reused for the second half kick, i.e. explicit Euler on velocities) gains energy at every
  // collision, by orders of magnitude more.
  std::vector<double> drifts;
  for (std::uint64_t seed = 777; seed < 785; ++seed) {
    Gas gas = make_gas(seed);
    const EnergyRecord r = energy_record(gas.s, 200000);
    std::printf("seed %llu: max rel. excursion %.3e, drift %.3e, contacts started >= %lld\n",
                static_cast<unsigned long long>(seed), r.worst, r.drift, static_cast<long long>(r.started));
    EXPECT_GT(r.started, 100);  // the gas did collide
    EXPECT_LT(r.worst, 5e-4);
    drifts.push_back(r.drift);
  }
  double mean = 0.0, var = 0.0;
  for (double d : drifts) mean += d / static_cast<double>(drifts.size());
  for (double d : drifts) var += (d - mean) * (d - mean) / static_cast<double>(drifts.size() - 1);
  const double sem = std::sqrt(var / static_cast<double>(drifts.size()));
  std::printf("mean drift %.3e +- %.3e (standard error)\n", mean, sem);
  EXPECT_LT(std::fabs(mean), 3.0 * sem + 1e-6);
}

TEST(Conservation, ControlWithoutVerletsSecondKickDrifts) {
  // The control of the test above: the same gas, but each step's second half kick uses the
  // forces at t instead of t + dt (v_{n+1} = v_n + dt f(x_n) / m: explicit Euler on the
  // velocities, not symplectic). In a linear spring of frequency omega0 that multiplies the
  // energy by 1 + (omega0 dt)^2 per step while in contact; over a collision of ~50 steps,
  // (1 + (pi/50)^2)^50 - 1 ~ 0.2 of the collision's energy. So the gas gains energy at every
  // collision, orders of magnitude beyond the 5e-4 the Verlet test allows.
  Gas gas = make_gas(777);
  System& s = gas.s;
  const double e0 = total_energy(s);
  Column<double> fx, fy, tq;
  for (int k = 0; k < 20000; ++k) {
    fx = s.grains.fx, fy = s.grains.fy, tq = s.grains.torque;  // forces at t
    if (kick_and_drift(s)) build_neighbors(s);
    verlet_forces(s, Finish::None);  // forces at t + dt, for the next step's first half kick only
    for (std::size_t i = 0; i < s.grains.size(); ++i) {
      s.grains.vx[i] += 0.5 * s.model.dt * fx[i] / s.grains.mass[i];
      s.grains.vy[i] += 0.5 * s.model.dt * fy[i] / s.grains.mass[i];
      s.grains.omega[i] += 0.5 * s.model.dt * tq[i] / s.grains.inertia[i];
    }
  }
  const double gain = total_energy(s) / e0 - 1.0;
  std::printf("explicit-Euler control: energy gain after 20k steps %.3e\n", gain);
  EXPECT_GT(gain, 1e-2);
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
