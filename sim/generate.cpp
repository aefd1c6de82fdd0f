#include "sim/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string_view>

#include "sim/grain_grid.hpp"
#include "sim/packing_input.hpp"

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

// The fields of a CSV line (its comment cut off): split at commas when it has one, else at
// blanks; each trimmed. "0.1,,0.2" has an empty second field, "0.1,0.2," an empty third.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  if (line.find(',') == std::string::npos) {
    std::istringstream is(line);
    for (std::string w; is >> w;) out.push_back(w);
    return out;
  }
  std::istringstream is(line);
  for (std::string f; std::getline(is, f, ',');) {
    const auto a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
    out.push_back(a == std::string::npos ? std::string() : f.substr(a, b - a + 1));
  }
  if (line.back() == ',') out.emplace_back();  // getline drops the empty last field
  return out;
}

// A header names the columns: no field of it starts like a number or reads as one ("nan").
bool is_header(const std::vector<std::string>& fields) {
  return std::all_of(fields.begin(), fields.end(), [](const std::string& f) {
    if (f.empty() || std::string_view("0123456789+-.").find(f[0]) != std::string_view::npos) return false;
    char* end = nullptr;
    std::strtod(f.c_str(), &end);
    return !(end != f.c_str() && *end == '\0');
  });
}

}  // namespace

Packing read_csv_packing(const std::string& path, const Config& c) {
  std::ifstream in(path);
  if (!in) throw PackingError(path + ": cannot open packing file");
  const double Rav = c.packing.mean_radius;
  Packing p;
  p.walls.width = c.packing.width * Rav;
  p.walls.y_bottom = 0.0;
  p.walls.y_top = c.packing.height * Rav;
  PackingOrigin& o = p.origin;
  o.file = path;
  o.box = "the configured box: packing.width x packing.height Rav";
  std::string line;
  std::vector<double> xs, ys, rs;
  bool first = true;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    const std::vector<std::string> f = csv_fields(line);
    const bool header = first && is_header(f);
    first = false;
    if (f.size() != 3)
      throw PackingError(where + std::to_string(f.size()) + (header ? " column names" : " columns") +
                         ", expected 3: x, y, r [m]");
    if (header) continue;
    xs.push_back(parse_field(f[0], 1, "x", where));
    ys.push_back(parse_field(f[1], 2, "y", where));
    rs.push_back(parse_field(f[2], 3, "r", where));
    o.place.push_back(lineno);
  }
  if (in.bad()) throw PackingError(path + ": cannot read packing file");
  if (xs.empty()) throw PackingError(path + ": no grains (expected lines of x, y, r [m])");
  Grains& g = p.grains;
  g.resize(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    g.id[k] = static_cast<std::int64_t>(k);
    g.x[k] = xs[k];
    g.y[k] = ys[k];
    g.radius[k] = rs[k];
    o.number.push_back(static_cast<std::int64_t>(k));
  }
  check_packing(p, c);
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
