// The Hertz-Mindlin law (sim/hertz_mindlin.hpp, docs/CONTACT_LAWS.md) against the analytic
// contact mechanics it implements: the normal force and its energy, the collision duration and
// its v^(-1/5) scaling, the restitution of the Tsuji dashpot, Mindlin's tangential stiffness
// with the Coulomb limit and the spring's rescaling, the incremental moduli of a prestressed
// triangular lattice, and the configuration (the mapping to the linear law, dt, refusals).
// Per unit thickness (docs/MODEL.md): masses kg/m, forces N/m, the sphere law read per metre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sim/config.hpp"
#include "sim/hertz_mindlin.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"
#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

// Quartz as in the config defaults: E = 95.04 GPa, nu = 0.08 (Table I).
constexpr double kYoung = 95.04e9, kNu = 0.08;
const double kEStar = hertz_effective_young(kYoung, kNu);  // 47.83 GPa
const double kGStar = hertz_effective_shear(kYoung, kNu);  // 11.46 GPa

Model hertz_model(double dt, double eta = 0.0) {
  Model m = test::table_one_model(dt);
  m.law = ContactLawKind::HertzMindlin;
  m.young_eff = kEStar;
  m.shear_eff = kGStar;
  m.hertz_eta = eta;
  m.tfrac = 0.5;
  return m;
}

HertzMindlinLaw law_of(const Model& m, double mu) {
  return {m.young_eff, m.shear_eff, mu, m.hertz_eta, m.gamma_n0, m.gamma_t0, m.tfrac};
}

TEST(HertzMindlin, EffectiveModuliOfOneMaterial) {
  // E* = E / (2 (1 - nu^2)) = 95.04 / (2 x 0.9936) = 47.826 GPa; G = E / (2 (1 + nu)) = 44 GPa,
  // G* = G / (2 (2 - nu)) = 44 / 3.84 = 11.458 GPa. And Table I's stiffnesses are Mindlin's
  // coefficients of this G: 4 G / (1 - nu) = 191.30 GPa, 8 G / (2 - nu) = 183.33 GPa, whose
  // ratio 2 (1 - nu) / (2 - nu) = 0.9583 is k_t / S_n of the law (8 G* a / 2 E* a).
  EXPECT_NEAR(kEStar, 47.826e9, 0.001e9);
  EXPECT_NEAR(kGStar, 11.4583e9, 0.0001e9);
  const double g = kYoung / (2 * (1 + kNu));
  EXPECT_NEAR(4 * g / (1 - kNu), test::kKn, 0.01e9);
  EXPECT_NEAR(8 * g / (2 - kNu), test::kKt, 0.02e9);
  EXPECT_NEAR(8 * kGStar / (2 * kEStar), test::kKt / test::kKn, 1e-4);
}

TEST(HertzMindlin, NormalForceAndEnergyFollowTheHertzLaw) {
  // At rest, fn = (4/3) E* sqrt(R*) xi^(3/2) for R* = 0.01 m (two disks of 0.02 m), and the
  // stored energy is its integral (8/15) E* sqrt(R*) xi^(5/2): checked against Simpson's rule
  // on fn (1000 intervals, error ~1e-9 relative) at xi = 1e-5 .. 1e-3 m; fn is 3/2-homogeneous:
  // fn(4 xi) = 8 fn(xi).
  const HertzMindlinLaw law{kEStar, kGStar, 0.3, 0.0, 0.0, 0.0, 0.5};
  const ContactBodies b{0.01, 1.0, 0.0};
  for (double xi : {1e-5, 1e-4, 1e-3}) {
    const HertzContact h = hertz_contact(law, xi, b);
    const ContactForce f = hertz_mindlin_force({xi, 0.0, 0.0}, h, law.mu, 0.0);
    const double expected = 4.0 / 3.0 * kEStar * std::sqrt(0.01) * std::pow(xi, 1.5);
    EXPECT_NEAR(f.fn, expected, 1e-13 * expected);
    const int n = 1000;
    double w = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double x = xi * k / n;
      const double fx = x > 0 ? hertz_contact(law, x, b).fn_elastic : 0.0;
      w += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * fx;
    }
    w *= xi / n / 3.0;
    const double e = hertz_mindlin_energy(law, xi, 0.01, 0.0);
    EXPECT_NEAR(e, 8.0 / 15.0 * kEStar * std::sqrt(0.01) * std::pow(xi, 2.5), 1e-13 * e);
    EXPECT_NEAR(w, e, 2e-6 * e);  // Simpson on xi^(3/2): the endpoint singularity limits it
  }
  EXPECT_NEAR(hertz_contact(law, 4e-4, b).fn_elastic, 8.0 * hertz_contact(law, 1e-4, b).fn_elastic,
              1e-12 * hertz_contact(law, 4e-4, b).fn_elastic);
}

