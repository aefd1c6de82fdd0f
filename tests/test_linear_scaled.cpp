// The linear law with stiffnesses scaled by the contact's effective radius (contact.law =
// "linear_scaled", docs/CONTACT_LAWS.md): k = k_n 2 R* / Rav and k_t = k_s 2 R* / Rav, with
// R* = r_i r_j / (r_i + r_j) for two grains and R* = r for a grain on a wall, so that two grains
// of radius Rav have Table I's stiffnesses. Against numbers derived here: the static forces of
// a pair and a wall contact, the undamped and damped collisions of unequal disks and of a disk
// on a wall (duration pi sqrt(m*/k), one restitution for every pair), the tangential
// stiffness, the time step, the refusals; and the whole protocol resumed and threaded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "app/runner.hpp"
#include "run_fixtures.hpp"
#include "sim/config.hpp"
#include "sim/forces.hpp"
#include "sim/material.hpp"
#include "sim/model.hpp"
#include "sim/parallel.hpp"
#include "sim/verlet.hpp"
#include "tests/physics_fixtures.hpp"

namespace fs = std::filesystem;

namespace gs {
namespace {

using test::kKn;
using test::kKt;
using test::kRav;

Model scaled_model(double dt, double zeta = 0.0) {
  Model m = test::table_one_model(dt);
  m.law = ContactLawKind::LinearScaled;
  m.zeta = zeta;
  return m;
}

TEST(LinearScaled, StaticForcesScaleWithTheEffectiveRadius) {
  // Disks of radii 0.01 and 0.03 m (Rav = 0.02 m) pressed to xi = 2e-4 m, at rest: R* = 0.0075
  // m, k = k_n 2 (0.0075 / 0.02) = 0.75 k_n, fn = 0.75 k_n xi = 2.8695e7 N/m. The second disk
  // also presses the top wall by 1e-4 m: R* = r = 0.03 m, k = 3 k_n, fn = 3 k_n 1e-4 =
  // 5.739e7 N/m. No motion, so no dashpot.
  const double ra = 0.01, rb = 0.03, xi = 2e-4, xw = 1e-4;
  std::vector<test::Disk> disks{{0.5, 0.5, ra}, {0.5 + ra + rb - xi, 0.5, rb}};
  disks[1].y = 1.0 - rb + xw;
  disks[0].y = disks[1].y;
  System s = test::build(scaled_model(1e-8, 0.3), disks, test::make_walls(1.0, 0.0, 1.0), 0.3);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_NEAR(s.pairs.fn[0], 0.75 * kKn * xi, 1e-9 * kKn * xi);
  EXPECT_NEAR(s.wall.fn_top[1], 3.0 * kKn * xw, 1e-6 * kKn * xw);
  EXPECT_EQ(s.wall.fn_top[0], 0.0);
  // The linear law on the same disks: Table I's k_n for both.
  Model linear = test::table_one_model(1e-8);
  linear.zeta = 0.3;
  System l = test::build(linear, disks, test::make_walls(1.0, 0.0, 1.0), 0.3);
  EXPECT_NEAR(l.pairs.fn[0], kKn * xi, 1e-9 * kKn * xi);
  EXPECT_NEAR(l.wall.fn_top[1], kKn * xw, 1e-6 * kKn * xw);
}

struct Hit {
  double restitution = 0, duration = 0, expected_duration = 0;
};

// Head-on collision of disks of radii ra, rb at relative speed v0 (centre-of-mass frame), no
// friction, dt = t_c / 50 with t_c = pi / omega0, omega0 = sqrt(k / m*), k = k_n 2 R* / Rav.
// The end is interpolated on the unclamped force k xi - gamma_n vn as in test_collision.cpp.
// Expected: the clamped law's restitution_for_damping_ratio(zeta) and contact_duration(zeta,
// omega0) (sim/model.cpp), since gamma_n = 2 zeta sqrt(k m*) with the pair's own k.
Hit pair_collision(double ra, double rb, double zeta, double v0) {
  const double ma = test::disk_mass(ra), mb = test::disk_mass(rb);
  const double m_eff = test::reduced_mass(ma, mb);
  const double k = kKn * 2.0 * (ra * rb / (ra + rb)) / kRav;
  const double omega0 = std::sqrt(k / m_eff);
  const double dt = std::numbers::pi / omega0 / 50.0;
  const double g0 = 5.5 * v0 * dt;
  std::vector<test::Disk> disks(2);
  disks[0] = {1.0 - ra - 0.5 * g0, 0.5, ra, v0 * mb / (ma + mb), 0.0, 0.0};
  disks[1] = {1.0 + rb + 0.5 * g0, 0.5, rb, -v0 * ma / (ma + mb), 0.0, 0.0};
  System s = test::build(scaled_model(dt, zeta), disks, test::make_walls(2.0, 0.0, 1.0), 0.0);
  auto vn = [&] { return s.grains.vx[1] - s.grains.vx[0]; };
  Hit h;
  h.expected_duration = contact_duration(zeta, omega0);
  double f_prev = 0.0;
  bool touched = false;
  for (int step = 1; step < 5000; ++step) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    const double f = s.pairs.fn[0];
    if (f > 0.0) touched = true;
    if (touched && f == 0.0) {
      const double f_unclamped = k * s.pairs.overlap[0] - pair_gamma_n(s.model, s.pairs, 0) * vn();
      h.duration = (step - 1) * dt + dt * f_prev / (f_prev - f_unclamped) - g0 / v0;
      h.restitution = vn() / v0;
      return h;
    }
    f_prev = f;
  }
  ADD_FAILURE() << "the collision did not end";
  return h;
}

TEST(LinearScaled, UnequalDisksCollideWithThePairsStiffness) {
  // Radii Rav and Rav / 2: R* = Rav / 3, k = (2/3) k_n. Undamped: e = 1 and t_c = pi sqrt(m*/k),
  // sqrt(3/2) = 1.2247 times the linear law's for the same disks. Damped for e = 0.7: the
  // restitution is 0.7 within 1 % (a dashpot from Table I's k_n instead of the pair's k would
  // give the pair the damping ratio zeta sqrt(3/2) and e = 0.65).
  for (double e : {1.0, 0.7}) {
    const double zeta = damping_ratio_for_restitution(e);
    const Hit h = pair_collision(kRav, 0.5 * kRav, zeta, 1.0);
    std::printf("linear_scaled, radii Rav and Rav/2, e = %.2f: measured e = %.6f, duration %.6e s (expected %.6e)\n",
                e, h.restitution, h.duration, h.expected_duration);
    EXPECT_NEAR(h.restitution, e, 0.01 * e);
    EXPECT_NEAR(h.duration, h.expected_duration, 0.01 * h.expected_duration);
  }
  const double m_eff = test::reduced_mass(test::disk_mass(kRav), test::disk_mass(0.5 * kRav));
  const Hit h = pair_collision(kRav, 0.5 * kRav, 0.0, 1.0);
  EXPECT_NEAR(h.duration / test::undamped_duration(kKn, m_eff), std::sqrt(1.5), 0.01 * std::sqrt(1.5));
  // The restitution that the Table I dashpot would have given this pair, for the comment.
  EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(0.7) * std::sqrt(1.5)), 0.65, 0.01);
}

