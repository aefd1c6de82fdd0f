#include "sim/generate.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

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

namespace {

// Uniform grid of cells of side >= 2 r_max: an overlap test looks at the 3x3 cells around.
class PlacementGrid {
 public:
  PlacementGrid(double width, double height, double cell)
      : nx_(std::max(1, static_cast<int>(width / cell))), ny_(std::max(1, static_cast<int>(height / cell))),
        cw_(width / nx_), ch_(height / ny_), width_(width), cells_(static_cast<std::size_t>(nx_) * ny_) {}

  bool free(const Grains& g, double x, double y, double r) const {
    const int cx = cell_x(x), cy = cell_y(y);
    for (int dx = -1; dx <= 1; ++dx) {  // with nx < 3 a cell may be seen twice: harmless
      const int xx = ((cx + dx) % nx_ + nx_) % nx_;
      for (int yy = std::max(0, cy - 1); yy <= std::min(ny_ - 1, cy + 1); ++yy) {
        for (std::int32_t k : cells_[xx + nx_ * yy]) {
          double ddx = x - g.x[k];
          if (ddx > 0.5 * width_) ddx -= width_;
          if (ddx < -0.5 * width_) ddx += width_;
          const double ddy = y - g.y[k];
          const double rs = r + g.radius[k];
          if (ddx * ddx + ddy * ddy < rs * rs) return false;
        }
      }
    }
    return true;
  }
  void insert(std::int32_t k, double x, double y) { cells_[cell_x(x) + nx_ * cell_y(y)].push_back(k); }

 private:
  int cell_x(double x) const { return std::clamp(static_cast<int>(x / cw_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(y / ch_), 0, ny_ - 1); }
  int nx_, ny_;
  double cw_, ch_, width_;
  std::vector<std::vector<std::int32_t>> cells_;
};

}  // namespace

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
  PlacementGrid grid(p.walls.width, p.walls.y_top, 2.0 * r_max);
  constexpr int kAttempts = 1000000;
  for (std::int32_t k : order) {
    const double r = g.radius[k];
    bool placed = false;
    for (int a = 0; a < kAttempts && !placed; ++a) {
      const double x = rng.uniform() * p.walls.width;
      const double y = r + rng.uniform() * (p.walls.y_top - 2.0 * r);
      if (grid.free(g, x, y, r)) {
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

Packing read_csv_packing(const std::string& path, const Config& c) {
  std::ifstream in(path);
  if (!in) throw PackingError(path + ": cannot open packing file");
  const double Rav = c.packing.mean_radius;
  Packing p;
  p.walls.width = c.packing.width * Rav;
  p.walls.y_bottom = 0.0;
  p.walls.y_top = c.packing.height * Rav;
  Grains& g = p.grains;
  std::string line;
  std::vector<double> xs, ys, rs;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    double x, y, r;
    if (!(ls >> x >> y >> r)) {
      if (xs.empty() && std::isalpha(static_cast<unsigned char>(line[first]))) continue;  // header
      throw PackingError(path + ":" + std::to_string(lineno) + ": expected three numbers x, y, r [m]");
    }
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (!(r > 0.0) || !std::isfinite(x) || !std::isfinite(y))
      throw PackingError(where + "radius must be positive and coordinates finite");
    if (x < 0.0 || x >= p.walls.width)
      throw PackingError(where + "x = " + std::to_string(x) + " outside [0, W) with W = packing.width * Rav = " +
                         std::to_string(p.walls.width) + " m");
    if (y - r < p.walls.y_bottom || y + r > p.walls.y_top)
      throw PackingError(where + "grain crosses a wall (walls at y = 0 and packing.height * Rav = " +
                         std::to_string(p.walls.y_top) + " m)");
    xs.push_back(x);
    ys.push_back(y);
    rs.push_back(r);
  }
  if (xs.empty()) throw PackingError(path + ": no grains");
  g.resize(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    g.id[k] = static_cast<std::int64_t>(k);
    g.x[k] = xs[k];
    g.y[k] = ys[k];
    g.radius[k] = rs[k];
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
