// Integrators (sim/integrator.hpp, docs/INTEGRATORS.md): velocity Verlet against the SUNDIALS
// adaptive steppers, ARKODE ERKStep (Dormand-Prince 5(4)) and CVODE Adams, advancing the same
// system with the same contact law (in rate form for the ODE steppers). Without SUNDIALS the
// comparisons are skipped and the refusal of the SUNDIALS methods is tested instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sim/integrator.hpp"
#include "sim/make_integrator.hpp"
#include "app/integrator_compare.hpp"
#include "sim/protocol.hpp"
#include "app/runner.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"
#include "tests/physics_fixtures.hpp"
#include "tests/run_fixtures.hpp"

namespace gs {
namespace {

using test::kKn;

Config::Integrator settings(IntegratorMethod m, double rtol = 1e-9) {
  Config::Integrator s;
  s.method = m;
  s.relative_tolerance = rtol;
  s.absolute_tolerance = rtol / 100.0;
  return s;
}

const IntegratorMethod kAll[] = {IntegratorMethod::Verlet, IntegratorMethod::Arkode, IntegratorMethod::Cvode};
const IntegratorMethod kSundials[] = {IntegratorMethod::Arkode, IntegratorMethod::Cvode};

#define REQUIRE_SUNDIALS() \
  if (!sundials_available()) GTEST_SKIP() << "built without SUNDIALS"

// The damping ratio of e = 0.7 for the clamped law (model.cpp): 0.12221.
double zeta_07() { return damping_ratio_for_restitution(0.7); }

// Advance s by `steps` steps of its dt; the walls move at constant velocities (vb, vt) from
// where they are, their positions computed from the step count (no accumulation).
void run(System& s, Integrator& integrator, std::int64_t steps, double vb = 0.0, double vt = 0.0) {
  const double yb0 = s.walls.y_bottom, yt0 = s.walls.y_top, t0 = s.time;
  const std::int64_t k0 = s.step;
  for (std::int64_t k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k0 + k) * s.model.dt - t0;
    integrator.step(s, yb0 + vb * t, yt0 + vt * t);
  }
}

// The largest contact force (pairs and walls) of s [N/m].
double max_contact_force(const System& s) {
  double f = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p) f = std::max(f, std::hypot(pair_fx(s, p), pair_fy(s, p)));
  for (std::size_t k = 0; k < s.grains.size(); ++k)
    f = std::max({f, std::hypot(s.wall.fn_bottom[k], s.wall.ft_bottom[k]), std::hypot(s.wall.fn_top[k], s.wall.ft_top[k])});
  return f;
}

// Grain pairs in force, as (i, j).
std::set<std::pair<int, int>> contacts(const System& s) {
  std::set<std::pair<int, int>> c;
  for (std::size_t p = 0; p < s.pairs.size(); ++p)
    if (s.pairs.fn[p] > 0.0) c.insert({s.pairs.i[p], s.pairs.j[p]});
  return c;
}

// ---------------------------------------------------------------------------- Verlet

TEST(VerletIntegrator, IsAdvanceBitForBit) {
  // The production path is gs::advance itself behind one virtual call per step: the same
  // state after 200 steps of a colliding frictional cluster, to the bit.
  test::LoosePacking p = test::loose_packing(4, 3, 2.6 * test::kRav, 0.3, 5);
  for (std::size_t k = 0; k < p.disks.size(); ++k) p.disks[k].vx = (k % 2 ? 3.0 : -3.0);
  Model m = test::table_one_model(1e-7);
  m.zeta = zeta_07();
  m.tfrac = 0.5;
  System a = test::build(m, p.disks, p.walls, 0.3), b = a;
  VerletIntegrator verlet;
  for (int k = 0; k < 2000; ++k) {
    advance(a, a.walls.y_bottom + 1e-7, a.walls.y_top - 1e-7);
    verlet.step(b, b.walls.y_bottom + 1e-7, b.walls.y_top - 1e-7);
  }
  EXPECT_EQ(a.grains.x, b.grains.x);
  EXPECT_EQ(a.grains.vx, b.grains.vx);
  EXPECT_EQ(a.grains.omega, b.grains.omega);
  EXPECT_EQ(a.pairs.spring, b.pairs.spring);
  EXPECT_EQ(verlet.stats().steps, 2000);
}