TEST(HertzMindlin, PairLoopUsesTheReducedRadiusAndTheWallAFlat) {
  // Disks of radii 0.01 and 0.03 m pressed to xi = 2e-4 m, at rest: R* = 0.0075 m; the second
  // disk also presses the top wall by 1e-4 m with R* = r = 0.03 m. Forces as the law says.
  const double ra = 0.01, rb = 0.03, xi = 2e-4, xw = 1e-4;
  std::vector<test::Disk> disks{{0.5, 0.5, ra}, {0.5 + ra + rb - xi, 0.5, rb}};
  disks[1].y = 1.0 - rb + xw;
  disks[0].y = disks[1].y;
  System s = test::build(hertz_model(1e-7), disks, test::make_walls(1.0, 0.0, 1.0), 0.3);
  const double fp = 4.0 / 3.0 * kEStar * std::sqrt(ra * rb / (ra + rb)) * std::pow(xi, 1.5);
  const double fw = 4.0 / 3.0 * kEStar * std::sqrt(rb) * std::pow(xw, 1.5);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_NEAR(s.pairs.fn[0], fp, 1e-9 * fp);
  EXPECT_NEAR(s.wall.fn_top[1], fw, 1e-6 * fw);
  EXPECT_EQ(s.wall.fn_top[0], 0.0);
}

// Head-on collision of two equal disks of radius r at relative speed v0, no friction; dt =
// t_c / steps with t_c the undamped Hertz duration at this speed. Touch at g0 / v0 (no force
// before); the end is the step where the clamped normal force vanishes, interpolated on the
// unclamped force as in test_collision.cpp while the overlap is still positive (damped: the
// dashpot ends the contact first), else on the overlap (undamped: xi returns to 0 at a finite
// rate, while the force vanishes as xi^(3/2)). Returns duration [s] and restitution.
struct Hit {
  double duration = 0, restitution = 0, expected_duration = 0;
};

// Undamped Hertz duration (model.cpp, hertz_duration_factor): for m* xi'' = -K xi^(3/2),
// t_c = 3.21807 (m*/K)^(2/5) v^(-1/5), K = (4/3) E* sqrt(R*) (per unit thickness: K in N/m per
// m^(3/2), m* in kg/m). In Johnson's form 3.2181 (3/4)^(2/5) = 2.868:
// t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) (the oft-quoted 2.94 is the factor of xi_max / v).
double hertz_duration(double m_eff, double r_eff, double v) {
  const double k = 4.0 / 3.0 * kEStar * std::sqrt(r_eff);
  return hertz_duration_factor() * std::pow(m_eff / k, 0.4) * std::pow(v, -0.2);
}

