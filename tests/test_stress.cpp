// The contact stress sigma = (1/A) sum_c f_c (x) l_c (Sec. II, wall contacts included) of a
// static packing: sigma_yy equals the load the walls carry per width, and the two walls
// carry the same load (nothing is accelerating).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "tests/physics_fixtures.hpp"

namespace gs {
namespace {

// 100 disks (delta = 0.3) loosely placed in a 10 x 10 box of cells of 2.8 Rav, mu = 0.3,
// e = 0.7 (gamma_t = gamma_n), background drag 2e4 1/s (about omega0/20 of the smallest pair;
// it damps every mode at the same rate, so the packing settles in ~10^4 steps). Both walls
// move in at 10 m/s until the porosity is 20%, then stop; the packing relaxes until its
// kinetic energy is below 1e-14 of the elastic energy. (Ten layers between walls jam at
// ~25% porosity; at 20% sigma_yy ~ 3.6 GPa and overlaps reach ~14% of r, the "granular solid"
// regime of Sec. II where interpenetrations exceed 1%.)
System make_static_packing() {
  const double delta = 0.3, r_min = test::kRav * (1 - delta);
  const double dt = test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0;
  Model m = test::table_one_model(dt);
  m.zeta = damping_ratio_for_restitution(0.7);
  m.tfrac = 1.0;
  m.background = 2e4;
  const test::LoosePacking p = test::loose_packing(10, 10, 2.8 * test::kRav, delta, 2024);
  System s = test::build(m, p.disks, p.walls, 0.3);
  const std::int64_t in = test::compress_to_porosity(s, 0.20, 10.0, 200000);
  const std::int64_t rest = test::relax_until_static(s, 1e-14, 200000);
  std::printf("compression %lld steps, relaxation %lld steps, porosity %.4f, Z = %.3f, "
              "KE/E_el = %.2e, max overlap/r = %.2e\n",
              static_cast<long long>(in), static_cast<long long>(rest), porosity(s), coordination(s),
              kinetic_energy(s) / test::elastic_energy(s), max_relative_overlap(s));
  return s;
}

// Built once, shared by the tests (~1.4 s).
const System& static_packing() {
  static const System s = make_static_packing();
  return s;
}

TEST(Stress, StaticPackingStressEqualsWallLoadPerWidth) {
  // Static: sum_i y_i F_i = 0 over grains, so sum over pairs f_y (y_i - y_j) = - sum over wall
  // contacts f_y y_i; adding the wall contacts' f_y (y_i - y_wall) leaves
  //   A sigma_yy = F_top y_top - F_bottom y_bottom = F (y_top - y_bottom)  with F_top = F_bottom = F,
  // hence sigma_yy = F / W = (bottom + top) / (2 W) within 0.1%, and bottom = top within 0.1%.
  const auto t0 = std::chrono::steady_clock::now();
  const System& s = static_packing();
  const Stress st = contact_stress(s);
  const WallLoad l = wall_load(s);
  const double p_wall = 0.5 * (l.bottom + l.top) / s.walls.width;
  std::printf("sigma_yy = %.6e Pa, wall load/W = %.6e Pa (rel. diff %.2e), bottom/top - 1 = %.2e, "
              "sigma_xx = %.4e, sigma_xy = %.3e, sigma_yx = %.3e (%.2f s)\n",
              st.yy, p_wall, st.yy / p_wall - 1.0, l.bottom / l.top - 1.0, st.xx, st.xy, st.yx,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_GT(coordination(s), 3.0);  // jammed, not a gas
  EXPECT_LT(kinetic_energy(s), 1e-14 * test::elastic_energy(s));
  EXPECT_NEAR(st.yy, p_wall, 1e-3 * p_wall);
  EXPECT_NEAR(l.bottom, l.top, 1e-3 * l.top);
  // A compressed granular packing pushes sideways as well: 0 < sigma_xx < sigma_yy.
  EXPECT_GT(st.xx, 0.0);
  EXPECT_LT(st.xx, st.yy);
}

TEST(Stress, StaticShearStressEqualsWallTractionAndItsAsymmetryIsTheOverlapMoment) {
  // x-equilibrium: sum_i y_i F_x,i = 0 gives, as for sigma_yy, A sigma_xy = -(Fx_b y_b + Fx_t y_t)
  // with the x forces of the walls on the grains Fx_b = -sum ft_bottom (t = (-1, 0)),
  // Fx_t = +sum ft_top (t = (1, 0)) and Fx_b + Fx_t = 0, so
  //   sigma_xy = -sum ft_top / W = -sum ft_bottom / W   (wall_load's top_shear, bottom_shear).
  // Antisymmetric part: a pair contact gives f_x l_y - f_y l_x = -d ft with d = r_i + r_j - xi,
  // while its torques on i and j are -(r_i + r_j) ft; a wall contact gives -(r - xi) ft against
  // a torque -r ft. Summing, A (sigma_xy - sigma_yx) = sum_k torque_k + sum_c xi_c ft_c, and at
  // rest the torques vanish: the contact stress is not symmetric when grains overlap, by
  // sum_c xi_c ft_c / A (each to 0.1%).
  const System& s = static_packing();
  const Stress st = contact_stress(s);
  const WallLoad l = wall_load(s);
  const double W = s.walls.width, A = W * s.walls.gap();
  double moment = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p)
    if (s.pairs.overlap[p] > 0) moment += s.pairs.overlap[p] * s.pairs.ft[p];
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    if (s.wall.overlap_bottom[k] > 0) moment += s.wall.overlap_bottom[k] * s.wall.ft_bottom[k];
    if (s.wall.overlap_top[k] > 0) moment += s.wall.overlap_top[k] * s.wall.ft_top[k];
  }
  std::printf("sigma_xy = %.6e, -top_shear/W = %.6e, -bottom_shear/W = %.6e; "
              "sigma_xy - sigma_yx = %.6e, sum xi ft / A = %.6e Pa\n",
              st.xy, -l.top_shear / W, -l.bottom_shear / W, st.xy - st.yx, moment / A);
  ASSERT_GT(std::fabs(st.xy), 1e-3 * st.yy);  // this packing does hold a shear stress
  EXPECT_NEAR(st.xy, -l.top_shear / W, 1e-3 * std::fabs(st.xy));
  EXPECT_NEAR(st.xy, -l.bottom_shear / W, 1e-3 * std::fabs(st.xy));
  EXPECT_NEAR(st.xy - st.yx, moment / A, 1e-3 * std::fabs(moment / A));
}

}  // namespace
}  // namespace gs