// ---------------------------------------------------------------------------- two disks

struct Collision {
  double restitution = 0, duration = 0, omega0 = 0;
};

// Head-on collision of two equal disks (Rav, quartz) at relative speed v0 = 1 m/s in the
// centre-of-mass frame, mu = 0, damping ratio zeta, as in test_collision.cpp: the gap g0 closes
// without force, so contact starts at g0 / v0; it ends when the clamped normal force vanishes,
// interpolated linearly between the two time steps around the zero of kn xi - gamma_n vn.
// Verlet runs at dt = t_c/50; the ODE steppers' time step (their output interval) is t_c/1000,
// so that the linear interpolation of the force zero (error ~ dt^2 f''/(8 f') ~ 1e-6 t_c) does
// not hide their accuracy.
Collision collide(IntegratorMethod method, double zeta) {
  const double r = test::kRav, m = test::disk_mass(r);
  const double omega0 = std::sqrt(kKn / (0.5 * m));
  const double tc = std::numbers::pi / omega0;
  const double dt = tc / (method == IntegratorMethod::Verlet ? 50.0 : 1000.0);
  Model md = test::table_one_model(dt);
  md.zeta = zeta;
  const double v0 = 1.0, g0 = 0.05 * v0 * tc + 0.5 * v0 * dt;  // touch mid-step
  std::vector<test::Disk> disks(2);
  disks[0] = {1.0 - r - 0.5 * g0, 0.5, r, 0.5 * v0, 0.0, 0.0};
  disks[1] = {1.0 + r + 0.5 * g0, 0.5, r, -0.5 * v0, 0.0, 0.0};
  System s = test::build(md, disks, test::make_walls(2.0, 0.0, 1.0), 0.0);
  std::unique_ptr<Integrator> integrator = make_integrator(settings(method));
  auto vn = [&] { return s.grains.vx[1] - s.grains.vx[0]; };  // n = (-1, 0): vn = v_j - v_i
  Collision c;
  c.omega0 = omega0;
  double f_prev = 0.0;
  bool touched = false;
  for (std::int64_t k = 1; k < static_cast<std::int64_t>(10 * tc / dt); ++k) {
    integrator->step(s, s.walls.y_bottom, s.walls.y_top);
    const double f = s.pairs.fn[0];
    if (f > 0.0) touched = true;
    if (touched && f == 0.0) {
      const double f_unclamped = kKn * s.pairs.overlap[0] - pair_gamma_n(s.model, s.pairs, 0) * vn();
      const double t_end = static_cast<double>(k - 1) * dt + dt * f_prev / (f_prev - f_unclamped);
      c.duration = t_end - g0 / v0;
      c.restitution = vn() / v0;
      return c;
    }
    f_prev = f;
  }
  ADD_FAILURE() << "the collision did not end";
  return c;
}

TEST(TwoDiskCollision, AllIntegratorsReproduceTheAnalyticRestitutionAndDuration) {
  // e = 0.7 gives zeta = 0.12221 for the clamped law; the exact restitution is
  // restitution_for_damping_ratio(zeta) and the duration contact_duration(zeta, omega0) =
  // theta / (omega0 sqrt(1 - zeta^2)) (model.cpp). Verlet at t_c/50 is within 1%: its dashpot
  // sees the half-step velocity, which stiffens the contact by ~zeta omega0 dt = 0.77%
  // (test_collision.cpp). The ODE steppers integrate the law with the true velocity at
  // rtol 1e-9, atol 1e-11 (velocities in Rav/t_c: 4e-8 m/s per step, ~100 steps in contact):
  // e and the duration within 1e-5. (Measured: Verlet e +6.9e-3, duration -4.2e-3; ARKODE
  // +2.5e-6, +4e-8; CVODE +5e-7, +3e-8.)
  const double zeta = zeta_07();
  const double e_exact = restitution_for_damping_ratio(zeta);
  for (IntegratorMethod m : kAll) {
    if (m != IntegratorMethod::Verlet && !sundials_available()) continue;
    const Collision c = collide(m, zeta);
    const double t_exact = contact_duration(zeta, c.omega0);
    std::printf("%-7s e = %.7f (exact %.7f, rel. err %+.2e), duration rel. err %+.2e\n", integrator_name(m),
                c.restitution, e_exact, c.restitution / e_exact - 1.0, c.duration / t_exact - 1.0);
    const double tol = m == IntegratorMethod::Verlet ? 1e-2 : 1e-5;
    EXPECT_NEAR(c.restitution, e_exact, tol * e_exact) << integrator_name(m);
    EXPECT_NEAR(c.duration, t_exact, tol * t_exact) << integrator_name(m);
  }
}