Hit hertz_collision(double r, double v0, double eta, double steps = 200.0) {
  const double mass = test::disk_mass(r), m_eff = 0.5 * mass;
  Hit h;
  h.expected_duration = hertz_duration(m_eff, 0.5 * r, v0);
  const double dt = h.expected_duration / steps;
  const Model m = hertz_model(dt, eta);
  const double g0 = 5.5 * v0 * dt;
  std::vector<test::Disk> disks(2);
  disks[0] = {1.0 - r - 0.5 * g0, 0.5, r, 0.5 * v0, 0.0, 0.0};
  disks[1] = {1.0 + r + 0.5 * g0, 0.5, r, -0.5 * v0, 0.0, 0.0};
  System s = test::build(m, disks, test::make_walls(2.0, 0.0, 1.0), 0.0);
  const HertzMindlinLaw law = law_of(m, 0.0);
  const ContactBodies bodies{0.5 * r, m_eff, 0.0};
  auto vn = [&] { return s.grains.vx[1] - s.grains.vx[0]; };
  double f_prev = 0.0, xi_prev = 0.0;
  bool touched = false;
  for (int k = 1; k < 100 * steps; ++k) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    const double f = s.pairs.fn[0], xi = s.pairs.overlap[0];
    if (f > 0.0) touched = true;
    if (touched && f == 0.0) {
      double w = xi_prev / (xi_prev - xi);
      if (xi > 0.0) {
        const HertzContact c = hertz_contact(law, xi, bodies);
        const double f_unclamped = c.fn_elastic - c.gamma_n * vn();
        w = f_prev / (f_prev - f_unclamped);
      }
      h.duration = (k - 1) * dt + dt * w - g0 / v0;
      h.restitution = vn() / v0;
      return h;
    }
    f_prev = f;
    xi_prev = xi;
  }
  ADD_FAILURE() << "the collision did not end";
  return h;
}

TEST(HertzMindlin, DurationFactorIsTheIntegralOfTheUndampedCollision) {
  // 2 (5/4)^(2/5) Gamma(7/5) Gamma(1/2) / Gamma(9/10) = 2 x 1.093362 x 0.8872638 x 1.7724539
  // / 1.0686287 = 3.21807 (tables of Gamma); and 3.21807 (3/4)^(2/5) = 2.8683 (Johnson's 2.87).
  EXPECT_NEAR(hertz_duration_factor(), 3.21807, 1e-5);
  EXPECT_NEAR(hertz_duration_factor() * std::pow(0.75, 0.4), 2.8683, 1e-4);
}

TEST(HertzMindlin, CollisionLastsTheHertzDurationAndScalesAsVToTheMinusOneFifth) {
  // Undamped, dt = t_c / 200: e = 1 and the duration within 0.5% of the analytic one at 0.1, 1
  // and 10 m/s; the ratio of durations at v and 10 v is 10^(1/5) = 1.585 within 0.2%.
  double t_prev = 0.0;
  for (double v0 : {0.1, 1.0, 10.0}) {
    const Hit h = hertz_collision(test::kRav, v0, 0.0);
    std::printf("undamped Hertz, v0 = %g m/s: duration %.6e s (analytic %.6e, rel. err %.2e), e = %.6f\n",
                v0, h.duration, h.expected_duration, h.duration / h.expected_duration - 1.0, h.restitution);
    EXPECT_NEAR(h.duration, h.expected_duration, 5e-3 * h.expected_duration);
    EXPECT_NEAR(h.restitution, 1.0, 1e-3);
    if (t_prev > 0) {
      EXPECT_NEAR(t_prev / h.duration, std::pow(10.0, 0.2), 2e-3 * std::pow(10.0, 0.2));
    }
    t_prev = h.duration;
  }
}

TEST(HertzMindlin, DampingMapInvertsAndDiffersFromTheLinearClosedForm) {
  // The map of model.cpp inverts to 1e-9; eta = 0 is elastic; and for e = 0.7 the exact eta
  // differs from LIGGGHTS's closed form sqrt(5/6) ln(1/e) / sqrt(ln^2 e + pi^2) = 0.1030 (the
  // linear law's damping ratio times sqrt(5/6)), which gives a different restitution.
  EXPECT_NEAR(hertz_restitution_for_damping(0.0), 1.0, 1e-7);
  for (double e : {0.14, 0.3, 0.5, 0.7, 0.9})
    EXPECT_NEAR(hertz_restitution_for_damping(hertz_damping_for_restitution(e)), e, 1e-9);
  const double beta = -std::log(0.7) / std::hypot(std::numbers::pi, std::log(0.7));
  const double eta_liggghts = std::sqrt(5.0 / 6.0) * beta;
  const double eta = hertz_damping_for_restitution(0.7);
  std::printf("e = 0.7: eta exact = %.6f, LIGGGHTS closed form = %.6f, whose restitution is %.4f\n", eta,
              eta_liggghts, hertz_restitution_for_damping(eta_liggghts));
  EXPECT_NEAR(eta_liggghts, 0.10298, 1e-5);
  EXPECT_GT(std::fabs(hertz_restitution_for_damping(eta_liggghts) - 0.7), 0.005);
}