TEST(LinearScaled, TwoAverageGrainsHaveTableOnesStiffness) {
  // Radii Rav and Rav: R* = Rav / 2, k = k_n: the duration of the linear law, pi sqrt(m/(2 k_n)).
  const Hit h = pair_collision(kRav, kRav, 0.0, 1.0);
  const double t = test::undamped_duration(kKn, 0.5 * test::disk_mass(kRav));
  EXPECT_NEAR(h.duration, t, 0.005 * t);
}

TEST(LinearScaled, DiskOnAWallHasTheWallsStiffnessAndTheSameRestitution) {
  // A disk of radius Rav / 2 falling on the bottom wall at 1 m/s: R* = r, m* = m, k = k_n 2 r /
  // Rav = k_n; and a disk of radius Rav: k = 2 k_n, t_c = pi sqrt(m / (2 k_n)). e = 0.7 within 1 %.
  for (double r : {0.5 * kRav, kRav}) {
    const double mass = test::disk_mass(r), k = kKn * 2.0 * r / kRav, v0 = 1.0;
    const double omega0 = std::sqrt(k / mass);
    const double dt = std::numbers::pi / omega0 / 50.0;
    const double zeta = damping_ratio_for_restitution(0.7);
    const double g0 = 5.5 * v0 * dt;
    System s = test::build(scaled_model(dt, zeta), {{0.5, r + g0, r, 0.0, -v0, 0.0}},
                           test::make_walls(1.0, 0.0, 1.0), 0.0);
    const double gamma_n = 2.0 * zeta * std::sqrt(k * mass);
    double f_prev = 0.0, duration = 0.0;
    bool touched = false;
    for (int step = 1; step < 5000; ++step) {
      advance(s, s.walls.y_bottom, s.walls.y_top);
      const double f = s.wall.fn_bottom[0];
      if (f > 0.0) touched = true;
      if (touched && f == 0.0) {
        const double f_unclamped = k * s.wall.overlap_bottom[0] - gamma_n * s.grains.vy[0];
        duration = (step - 1) * dt + dt * f_prev / (f_prev - f_unclamped) - g0 / v0;
        break;
      }
      f_prev = f;
    }
    ASSERT_TRUE(touched);
    EXPECT_NEAR(s.grains.vy[0] / v0, 0.7, 0.007) << "r = " << r;
    EXPECT_NEAR(duration, contact_duration(zeta, omega0), 0.01 * contact_duration(zeta, omega0)) << "r = " << r;
  }
}