TEST(TwoDiskCollision, UndampedCollisionIsElasticForEveryIntegrator) {
  // zeta = 0: e = 1 and the duration is half a period, pi / omega0. Verlet is symplectic and
  // its error here is O((omega0 dt)^2) = (pi/50)^2 / 24 ~ 2e-4 in the duration (test
  // tolerance 1e-3, as in test_collision.cpp); the steppers within 1e-5.
  for (IntegratorMethod m : kAll) {
    if (m != IntegratorMethod::Verlet && !sundials_available()) continue;
    const Collision c = collide(m, 0.0);
    const double half_period = std::numbers::pi / c.omega0;
    const double tol = m == IntegratorMethod::Verlet ? 1e-3 : 1e-5;
    std::printf("%-7s undamped: e - 1 = %+.2e, duration rel. err %+.2e\n", integrator_name(m), c.restitution - 1.0,
                c.duration / half_period - 1.0);
    EXPECT_NEAR(c.restitution, 1.0, tol) << integrator_name(m);
    EXPECT_NEAR(c.duration, half_period, tol * half_period) << integrator_name(m);
  }
}

// ---------------------------------------------------------------------------- a cluster

// 20 grains (delta = 0.3) between walls, compacted by Verlet with friction mu and e = 0.7:
// both walls close at 2 m/s to a box porosity of 0.22, then rest until the kinetic energy is
// below 1e-8 of the elastic energy (a static packing for this mu). dt = t_c/50 of the smallest
// possible pair. Made once per mu and copied.
System make_cluster(double mu) {
  const double delta = 0.3, r_min = test::kRav * (1 - delta);
  const double tc = test::undamped_duration(kKn, 0.5 * test::disk_mass(r_min));
  Model m = test::table_one_model(0.02 * tc);
  m.zeta = zeta_07();
  m.tfrac = 0.5;
  m.skin = 0.2 * test::kRav;
  test::LoosePacking p = test::loose_packing(5, 4, 2.8 * test::kRav, delta, 2024);
  System s = test::build(m, p.disks, p.walls, mu);
  test::compress_to_porosity(s, 0.22, 2.0, 2'000'000);
  test::relax_until_static(s, 1e-8, 2'000'000);
  s.step = 0;
  s.time = 0.0;
  return s;
}

const System& compacted_cluster(double mu) {
  if (mu > 0.0) {
    static const System frictional = make_cluster(0.3);
    return frictional;
  }
  static const System frictionless = make_cluster(0.0);
  return frictionless;
}

// The cluster compacted with mu, its forces evaluated at the state (springs held, true
// velocities) as every integrator's common start, with damping ratio zeta from here on.
System cluster_start(double mu, double zeta) {
  System s = compacted_cluster(mu);
  s.mu = mu;
  if (zeta != s.model.zeta) {
    s.model.zeta = zeta;
    build_neighbors(s);  // the pairs' dashpots come from zeta
  }
  SpringRates scratch;
  compute_forces_and_spring_rates(s, scratch);
  return s;
}