TEST(HertzMindlin, RestitutionIsTheTargetAtAnyImpactSpeed) {
  // The Tsuji dashpot makes e independent of v0 (the scaled collision has no parameter): the
  // engine's e within 1% of the target at 0.1 and 5 m/s, for e = 0.5, 0.7, 0.9 (dt = t_c/200).
  for (double e : {0.5, 0.7, 0.9}) {
    const double eta = hertz_damping_for_restitution(e);
    for (double v0 : {0.1, 5.0}) {
      const Hit h = hertz_collision(test::kRav, v0, eta);
      std::printf("Hertz e = %.1f, v0 = %g: measured e = %.5f (rel. err %.2e)\n", e, v0, h.restitution,
                  h.restitution / e - 1.0);
      EXPECT_NEAR(h.restitution, e, 0.01 * e);
    }
  }
}

TEST(HertzMindlin, DiskOnAWallHasTheSameRestitution) {
  // A disk falling on the bottom wall at 1 m/s (R* = r, m* = m): e = 0.7 within 1%.
  const double r = test::kRav, v0 = 1.0, mass = test::disk_mass(r);
  const double dt = hertz_duration(mass, r, v0) / 200.0;
  const Model m = hertz_model(dt, hertz_damping_for_restitution(0.7));
  const double g0 = 5.5 * v0 * dt;
  System s = test::build(m, {{0.5, r + g0, r, 0.0, -v0, 0.0}}, test::make_walls(1.0, 0.0, 1.0), 0.0);
  bool touched = false;
  for (int k = 0; k < 5000; ++k) {
    advance(s, s.walls.y_bottom, s.walls.y_top);
    if (s.wall.fn_bottom[0] > 0) touched = true;
    if (touched && s.wall.fn_bottom[0] == 0.0) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_NEAR(s.grains.vy[0] / v0, 0.7, 0.007);
}

TEST(HertzMindlin, TangentialStiffnessIsMindlinsAndCoulombCapsIt) {
  // At xi = 1e-4 m, R* = 0.01 m: a = 1e-3 m, k_t = 8 G* a = 9.1667e7 Pa. Small tangential
  // steps (vt dt = 1e-9 m each, no dashpot: vt dt with gamma_t = 0) give ft = -k_t s exactly
  // while |ft| < mu fn; beyond, |ft| = mu fn and the spring holds s = mu fn / k_t.
  HertzMindlinLaw law{kEStar, kGStar, 0.3, 0.0, 0.0, 0.0, 0.0};
  const double xi = 1e-4;
  const ContactBodies b{0.01, 1.0, xi};
  const double kt = 8 * kGStar * std::sqrt(0.01 * xi);
  const double fn = 4.0 / 3.0 * kEStar * std::sqrt(0.01) * std::pow(xi, 1.5);
  const double s_slip = law.mu * fn / kt;  // 6.26e-5 m
  double spring = 0.0;
  const double dt = 1e-6, vt = 1e-3;       // 1e-9 m per step
  for (int k = 1; k <= 100; ++k) {
    const ContactForce f = hertz_mindlin_step({xi, 0.0, vt}, law, b, dt, spring);
    EXPECT_FALSE(f.sliding);
    EXPECT_NEAR(f.ft, -kt * k * vt * dt, 1e-9 * kt * k * vt * dt);
  }
  EXPECT_NEAR(kt, 9.16667e7, 1e2);
  spring = 1.5 * s_slip;  // push it past the limit
  const ContactForce f = hertz_mindlin_step({xi, 0.0, vt}, law, b, dt, spring);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(f.ft, -law.mu * fn, 1e-12 * fn);
  EXPECT_NEAR(spring, s_slip, 1e-12 * s_slip);
}

TEST(HertzMindlin, SpringKeepsItsForceOnLoadingAndShrinksWithTheContactOnUnloading) {
  // A sticking contact at xi0 with spring s0 (no tangential motion, mu large). Loading to
  // 4 xi0 (a doubles): ft stays -k_t(a0) s0 (s halves). Unloading back to xi0: s is kept, so
  // ft = -k_t(a0) s0 / 2: the tangential force fell with a (mindlin_rescale/force).
  HertzMindlinLaw law{kEStar, kGStar, 10.0, 0.0, 0.0, 0.0, 0.0};
  const double xi0 = 1e-4, s0 = 1e-6, r = 0.01;
  const double kt0 = 8 * kGStar * std::sqrt(r * xi0);
  double spring = s0;
  const ContactForce up = hertz_mindlin_step({4 * xi0, 0.0, 0.0}, law, {r, 1.0, xi0}, 1e-6, spring);
  EXPECT_NEAR(up.ft, -kt0 * s0, 1e-12 * kt0 * s0);
  EXPECT_NEAR(spring, 0.5 * s0, 1e-15);
  const ContactForce down = hertz_mindlin_step({xi0, 0.0, 0.0}, law, {r, 1.0, 4 * xi0}, 1e-6, spring);
  EXPECT_NEAR(down.ft, -0.5 * kt0 * s0, 1e-12 * kt0 * s0);
  // Out of contact the history is erased.
  hertz_mindlin_step({-1e-6, 0.0, 0.0}, law, {r, 1.0, xi0}, 1e-6, spring);
  EXPECT_EQ(spring, 0.0);
}

// Triangular lattice at a Hertzian prestress, then a small affine uniaxial strain eps (as in
// test_lattice.cpp, whose derivation this extends). Equal disks of radius r on a lattice of
// spacing d = 2r - xi0, every bond at overlap xi0, normal force F0 = K xi0^(3/2),
// K = (4/3) E* sqrt(r/2). Under u = -eps y e_y a bond l = d n changes by dl = -eps d n_y e_y:
//   d xi = eps d n_y^2,  dn = -eps n_x n_y t,  tangential spring ds = dl . t = -eps d n_x n_y,
// so with the tangent stiffnesses at the prestress, S_n = dF/dxi = (3/2) K xi0^(1/2) = 2 E* a0 and
// k_t = 8 G* a0 (a0 = sqrt(xi0 r / 2)), the bond force changes by
//   df = eps d [S_n n_y^2 n + (k_t - F0/d) n_x n_y t].
// The Cauchy stress sigma = (1/A) sum f (x) l over a cell (three bonds, A_c = sqrt3/2 d^2)
// changes by (1/A)(sum df (x) l + f0 (x) dl) - sigma0 dA/A, dA/A = -eps, sigma0 = 3 F0 d/(2 A_c) I.
// With sum n_y^4 = 9/8, sum n_x^2 n_y^2 = 3/8, sum n_y^2 = 3/2 over the bonds at 0, 60, 120 deg:
//   d sigma_yy / d eps = (9 S_n + 3 k_t - 3 F0/d) / (4 sqrt3)
//   d sigma_xx / d eps = sqrt3 (S_n - k_t) / 4 + 15 F0 / (4 sqrt3 d)
// and sigma0_xx = sigma0_yy = sqrt3 F0 / d. The strip of R rows (test_lattice.cpp's
// normalisation: C cells) holds C R horizontal bonds, not C: R/(R-1) times a cell's
// share. They carry F0 d in sigma_xx (n_y = 0: nothing in sigma_yy, and the strain does not
// change them), so the strip's sigma0_xx = (F0 d / A_c)(R/(R-1) + 1/2) and d sigma_xx / d eps gains
// eps (F0 d / A_c) / (R-1) = 2 F0 / (sqrt3 d) from the shrinking area.
// (F0/d = 2 xi0 S_n / (3 d): 0.13% of S_n at xi0 = 0.002 d here). These are the linear lattice's
// moduli with k_n -> S_n(xi0): the Hertzian lattice is stiffer at higher prestress, as
// xi0^(1/2) ~ p^(1/3). Sticking: |ft| / fn ~ k_t eps d / F0 ~ 1e-3 << mu.
TEST(HertzMindlin, PrestressedTriangularLatticeHasTheTangentModuli) {
  constexpr int kCols = 10, kRows = 10;
  const double r = test::kRav, xi0 = 0.004 * r, d = 2 * r - xi0, h = std::sqrt(3.0) / 2 * d;
  const double sq3 = std::sqrt(3.0);
  std::vector<test::Disk> disks;
  for (int k = 0; k < kRows; ++k)
    for (int c = 0; c < kCols; ++c) disks.push_back({(c + 0.25 + 0.5 * (k % 2)) * d, 2 * d + k * h, r});
  const double top = 2 * d + (kRows - 1) * h + 2 * d;
  System s = test::build(hertz_model(1e-7), disks, test::make_walls(kCols * d, 0.0, top), 0.3);
  const Column<double> y0 = s.grains.y;
  const double yc = 0.5 * top;
  auto strain_to = [&](double e_from, double e_to, int steps) {
    for (int q = 1; q <= steps; ++q) {
      const double ek = e_from + (e_to - e_from) * q / steps, de = (e_to - e_from) / steps;
      for (std::size_t k = 0; k < s.grains.size(); ++k) {
        s.grains.y[k] = yc + (y0[k] - yc) * (1.0 - ek);
        s.grains.vy[k] = -(y0[k] - yc) * de / s.model.dt;
      }
      if (needs_rebuild(s)) build_neighbors(s);
      compute_forces(s);
    }
  };
  // The lattice stress: contact_stress over the box, renormalised to the rows' span (test_lattice.cpp).
  auto stress = [&] {
    const Stress st = contact_stress(s);
    const double f = s.walls.gap() / (s.grains.y.back() - s.grains.y.front());
    return Stress{st.xx * f, st.yy * f, st.xy * f, st.yx * f};
  };
  const double eps1 = 1e-6, eps2 = 3e-6;
  strain_to(0.0, eps1, 10);
  const Stress s1 = stress();
  strain_to(eps1, eps2, 10);
  const Stress s2 = stress();
  const double a0 = std::sqrt(0.5 * r * xi0);
  const double sn = 2 * kEStar * a0, kt = 8 * kGStar * a0;
  const double f0 = 4.0 / 3.0 * kEStar * std::sqrt(0.5 * r) * std::pow(xi0, 1.5);
  const double cyy = (9 * sn + 3 * kt - 3 * f0 / d) / (4 * sq3);
  const double cxy = sq3 * (sn - kt) / 4 + 15 * f0 / (4 * sq3 * d) + 2 * f0 / (sq3 * d * (kRows - 1));
  const double myy = (s2.yy - s1.yy) / (eps2 - eps1), mxy = (s2.xx - s1.xx) / (eps2 - eps1);
  std::printf("Hertz lattice at xi0 = %.3g m: d sigma_yy/d eps = %.6e (analytic %.6e, rel. err %.2e), "
              "d sigma_xx/d eps = %.6e (analytic %.6e, rel. err %.2e)\n",
              xi0, myy, cyy, myy / cyy - 1, mxy, cxy, mxy / cxy - 1);
  EXPECT_NEAR(myy, cyy, 5e-3 * cyy);
  EXPECT_NEAR(mxy, cxy, 5e-3 * cxy);
  // The prestress itself (to the O(eps1 / xi0) of the first strain step).
  const double ac = sq3 / 2 * d * d;
  EXPECT_NEAR(s1.yy, sq3 * f0 / d, 2e-3 * sq3 * f0 / d);
  const double sxx0 = f0 * d / ac * (kRows / (kRows - 1.0) + 0.5);
  EXPECT_NEAR(s1.xx, sxx0, 2e-3 * sxx0);
}

TEST(HertzMindlinConfig, MatchOverlapGivesTheLinearStiffnessAtTheReferenceOverlap) {
  // match_overlap = 0.01: two grains of radius Rav at xi = 0.01 Rav have a = Rav sqrt(0.005),
  // and S_n = 2 E* a = k_n: E* = 191.3e9 / (2 x 0.02 x 0.0707107) = 6.7635e13 Pa. (A thousand
  // times quartz's E*: a 1 m-thick line contact is that much stiffer than a sphere's point
  // contact of a = 1.4 mm; docs/CONTACT_LAWS.md.)
  Config c;
  c.contact.law = "hertz_mindlin";
  EXPECT_NEAR(effective_young_modulus(c), kEStar, 1e-6 * kEStar);  // from young_modulus
  c.contact.match_overlap = 0.01;
  const double es = effective_young_modulus(c);
  EXPECT_NEAR(es, 6.7635e13, 1e9);
  EXPECT_NEAR(2 * es * std::sqrt(0.5 * c.packing.mean_radius * 0.01 * c.packing.mean_radius),
              c.contact.normal_stiffness, 1e-6 * c.contact.normal_stiffness);
  EXPECT_NEAR(young_modulus_of(c), 2 * (1 - kNu * kNu) * es, 1.0);
}

TEST(HertzMindlinConfig, TimeStepComesFromTheStiffnessAtTheLargestAcceptedOverlap) {
  // t_c = pi sqrt(m_eff / S_n) with S_n at xi = safety.max_overlap x r_min between two of the
  // smallest grains (R* = r_min / 2): S_n = 2 E* r_min sqrt(max_overlap / 2).
  Config c;
  c.contact.law = "hertz_mindlin";
  const double r = c.packing.mean_radius * (1 - c.packing.polydispersity);
  const double m_eff = 0.5 * c.packing.density * std::numbers::pi * r * r;
  const double sn = 2 * kEStar * r * std::sqrt(0.5 * c.safety.max_overlap);
  EXPECT_NEAR(contact_time_min(c), std::numbers::pi * std::sqrt(m_eff / sn), 1e-9 * contact_time_min(c));
  // A quarter of the accepted overlap: the stiffness halves, t_c grows by 2^(1/2).
  Config q = c;
  q.safety.max_overlap = 0.25 * c.safety.max_overlap;
  EXPECT_NEAR(contact_time_min(q) / contact_time_min(c), std::sqrt(2.0), 1e-12);
  // And the engine's dt is step_fraction of it.
  const Model m = make_model(c, r);
  EXPECT_NEAR(m.dt, c.time.step_fraction * contact_time_min(c), 1e-12 * m.dt);
  EXPECT_EQ(m.law, ContactLawKind::HertzMindlin);
  EXPECT_NEAR(m.hertz_eta, hertz_damping_for_restitution(c.damping.restitution), 1e-15);
}

TEST(HertzMindlinConfig, OdeIntegratorsRefuseTheHertzLaw) {
  // The SUNDIALS integrators have the linear law's rate form only: refused with a message that
  // names both keys. (Checked before the SUNDIALS availability matters: either refusal is an error.)
  try {
    parse_config("[contact]\nlaw = \"hertz_mindlin\"\n[integrator]\nmethod = \"arkode\"\n", "run.toml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.toml"), std::string::npos) << what;
    EXPECT_TRUE(what.find("contact.law") != std::string::npos || what.find("SUNDIALS") != std::string::npos) << what;
  }
  EXPECT_NO_THROW(parse_config("[contact]\nlaw = \"hertz_mindlin\"\nmatch_overlap = 0.02\n", "run.toml"));
  EXPECT_THROW(parse_config("[contact]\nlaw = \"hertz\"\n", "run.toml"), ConfigError);
}

}  // namespace
}  // namespace gs
