// A perfect triangular lattice of equal disks under a small affine uniaxial compression
// (eps_yy = eps, eps_xx = 0 as the box is periodic in x): the contact stress against the
// analytic elastic response of the lattice, with and without tangential springs, sticking
// and sliding; and the affine state of the bulk is in force and torque balance.
//
// Derivation. Bond length d = 2r (just touching at eps = 0), unit normal n = (cos th, sin th)
// for the bonds at th = 0, 60, 120 degrees (each grain owns three bonds), cell area per grain
// A_c = (sqrt 3 / 2) d^2. The affine displacement u = -eps y e_y (compression positive) moves
// i relative to j by delta = -eps d n_y e_y (no rotation: see the torque balance below), so
//   overlap   xi = -delta . n = eps d n_y^2,            fn = kn eps d n_y^2,
//   spring    s  = delta . t = -eps d n_x n_y (t_y = n_x), ft = -kt s = kt eps d n_x n_y,
// and the force on i is f = fn n + ft t, t = (-n_y, n_x), with l = d n:
//   f_y l_y = d (fn n_y^2 + ft n_x n_y) = eps d^2 (kn n_y^4 + kt n_x^2 n_y^2),
//   f_x l_x = d (fn n_x^2 - ft n_x n_y) = eps d^2 (kn - kt) n_x^2 n_y^2.
// Over th = 0, 60, 120: sum n_y^4 = 0 + 9/16 + 9/16 = 9/8, sum n_x^2 n_y^2 = 0 + 3/16 + 3/16 = 3/8.
// Dividing by A_c:
//   sigma_yy = eps (9 kn + 3 kt) / (4 sqrt 3),   sigma_xx = eps sqrt 3 (kn - kt) / 4
// (kt = 0: C22 = 3 sqrt 3 / 4 kn, C12 = sqrt 3 / 4 kn, the central-force values).
// Sticking needs |ft| / fn = (kt / kn) cot th = kt / (sqrt 3 kn) = 0.553 (Table I) <= mu. For
// mu below that the 60 and 120 degree bonds slide from the start with ft = +-mu fn, and
//   sigma_yy = eps kn 3 (sqrt 3 + mu) / 4,   sigma_xx = eps kn (sqrt 3 - 3 mu) / 4
// (equal to the sticking values at mu = kt / (sqrt 3 kn)).
// Balance: each interior grain sees every bond twice, at n and -n; fn, ft depend on n only
// through n_y^2 and n_x n_y (even in n), so opposite bonds push oppositely and the forces
// cancel. The torque -r sum ft = -2 r kt eps d (n_x n_y at 60 + at 120) = 0: the mirror x -> -x
// of the deformed lattice maps the 60 degree bond onto the 120 one and flips ft. So the affine
// state is an equilibrium of the bulk, without rotations, at any strain.
//
// Normalisation. The lattice is a strip of R rows of C grains, periodic in x (W = C d), with the
// walls out of reach, so only grain pairs carry force. Every bond has its affine force exactly;
// the strip holds C R horizontal bonds (no force: n_y = 0, and their length stays d) and C
// bonds at each of 60 and 120 degrees, i.e. C complete cells of area W (y_last - y_first)
// in total (C cells of width d per row gap, rows h = sqrt 3 d / 2 apart). contact_stress
// divides sum f (x) l by A = W (y_top - y_bottom), so the lattice stress is
//   sigma_lattice = contact_stress * (y_top - y_bottom) / (y_last - y_first),
// with the current (deformed) positions: the Cauchy stress; the reference span differs by O(eps).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "tests/physics_fixtures.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"