TEST(FrictionalCluster, VerletAndBothSundialsSteppersAgreeWithinTheStepSizeTolerance) {
  // The compacted cluster (mu = 0.3, e = 0.7) loaded by both walls at 0.5 m/s for 3 t_c.
  // Derived tolerance: Verlet's one first-order error is the dashpot's half-step velocity,
  // gamma (v(t - dt/2) - v(t)) ~ gamma a dt / 2 with a ~ f / m_eff, i.e. a relative force
  // error gamma dt / (2 m_eff) = zeta omega0 dt, largest for the smallest pair: zeta pi dt/t_c =
  // 0.1222 x pi x 0.02 = 7.7e-3. So the largest contact-force deviation from the reference must
  // stay below 7.7e-3 of the largest contact force. The two steppers at rtol 1e-9 must agree
  // with each other 100x better than that bound. (Measured: Verlet 1e-4, ARKODE-CVODE 1e-8.)
  REQUIRE_SUNDIALS();
  const System start = cluster_start(0.3, zeta_07());
  const double tc = contact_time_of(start), dt = start.model.dt;
  const std::int64_t steps = std::llround(3.0 * tc / dt);
  const double v = 0.5;
  std::vector<System> end;
  for (IntegratorMethod m : kAll) {
    System s = start;
    std::unique_ptr<Integrator> integrator = make_integrator(settings(m));
    run(s, *integrator, steps, v, -v);
    end.push_back(std::move(s));
  }
  const double f_max = max_contact_force(end[1]);
  const double bound = zeta_07() * std::numbers::pi * dt / tc;
  const Deviation verlet = deviation(end[0], end[1]), cvode = deviation(end[2], end[1]);
  std::printf("contacts %zu, largest force %.3e N/m; Verlet vs ARKODE: df/f_max %.2e (bound %.2e), dx %.2e m, "
              "dv %.2e m/s; CVODE vs ARKODE: df/f_max %.2e\n",
              contacts(end[1]).size(), f_max, verlet.contact_force / f_max, bound, verlet.position, verlet.velocity,
              cvode.contact_force / f_max);
  EXPECT_GT(contacts(end[1]).size(), 20u);  // a connected frictional packing
  EXPECT_LT(verlet.contact_force, bound * f_max);
  EXPECT_LT(cvode.contact_force, 0.01 * bound * f_max);
}

// The errors of Verlet at dt, dt/2, dt/4 against the ARKODE reference (rtol 1e-12) after 2 t_c
// of the cluster with all grains given random velocities of 0.1 m/s per component, walls at
// rest, and the observed orders log2 e(h)/e(h/2). The velocities move the grains by ~0.1 m/s /
// omega0 = 1.5e-7 m, far less than the overlaps (1e-5 m): no contact opens or closes, so the
// right-hand side is smooth.
struct Orders {
  double position[2], velocity[2];
};
Orders verlet_orders(double mu, double zeta) {
  System start = cluster_start(mu, zeta);
  Rng rng(99);
  for (std::size_t k = 0; k < start.grains.size(); ++k) {
    start.grains.vx[k] = 0.01 * (2.0 * rng.uniform() - 1.0);
    start.grains.vy[k] = 0.01 * (2.0 * rng.uniform() - 1.0);
  }
  SpringRates scratch;
  compute_forces_and_spring_rates(start, scratch);
  const double tc = contact_time_of(start), dt = start.model.dt;
  const std::int64_t steps = std::llround(2.0 * tc / dt);
  System ref = start;
  std::unique_ptr<Integrator> ark = make_integrator(settings(IntegratorMethod::Arkode, 1e-12));
  run(ref, *ark, steps);
  Deviation e[3];
  for (int q = 0; q < 3; ++q) {
    System s = start;
    s.model.dt = dt / (1 << q);
    VerletIntegrator verlet;
    run(s, verlet, steps << q);
    EXPECT_EQ(contacts(s), contacts(start)) << "a contact opened or closed: the case is not smooth";
    e[q] = deviation(s, ref);
  }
  Orders o;
  for (int q = 0; q < 2; ++q) {
    o.position[q] = std::log2(e[q].position / e[q + 1].position);
    o.velocity[q] = std::log2(e[q].velocity / e[q + 1].velocity);
  }
  std::printf("mu %.1f zeta %.3f: position errors %.3e %.3e %.3e m, orders %.2f %.2f; velocity orders %.2f %.2f\n",
              mu, zeta, e[0].position, e[1].position, e[2].position, o.position[0], o.position[1], o.velocity[0],
              o.velocity[1]);
  return o;
}

TEST(VerletOrder, IsTwoOnAnUndampedFrictionlessCluster) {
  // Velocity Verlet is second order for a smooth force law: halving dt quarters the error,
  // log2 e(h)/e(h/2) = 2 within 0.2. Undamped and frictionless, the linear springs with
  // persistent contacts are smooth. (Measured: 2.00 and 2.00.)
  REQUIRE_SUNDIALS();
  const Orders o = verlet_orders(0.0, 0.0);
  for (int q = 0; q < 2; ++q) {
    EXPECT_NEAR(o.position[q], 2.0, 0.2);
    EXPECT_NEAR(o.velocity[q], 2.0, 0.2);
  }
}

