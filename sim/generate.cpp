#include "sim/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "sim/grain_grid.hpp"

namespace gs {

std::string Rng::state() const {
  std::ostringstream os;
  os << engine_;
  return os.str();
}

void Rng::set_state(const std::string& text) {
  std::istringstream is(text);
  is >> engine_;
  if (!is) throw std::invalid_argument("malformed random generator state");
}

Packing random_packing(const Config& c, Rng& rng) {
  const double Rav = c.packing.mean_radius, delta = c.packing.polydispersity;
  const std::size_t n = static_cast<std::size_t>(c.packing.grains);
  Packing p;
  p.walls.width = c.packing.width * Rav;
  p.walls.y_bottom = 0.0;
  p.walls.y_top = c.packing.height * Rav;
  Grains& g = p.grains;
  g.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    g.id[k] = static_cast<std::int64_t>(k);
    g.radius[k] = Rav * (1.0 + delta * (2.0 * rng.uniform() - 1.0));
  }
  // Largest first: small grains fill the gaps left by large ones, so placement rarely stalls.
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t b) { return g.radius[a] > g.radius[b]; });
  const double r_max = Rav * (1.0 + delta);
  GrainGrid grid(p.walls.width, 0.0, p.walls.y_top, 2.0 * r_max);
  constexpr int kAttempts = 1000000;
  for (std::int32_t k : order) {
    const double r = g.radius[k];
    bool placed = false;
    for (int a = 0; a < kAttempts && !placed; ++a) {
      const double x = rng.uniform() * p.walls.width;
      const double y = r + rng.uniform() * (p.walls.y_top - 2.0 * r);
      const bool free = grid.for_each_near(g, x, y, [&](std::int32_t k2, double dx, double dy) {
        const double rs = r + g.radius[k2];
        return dx * dx + dy * dy >= rs * rs;
      });
      if (free) {
        g.x[k] = x;
        g.y[k] = y;
        grid.insert(k, x, y);
        placed = true;
      }
    }
    if (!placed)
      throw PackingError("random placement failed: grain " + std::to_string(k) + " found no free place after " +
                         std::to_string(kAttempts) + " attempts; lower packing.grains or enlarge the box");
  }
  return p;
}

namespace {

// The bits of v spread to the even positions (bit k -> bit 2k), for 32-bit v.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

}  // namespace

void sort_spatially(Grains& g, const Walls& w, double cell) {
  const std::size_t n = g.size();
  if (n < 2 || !(cell > 0.0)) return;
  std::vector<std::uint64_t> code(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto cx = static_cast<std::uint64_t>(std::max(0.0, std::floor(g.x[k] / cell)));
    const auto cy = static_cast<std::uint64_t>(std::max(0.0, std::floor((g.y[k] - w.y_bottom) / cell)));
    code[k] = spread_bits(cx) | (spread_bits(cy) << 1);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return code[a] != code[b] ? code[a] < code[b] : g.id[a] < g.id[b];
  });
  const auto permute = [&](auto& v) {
    if (v.size() != n) return;  // a column the packing does not fill yet
    auto out = v;
    for (std::size_t r = 0; r < n; ++r) out[r] = v[order[r]];
    v = std::move(out);
  };
  permute(g.id);
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.radius, &g.mass, &g.inertia, &g.fx, &g.fy, &g.torque,
                  &g.wall_spring_bottom, &g.wall_spring_top})
    permute(*v);
}

}  // namespace gs