TEST(LinearScaled, TangentialStiffnessScalesLikeTheNormalOne) {
  // Disks of radii Rav and Rav / 2 at xi = 1e-4 m, held in place while the second one's velocity
  // is v along y (no dashpot, no rotation): each force evaluation advances the spring by vt dt =
  // 1e-7 m, and ft = -k_t s with k_t = k_s 2 R* / Rav = (2/3) k_s (1.2221e4 N/m per evaluation),
  // up to the Coulomb limit mu fn = 0.5 (2/3) k_n 1e-4 = 6.377e6 N/m (at the 522nd), where it
  // stays.
  const double ra = kRav, rb = 0.5 * kRav, xi = 1e-4, dt = 1e-9, v = 100.0, mu = 0.5;
  const double kt = kKt * 2.0 / 3.0, limit = mu * kKn * 2.0 / 3.0 * xi;
  std::vector<test::Disk> disks{{0.5, 0.5, ra}, {0.5 + ra + rb - xi, 0.5, rb, 0.0, v, 0.0}};
  System s = test::build(scaled_model(dt), disks, test::make_walls(1.0, 0.0, 1.0), mu);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_NEAR(s.pairs.fn[0], limit / mu, 1e-9 * limit / mu);
  int sticking = 0, capped = 0;
  for (int step = 2; step <= 800; ++step) {  // build() evaluated the forces once
    compute_forces(s);
    const double spring_force = kt * v * dt * step;
    if (spring_force < limit - 2 * kt * v * dt) {
      EXPECT_NEAR(std::fabs(s.pairs.ft[0]), spring_force, 1e-9 * spring_force) << "evaluation " << step;
      ++sticking;
    } else if (spring_force > limit + 2 * kt * v * dt) {
      EXPECT_NEAR(std::fabs(s.pairs.ft[0]), limit, 1e-9 * limit) << "evaluation " << step;
      ++capped;
    }
  }
  EXPECT_GT(sticking, 500);
  EXPECT_GT(capped, 250);
}