TEST(VerletOrder, IsOneWithTheHalfStepDashpot) {
  // With damping (e = 0.7) the dashpot sees the half-step velocity, an O(dt) force error
  // (zeta omega0 dt, above), so Verlet as implemented is first order: log2 e(h)/e(h/2) = 1
  // within 0.2. This is the honest order of the production integrator; its size at the
  // default dt is what FrictionalCluster above and compare-integrators bound.
  // (Measured: 1.0 and 1.0.)
  REQUIRE_SUNDIALS();
  const Orders o = verlet_orders(0.0, zeta_07());
  for (int q = 0; q < 2; ++q) {
    EXPECT_NEAR(o.position[q], 1.0, 0.2);
    EXPECT_NEAR(o.velocity[q], 1.0, 0.2);
  }
}

// ---------------------------------------------------------------------------- the protocol

// A 40-grain packing compacted by the protocol (Verlet), then the first loading branch to
// eps_yy = 0.02 (20 samples) under Verlet and under ARKODE from that same state.
TEST(LoadingBranch, StressStrainUnderVerletMatchesArkode) {
  // The stress is a sum of contact forces times branch vectors over the area, so its relative
  // deviation is bounded by that of the forces, zeta pi dt/t_c = 7.7e-3 (FrictionalCluster):
  // every sample's sigma_yy must agree within 7.7e-3 of the peak sigma_yy, and the strains
  // exactly (both follow the same prescribed walls). (Measured: 2e-4.)
  REQUIRE_SUNDIALS();
  Config c = test::small_run_config(40);
  c.loading.max_strain = 0.02;
  set_threads(1);
  Rng rng(c.packing.seed);
  Packing p = random_packing(c, rng);
  const double r_min = *std::min_element(p.grains.radius.begin(), p.grains.radius.end());
  System s = make_system(make_model(c, r_min), std::move(p.grains), p.walls);
  s.mu = c.compaction.friction;
  Protocol compaction(c, s);
  ASSERT_EQ(compaction.advance(s, nullptr).kind, Boundary::CompactionDone);
  build_neighbors(s);  // as the runner does at a checkpoint
  std::vector<std::vector<Sample>> series;
  for (IntegratorMethod m : {IntegratorMethod::Verlet, IntegratorMethod::Arkode}) {
    Config cm = c;
    cm.integrator = settings(m, 1e-8);
    System sm = s;
    Protocol branch(cm, compaction.state());
    ASSERT_EQ(branch.advance(sm, nullptr).kind, Boundary::CyclePeak);
    series.push_back(branch.record().samples);
  }
  ASSERT_EQ(series[0].size(), series[1].size());
  ASSERT_EQ(series[0].size(), 21u);
  const double peak = std::fabs(series[1].back().sigma_yy), dt = s.model.dt, tc = contact_time_of(s);
  const double bound = zeta_07() * std::numbers::pi * dt / tc;
  double worst = 0.0;
  for (std::size_t k = 0; k < series[0].size(); ++k) {
    EXPECT_EQ(series[0][k].eps_yy, series[1][k].eps_yy);
    worst = std::max(worst, std::fabs(series[0][k].sigma_yy - series[1][k].sigma_yy));
  }
  std::printf("peak sigma_yy %.4e Pa at eps_yy %.3f; largest Verlet - ARKODE difference %.2e of the peak (bound %.2e)\n",
              peak, series[1].back().eps_yy, worst / peak, bound);
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(worst, bound * peak);
}

// The whole protocol (compaction, relaxation, one cycle) of 20 grains under a SUNDIALS stepper
// through the runner: it finishes, and the journal records the integrator and its statistics.
void whole_protocol(IntegratorMethod m) {
  Config c = test::small_run_config(20);
  c.loading.max_cycles = c.loading.min_cycles = 1;
  c.loading.samples_per_branch = 10;
  c.integrator.method = m;
  const auto dir = test::fresh_dir(std::string("protocol-") + integrator_name(m));
  RunOptions opt;
  opt.progress = false;
  ASSERT_EQ(run_new(c, dir, opt), 0);
  std::ifstream in(dir / "journal.jsonl");
  std::string line;
  int stats = 0;
  bool finished = false;
  while (std::getline(in, line)) {
    if (line.find("\"event\":\"integrator_stats\"") != std::string::npos) {
      ++stats;
      EXPECT_NE(line.find(std::string("\"integrator\":\"") + integrator_name(m) + "\""), std::string::npos) << line;
      for (const char* key : {"\"steps\":", "\"rejected_steps\":", "\"smallest_step\":", "\"largest_step\":"})
        EXPECT_NE(line.find(key), std::string::npos) << key << " in " << line;
    }
    if (line.find("\"event\":\"run_finished\"") != std::string::npos) finished = true;
  }
  EXPECT_EQ(stats, 2);  // compaction and cycle 1
  EXPECT_TRUE(finished);
  std::filesystem::remove_all(dir);
}

