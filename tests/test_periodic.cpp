// The box is periodic in x: a contact that straddles x = W = 0 is the same contact. Its pair
// stays listed, its tangential spring carries on through the wrap and the neighbour rebuilds,
// and its forces are those of the same pair in the middle of the box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/physics_fixtures.hpp"
#include "sim/verlet.hpp"

namespace gs {
namespace {

using test::kRav;

// One sample per step of a frictional, damped oblique collision of two equal disks.
struct Sample {
  bool listed = false;     // the pair (0, 1) is in the Verlet list
  double overlap = 0, fn = 0, ft = 0, spring = 0;
  double xa = 0, xb = 0;   // [m], wrapped into [0, W)
};

constexpr double kW = 20 * kRav, kH = 20 * kRav;  // 0.4 m x 0.4 m
constexpr int kSteps = 80;

// Disk a (row 0, i) at the upper right of disk b (row 1, j), bond n = (cos 30, sin 30) from b to
// a, first touch after ~2 steps. Relative velocity v_a - v_b = -1 m/s n + 0.5 m/s t (approach
// and sliding along t), no spin; mu = 0.3, e = 0.7, gamma_t = gamma_n / 2. Both drift at V
// along x: the contact lasts t_d ~ 8.6e-6 s, and V = 4 r / t_d carries the midpoint from
// x_mid - 2 r to x_mid + 2 r meanwhile, so with x_mid = W the pair straddles the boundary for
// ~40% of the contact. (The law has no speed scale: V only sets how far the pair travels.)
std::vector<Sample> run(double x_mid) {
  const double r = kRav, m = test::disk_mass(r);
  const double dt = test::undamped_duration(test::kKn, 0.5 * m) / 50.0;
  Model md = test::table_one_model(dt);
  md.zeta = damping_ratio_for_restitution(0.7);
  md.tfrac = 0.5;
  const double t_d = contact_duration(md.zeta, std::sqrt(test::kKn / (0.5 * m)));
  const double V = 4 * r / t_d;
  const double th = std::numbers::pi / 6, nx = std::cos(th), ny = std::sin(th), tx = -ny, ty = nx;
  const double d = 2 * r + 2.0 * dt;  // gap of 2 dt at 1 m/s approach
  const double rvx = -1.0 * nx + 0.5 * tx, rvy = -1.0 * ny + 0.5 * ty;
  const double xm = x_mid - 2 * r, ym = 0.5 * kH;
  auto wrap = [](double x) { return x < 0 ? x + kW : (x >= kW ? x - kW : x); };
  std::vector<test::Disk> disks(2);
  disks[0] = {wrap(xm + 0.5 * d * nx), ym + 0.5 * d * ny, r, V + 0.5 * rvx, 0.5 * rvy, 0.0};
  disks[1] = {wrap(xm - 0.5 * d * nx), ym - 0.5 * d * ny, r, V - 0.5 * rvx, -0.5 * rvy, 0.0};
  System s = test::build(md, disks, test::make_walls(kW, 0.0, kH), 0.3);
  std::vector<Sample> out;
  for (int k = 0; k < kSteps; ++k) {
    advance(s, 0.0, kH);
    Sample q;
    q.xa = s.grains.x[0];
    q.xb = s.grains.x[1];
    for (std::size_t p = 0; p < s.pairs.size(); ++p) {
      if (s.pairs.i[p] != 0 || s.pairs.j[p] != 1) continue;
      q.listed = true;
      q.overlap = s.pairs.overlap[p];
      q.fn = s.pairs.fn[p];
      q.ft = s.pairs.ft[p];
      q.spring = s.pairs.spring[p];
    }
    out.push_back(q);
  }
  std::printf("x_mid = %.2f m: %lld neighbour rebuilds in %d steps\n", x_mid,
              static_cast<long long>(s.rebuilds), kSteps);
  return out;
}

TEST(Periodic, ContactAcrossTheBoundaryKeepsItsHistory) {
  // Across x = W = 0: while the pair overlaps it stays listed, with a nonzero spring at every
  // step with fn > 0 (no reset), including the steps where a has wrapped to x ~ 0 and b not
  // yet. (The collision slides, sticks while the spring unloads and reverses, then slides
  // back. Its last ~4 steps overlap with fn = 0: the dashpot would pull, so the clamped law
  // gives no force, and with it the Coulomb limit mu fn = 0 empties the spring.)
  const std::vector<Sample> a = run(kW);
  int in_contact = 0, straddling = 0;
  bool began = false, ended = false;
  for (const Sample& q : a) {
    if (q.overlap > 0) {
      ASSERT_FALSE(ended) << "the contact broke and formed again";
      began = true;
      ++in_contact;
      EXPECT_TRUE(q.listed);
      if (q.fn > 0) {
        EXPECT_NE(q.spring, 0.0);
      }
      if (q.xa < 0.5 * kW && q.xb > 0.5 * kW) ++straddling;
    } else if (began) {
      ended = true;
    }
  }
  std::printf("contact: %d steps, %d of them straddling x = 0\n", in_contact, straddling);
  EXPECT_TRUE(ended);
  EXPECT_GT(in_contact, 40);   // ~ t_d / dt = 46
  EXPECT_GT(straddling, 10);   // ~ 40% of the contact
}

TEST(Periodic, ForcesAcrossTheBoundaryEqualThoseInTheBulk) {
  // The same collision centred on x = W/2 (never near the boundary) gives the same fn, ft and
  // spring at every step, to the rounding of positions (~1e-16 m against overlaps ~3e-6 m:
  // 1e-9 of the peak force leaves ample room).
  const std::vector<Sample> edge = run(kW), bulk = run(0.5 * kW);
  double fmax = 0.0, smax = 0.0, worst_f = 0.0, worst_s = 0.0;
  for (const Sample& q : bulk) {
    fmax = std::fmax(fmax, std::fabs(q.fn));
    smax = std::fmax(smax, std::fabs(q.spring));
  }
  for (int k = 0; k < kSteps; ++k) {
    EXPECT_EQ(edge[k].overlap > 0, bulk[k].overlap > 0) << "step " << k;
    worst_f = std::fmax(worst_f, std::fabs(edge[k].fn - bulk[k].fn));
    worst_f = std::fmax(worst_f, std::fabs(edge[k].ft - bulk[k].ft));
    worst_s = std::fmax(worst_s, std::fabs(edge[k].spring - bulk[k].spring));
  }
  std::printf("edge vs bulk: max |dF| / Fmax = %.2e, max |ds| / smax = %.2e\n", worst_f / fmax, worst_s / smax);
  EXPECT_LT(worst_f, 1e-9 * fmax);
  EXPECT_LT(worst_s, 1e-9 * smax);
}

}  // namespace
}  // namespace gs