TEST(LinearScaledConfig, TimeStepComesFromTheTwoSmallestGrainsScaledStiffness) {
  // Two grains of radius r_min = Rav (1 - delta): k = k_n r_min / Rav, t_c = pi sqrt(m_eff / k)
  // = pi sqrt(rho pi r_min Rav / (2 k_n)), sqrt(Rav / r_min) times the linear law's (at the
  // default delta = 0.5: sqrt 2). Of every pair with a grain of radius r_min (radii r_min and
  // lambda r_min, lambda >= 1) and the wall, this is the shortest: m*/k relative to it is
  // lambda (1 + lambda) / (1 + lambda^2) >= 1 (equality at lambda = 1 and as lambda -> infinity,
  // the wall's limit).
  Config c;
  c.contact.law = "linear_scaled";
  const double rav = c.packing.mean_radius, r = rav * (1 - c.packing.polydispersity);
  const double rho = c.packing.density, kn = c.contact.normal_stiffness;
  const double tc = std::numbers::pi * std::sqrt(rho * std::numbers::pi * r * rav / (2.0 * kn));
  EXPECT_NEAR(contact_time_min(c), tc, 1e-12 * tc);
  Config linear;
  EXPECT_NEAR(contact_time_min(c) / contact_time_min(linear), std::sqrt(2.0), 1e-12);
  for (double lambda : {1.0, 1.5, 1 + std::sqrt(2.0), 3.0, 100.0}) {
    const double r2 = lambda * r, m1 = rho * std::numbers::pi * r * r, m2 = rho * std::numbers::pi * r2 * r2;
    const double m_eff = m1 * m2 / (m1 + m2), k = kn * 2.0 * (r * r2 / (r + r2)) / rav;
    EXPECT_GE(std::numbers::pi * std::sqrt(m_eff / k), tc * (1 - 1e-12)) << "lambda = " << lambda;
  }
  const double wall = std::numbers::pi * std::sqrt(rho * std::numbers::pi * r * r / (kn * 2.0 * r / rav));
  EXPECT_NEAR(wall, tc, 1e-12 * tc);  // the wall: the limit lambda -> infinity
  const Model m = make_model(c, r);
  EXPECT_EQ(m.law, ContactLawKind::LinearScaled);
  EXPECT_NEAR(m.dt, c.time.step_fraction * tc, 1e-12 * m.dt);
  EXPECT_NEAR(m.zeta, damping_ratio_for_restitution(c.damping.restitution), 1e-15);
  EXPECT_EQ(stiffness_scale(m, 0.5 * rav), 1.0);
  EXPECT_EQ(stiffness_scale(make_model(linear, r), 0.1 * rav), 1.0);
}

TEST(LinearScaledConfig, OdeIntegratorsRefuseIt) {
  try {
    parse_config("[contact]\nlaw = \"linear_scaled\"\n[integrator]\nmethod = \"arkode\"\n", "run.toml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.toml"), std::string::npos) << what;
    EXPECT_TRUE(what.find("contact.law") != std::string::npos || what.find("SUNDIALS") != std::string::npos) << what;
  }
  EXPECT_NO_THROW(parse_config("[contact]\nlaw = \"linear_scaled\"\n", "run.toml"));
}

TEST(LinearScaledRun, ResumedAndThreadedRunsEndBitIdentical) {
  // The whole protocol (compaction and two cycles of 40 grains): stopped and resumed, and on two
  // threads, the same checkpoint bits as one uninterrupted single-thread run; and not the bits
  // of the linear law.
  const auto config = [](const char* law) {
    Config c = test::small_run_config(40);
    c.contact.law = law;
    c.loading.max_cycles = 2;
    c.loading.min_cycles = 2;
    return c;
  };
  parallel_min_iterations() = 1;  // take the threaded path even for 40 grains
  const fs::path ref = test::fresh_dir("scaled-ref"), resumed = test::fresh_dir("scaled-resumed"),
                 threads = test::fresh_dir("scaled-threads"), linear = test::fresh_dir("scaled-linear");
  ASSERT_EQ(run_new(config("linear_scaled"), ref, test::quiet()), 0);
  const auto digests = test::checkpoint_digests(ref);
  ASSERT_EQ(digests.size(), 3u);
  ASSERT_EQ(run_new(config("linear_scaled"), resumed, test::quiet(1, 1)), 0);
  ASSERT_EQ(resume_run(resumed, test::quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(resumed), digests);
  ASSERT_EQ(run_new(config("linear_scaled"), threads, test::quiet(2)), 0);
  EXPECT_EQ(test::checkpoint_digests(threads), digests);
  ASSERT_EQ(run_new(config("linear"), linear, test::quiet()), 0);
  EXPECT_NE(test::checkpoint_digests(linear), digests);
  for (const auto& d : {ref, resumed, threads, linear}) fs::remove_all(d);
}

}  // namespace
}  // namespace gs