TEST(WholeProtocol, RunsUnderArkodeAndJournalsItsStatistics) {
  REQUIRE_SUNDIALS();
  whole_protocol(IntegratorMethod::Arkode);
}

TEST(WholeProtocol, RunsUnderCvodeAndJournalsItsStatistics) {
  REQUIRE_SUNDIALS();
  whole_protocol(IntegratorMethod::Cvode);
}

// ---------------------------------------------------------------------------- comparison

TEST(CompareIntegrators, ReportsDeviationsOrdersAndTheVerdictOnTheCluster) {
  // compare-integrators on the frictional cluster over one t_c of loading: Verlet's deviations
  // shrink from dt to dt/4, the reference is resolved (CVODE agrees with ARKODE 10x better
  // than Verlet at dt/4), the default dt is within the 1% tolerance, and the JSON names every
  // run.
  REQUIRE_SUNDIALS();
  CompareStart start;
  start.system = cluster_start(0.3, zeta_07());
  start.v_bottom = 0.5;
  start.v_top = -0.5;
  start.source = "cluster";
  start.motion = "loading";
  const Comparison c = compare_integrators(start, CompareOptions{});
  std::printf("%s", comparison_text(c).c_str());
  ASSERT_EQ(c.runs.size(), 5u);
  EXPECT_EQ(c.steps, std::llround(contact_time_of(start.system) / start.system.model.dt));
  EXPECT_LT(c.runs[2].contact_force, c.runs[0].contact_force);
  EXPECT_TRUE(c.reference_resolved);
  EXPECT_TRUE(c.within_tolerance);
  EXPECT_GT(c.runs[3].stats.steps, 0);
  EXPECT_GT(c.runs[4].stats.steps, 0);
  const std::string json = comparison_json(c);
  for (const char* key : {"\"verlet dt/4\"", "\"arkode\"", "\"cvode\"", "\"verlet_order\"", "\"dt_within_tolerance\": true",
                          "\"rejected_steps\"", "\"smallest_step\"", "\"wall_seconds\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(CompareIntegrators, NeedSundials) {
  // Without SUNDIALS the comparison refuses plainly (the CLI exits 2 with that message).
  if (sundials_available()) GTEST_SKIP() << "built with SUNDIALS";
  CompareStart start;
  start.system = cluster_start(0.3, zeta_07());
  EXPECT_THROW(compare_integrators(start, CompareOptions{}), std::runtime_error);
}

// ---------------------------------------------------------------------------- configuration

TEST(IntegratorConfig, SundialsMethodsNeedABuildWithSundials) {
  // integrator.method = "arkode" / "cvode" is accepted exactly when SUNDIALS is built in;
  // otherwise the configuration is refused naming the key and what to do.
  for (const char* method : {"arkode", "cvode"}) {
    const std::string toml = std::string("[integrator]\nmethod = \"") + method + "\"\nrelative_tolerance = 1e-8\n";
    if (sundials_available()) {
      const Config c = parse_config(toml, "test.toml");
      EXPECT_STREQ(integrator_name(c.integrator.method), method);
      EXPECT_EQ(c.integrator.relative_tolerance, 1e-8);
      EXPECT_EQ(make_integrator(c.integrator)->method(), c.integrator.method);
    } else {
      try {
        parse_config(toml, "test.toml");
        ADD_FAILURE() << method << " accepted without SUNDIALS";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("integrator.method"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("SUNDIALS"), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_EQ(make_integrator(Config{}.integrator)->method(), IntegratorMethod::Verlet);  // the default
}

}  // namespace
}  // namespace gs