namespace gs {
namespace {

using test::kKn;
using test::kKt;

constexpr int kCols = 10, kRows = 10;
constexpr double kR = test::kRav, kD = 2 * kR, kH = 0.8660254037844386 * kD;  // row spacing sqrt3/2 d
const double kSqrt3 = std::sqrt(3.0);

struct Lattice {
  System s;
  Column<double> y0;  // reference heights [m]
  double yc = 0;       // centre of the affine map [m]
  double eps = 0;      // strain imposed so far
};

// R x C triangular lattice, row k at y = 2d + k h, odd rows shifted by d/2; walls 2d beyond the
// outer rows (out of reach). No damping, no background drag.
Lattice make_lattice(double kt, double mu) {
  Model m = test::table_one_model(1e-7);
  m.kt = kt;
  std::vector<test::Disk> disks;
  for (int k = 0; k < kRows; ++k)
    for (int c = 0; c < kCols; ++c)
      disks.push_back({(c + 0.25 + 0.5 * (k % 2)) * kD, 2 * kD + k * kH, kR});
  const double top = 2 * kD + (kRows - 1) * kH + 2 * kD;
  Lattice l{test::build(m, disks, test::make_walls(kCols * kD, 0.0, top), mu), {}, 0.5 * top, 0.0};
  l.y0 = l.s.grains.y;
  return l;
}

// Impose the affine compression up to strain eps in `steps` kinematic steps: each step sets
// y = yc + (y0 - yc)(1 - eps_k) and the velocity that moved it there, then evaluates the forces
// (so each spring accumulates its relative tangential displacement vt dt, as in a run).
void strain_to(Lattice& l, double eps, int steps) {
  System& s = l.s;
  const double dt = s.model.dt, e0 = l.eps;
  for (int q = 1; q <= steps; ++q) {
    const double ek = e0 + (eps - e0) * q / steps, de = (eps - e0) / steps;
    for (std::size_t k = 0; k < s.grains.size(); ++k) {
      s.grains.y[k] = l.yc + (l.y0[k] - l.yc) * (1.0 - ek);
      s.grains.vy[k] = -(l.y0[k] - l.yc) * de / dt;
    }
    if (needs_rebuild(s)) build_neighbors(s);
    compute_forces(s);
  }
  for (double& v : s.grains.vy) v = 0.0;
  l.eps = eps;
}

// The lattice stress (normalisation above).
Stress lattice_stress(const System& s) {
  const Stress st = contact_stress(s);
  const double span = s.grains.y.back() - s.grains.y.front();  // last row minus first row
  const double f = s.walls.gap() / span;
  return {st.xx * f, st.yy * f, st.xy * f, st.yx * f};
}

void expect_stress(const Lattice& l, double syy, double sxx, const char* what) {
  const Stress st = lattice_stress(l.s);
  std::printf("%s: sigma_yy = %.6e (analytic %.6e, rel. err %.2e), sigma_xx = %.6e (analytic %.6e, rel. err %.2e)\n",
              what, st.yy, syy, st.yy / syy - 1, st.xx, sxx, st.xx / sxx - 1);
  EXPECT_NEAR(st.yy, syy, 5e-3 * std::fabs(syy)) << what;
  EXPECT_NEAR(st.xx, sxx, 5e-3 * std::fabs(sxx)) << what;
  EXPECT_NEAR(st.xy, 0.0, 1e-9 * std::fabs(syy)) << what;  // mirror symmetry
}

constexpr double kEps1 = 5e-5, kEps2 = 1e-4;

TEST(Lattice, CentralForceLatticeHasTheAnalyticModuli) {
  // kt = 0: Delta sigma_yy = 3 sqrt3/4 kn Delta eps, Delta sigma_xx = sqrt3/4 kn Delta eps, within
  // 0.5% (the finite-strain correction is O(eps) ~ 1e-4), from eps1 = 5e-5 to eps2 = 1e-4.
  Lattice l = make_lattice(0.0, 1.0);
  strain_to(l, kEps1, 10);
  const Stress s1 = lattice_stress(l.s);
  strain_to(l, kEps2, 10);
  const double de = kEps2 - kEps1;
  const Stress s2 = lattice_stress(l.s);
  std::printf("kt = 0 increments: d sigma_yy / d eps = %.6e (analytic %.6e), d sigma_xx / d eps = %.6e (analytic %.6e)\n",
              (s2.yy - s1.yy) / de, 3 * kSqrt3 / 4 * kKn, (s2.xx - s1.xx) / de, kSqrt3 / 4 * kKn);
  EXPECT_NEAR((s2.yy - s1.yy) / de, 3 * kSqrt3 / 4 * kKn, 5e-3 * 3 * kSqrt3 / 4 * kKn);
  EXPECT_NEAR((s2.xx - s1.xx) / de, kSqrt3 / 4 * kKn, 5e-3 * kSqrt3 / 4 * kKn);
  expect_stress(l, kEps2 * 9 * kKn / (4 * kSqrt3), kEps2 * kSqrt3 * kKn / 4, "kt = 0");
}

TEST(Lattice, TangentialSpringsStiffenTheLatticeAsDerived) {
  // kt = Table I, mu = 1 > 0.553 (sticking): Delta sigma_yy = eps (9 kn + 3 kt) / (4 sqrt 3),
  // Delta sigma_xx = eps sqrt3 (kn - kt) / 4 (only 4% of the kt = 0 value: kt ~ kn), within 0.5%.
  Lattice l = make_lattice(kKt, 1.0);
  strain_to(l, kEps1, 10);
  const Stress s1 = lattice_stress(l.s);
  strain_to(l, kEps2, 10);
  const double de = kEps2 - kEps1;
  const Stress s2 = lattice_stress(l.s);
  const double cyy = (9 * kKn + 3 * kKt) / (4 * kSqrt3), cxy = kSqrt3 * (kKn - kKt) / 4;
  std::printf("kt = Table I increments: d sigma_yy / d eps = %.6e (analytic %.6e), d sigma_xx / d eps = %.6e (analytic %.6e)\n",
              (s2.yy - s1.yy) / de, cyy, (s2.xx - s1.xx) / de, cxy);
  EXPECT_NEAR((s2.yy - s1.yy) / de, cyy, 5e-3 * cyy);
  EXPECT_NEAR((s2.xx - s1.xx) / de, cxy, 5e-3 * cxy);
  expect_stress(l, kEps2 * cyy, kEps2 * cxy, "kt = Table I, sticking");
}

TEST(Lattice, SlidingBondsSetTheStiffnessByFriction) {
  // kt = Table I, mu = 0.5 < 0.553: the inclined bonds slide, |ft| = mu fn on each, and
  // sigma_yy = eps kn 3 (sqrt3 + mu) / 4, sigma_xx = eps kn (sqrt3 - 3 mu) / 4, within 0.5%.
  const double mu = 0.5;
  Lattice l = make_lattice(kKt, mu);
  strain_to(l, kEps2, 20);
  int sliding = 0;
  for (std::size_t p = 0; p < l.s.pairs.size(); ++p)
    if (l.s.pairs.fn[p] > 1e-6 * kKn * kEps2 * kD) {
      EXPECT_NEAR(std::fabs(l.s.pairs.ft[p]), mu * l.s.pairs.fn[p], 1e-12 * l.s.pairs.fn[p]);
      ++sliding;
    }
  EXPECT_EQ(sliding, 2 * kCols * (kRows - 1));
  expect_stress(l, kEps2 * kKn * 3 * (kSqrt3 + mu) / 4, kEps2 * kKn * (kSqrt3 - 3 * mu) / 4, "mu = 0.5, sliding");
}

TEST(Lattice, AffineStateOfTheBulkIsInForceAndTorqueBalance) {
  // Interior rows (1 .. R-2): net force below 1e-9 of a bond force and net torque below 1e-9 of
  // r times a bond force (rounding only), in all three regimes above. The outer rows are not
  // in balance (their missing neighbours would be a wall), which shows the check can fail.
  for (const auto& [kt, mu] : {std::pair{0.0, 1.0}, std::pair{kKt, 1.0}, std::pair{kKt, 0.5}}) {
    Lattice l = make_lattice(kt, mu);
    strain_to(l, kEps2, 20);
    const Grains& g = l.s.grains;
    const double f_bond = kKn * kEps2 * kD * 0.75;  // fn of an inclined bond
    double worst_f = 0, worst_t = 0, edge_f = 0;
    for (int k = 0; k < kRows; ++k)
      for (int c = 0; c < kCols; ++c) {
        const std::size_t q = static_cast<std::size_t>(k * kCols + c);
        const double f = std::hypot(g.fx[q], g.fy[q]);
        if (k == 0 || k == kRows - 1) {
          edge_f = std::fmax(edge_f, f);
          continue;
        }
        worst_f = std::fmax(worst_f, f);
        worst_t = std::fmax(worst_t, std::fabs(g.torque[q]));
      }
    std::printf("kt = %.3g, mu = %.2g: interior |F| / f_bond = %.2e, |torque| / (r f_bond) = %.2e, edge |F| / f_bond = %.2f\n",
                kt, mu, worst_f / f_bond, worst_t / (kR * f_bond), edge_f / f_bond);
    EXPECT_LT(worst_f, 1e-9 * f_bond);
    EXPECT_LT(worst_t, 1e-9 * kR * f_bond);
    EXPECT_GT(edge_f, 0.5 * f_bond);
  }
}

}  // namespace
}  // namespace gs
