// Rows are storage, ids are grains: permuting the rows of a packing (ids kept) changes the
// order of the pair list and of each grain's sum over its contacts, and nothing physical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <utility>
#include <vector>

#include "tests/physics_fixtures.hpp"
#include "sim/verlet.hpp"

namespace gs {
namespace {

// A jammed-ish frictional packing in motion: 64 disks (delta = 0.3), mu = 0.3, e = 0.7,
// background drag 2e4 1/s, first compressed from a loose placement to 22% porosity (walls at
// 20 m/s each). Its state (positions, velocities, spins; no history) is the start of both runs.
struct Start {
  Model model;
  std::vector<test::Disk> disks;
  Walls walls;
};

Start prepared_packing() {
  const double delta = 0.3, r_min = test::kRav * (1 - delta);
  Model m = test::table_one_model(test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0);
  m.zeta = damping_ratio_for_restitution(0.7);
  m.tfrac = 1.0;
  m.background = 2e4;
  const test::LoosePacking p = test::loose_packing(8, 8, 2.8 * test::kRav, delta, 99);
  System s = test::build(m, p.disks, p.walls, 0.3);
  test::compress_to_porosity(s, 0.22, 20.0, 200000);
  Start st{m, {}, s.walls};
  const Grains& g = s.grains;
  for (std::size_t k = 0; k < g.size(); ++k)
    st.disks.push_back({g.x[k], g.y[k], g.radius[k], g.vx[k], g.vy[k], g.omega[k], g.id[k]});
  return st;
}


// N steps with both walls moving in at 1 m/s: grains rearrange, contacts form and break, the
// neighbour list is rebuilt.
constexpr int kSteps = 4000;
System run(const Start& st, const std::vector<test::Disk>& disks) {
  System s = test::build(st.model, disks, st.walls, 0.3);
  const double dy = 1.0 * st.model.dt;
  for (int k = 0; k < kSteps; ++k) advance(s, s.walls.y_bottom + dy, s.walls.y_top - dy);
  return s;
}

TEST(Relabel, PermutingGrainRowsChangesNothingPhysical) {
  // Each pair force is computed from the same operands whichever grain is i (n, t and vt all
  // flip together, so fn and ft are bit-identical), so only the order of each grain's sum over
  // its contacts differs: rounding, 1e-16 relative per step. Over 4000 steps of a dense
  // frictional packing that stays far below 1e-9 of the displacement scale (the largest
  // displacement of the run) for positions, of the largest speed for velocities and spins, and
  // 1e-9 relative for the stress, kinetic energy and coordination.
  const Start st = prepared_packing();
  std::vector<test::Disk> shuffled = st.disks;
  Rng rng(4242);
  for (std::size_t k = shuffled.size() - 1; k > 0; --k)  // Fisher-Yates
    std::swap(shuffled[k], shuffled[static_cast<std::size_t>(rng.uniform() * (k + 1))]);
  ASSERT_NE(shuffled.front().id, st.disks.front().id);

  const System a = run(st, st.disks), b = run(st, shuffled);
  const Grains &ga = a.grains, &gb = b.grains;
  const double W = a.walls.width;
  auto min_image = [W](double dx) { return dx - W * std::round(dx / W); };
  double disp = 0, vmax = 0, wmax = 0;
  for (std::size_t k = 0; k < ga.size(); ++k) {
    disp = std::fmax(disp, std::hypot(min_image(ga.x[k] - st.disks[k].x), ga.y[k] - st.disks[k].y));
    vmax = std::fmax(vmax, std::hypot(ga.vx[k], ga.vy[k]));
    wmax = std::fmax(wmax, std::fabs(ga.omega[k]) * ga.radius[k]);
  }
  double dx = 0, dv = 0, dw = 0;
  for (std::size_t k = 0; k < ga.size(); ++k) {
    const std::size_t q = test::row_of(b, ga.id[k]);
    ASSERT_LT(q, gb.size());
    dx = std::fmax(dx, std::hypot(min_image(ga.x[k] - gb.x[q]), ga.y[k] - gb.y[q]));
    dv = std::fmax(dv, std::hypot(ga.vx[k] - gb.vx[q], ga.vy[k] - gb.vy[q]));
    dw = std::fmax(dw, std::fabs(ga.omega[k] - gb.omega[q]) * ga.radius[k]);
  }
  const Stress sa = contact_stress(a), sb = contact_stress(b);
  std::printf("displacement scale %.3e m, max speed %.3e m/s, %lld contacts, %lld rebuilds; "
              "|dx|/scale = %.2e, |dv|/vmax = %.2e, |r dw|/wmax = %.2e, d sigma_yy / sigma_yy = %.2e\n",
              disp, vmax, static_cast<long long>(contacts_in_force(a)), static_cast<long long>(a.rebuilds),
              dx / disp, dv / vmax, dw / wmax, sa.yy / sb.yy - 1);
  EXPECT_GT(contacts_in_force(a), 64);  // a packing, not a gas
  EXPECT_GT(a.rebuilds, 1);
  EXPECT_LT(dx, 1e-9 * disp);
  EXPECT_LT(dv, 1e-9 * vmax);
  EXPECT_LT(dw, 1e-9 * wmax);
  for (auto [x, y] : {std::pair{sa.xx, sb.xx}, std::pair{sa.yy, sb.yy}, std::pair{sa.xy, sb.xy},
                      std::pair{sa.yx, sb.yx}})
    EXPECT_NEAR(x, y, 1e-9 * std::fabs(sa.yy));
  EXPECT_EQ(contacts_in_force(a), contacts_in_force(b));
  EXPECT_DOUBLE_EQ(coordination(a), coordination(b));
  EXPECT_NEAR(kinetic_energy(a), kinetic_energy(b), 1e-9 * kinetic_energy(a));
  const WallLoad la = wall_load(a), lb = wall_load(b);
  EXPECT_NEAR(la.bottom, lb.bottom, 1e-9 * la.bottom);
  EXPECT_NEAR(la.top, lb.top, 1e-9 * la.top);
}

}  // namespace
}  // namespace gs
