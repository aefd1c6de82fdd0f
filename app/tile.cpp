#include "app/tile.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <variant>

#include "checkpoints/names.hpp"
#include "sim/config.hpp"
#include "app/snapshot.hpp"
#include "sim/neighbors.hpp"

namespace gs {

ckpt::Checkpoint tile_checkpoint(const ckpt::Checkpoint& c, std::int64_t k, const std::string& file) {
  if (k < 1) throw std::invalid_argument("tile: the number of copies must be at least 1, got " + std::to_string(k));
  const char* config = ckpt::names::root::config;
  Config cfg = parse_config(std::get<std::string>(c.root.at(config)), file + ":/" + config);
  Restored src = restore(c, cfg, file);
  const System& a = src.system;
  const Grains& ga = a.grains;
  const std::size_t n = ga.size(), copies = static_cast<std::size_t>(k);
  const double W = a.walls.width;

  // Source rows in ascending x (stable), and where each lands in a copy.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return ga.x[p] < ga.x[q]; });
  std::vector<std::size_t> row_of(n);
  for (std::size_t r = 0; r < n; ++r) row_of[order[r]] = r;
  const std::int64_t id_stride = *std::max_element(ga.id.begin(), ga.id.end()) + 1;

  System s;
  s.model = a.model;
  s.walls = a.walls;
  s.walls.width = W * static_cast<double>(copies);
  s.mu = a.mu;
  s.step = a.step;
  s.time = a.time;
  Grains& g = s.grains;
  g.resize(n * copies);
  WallContacts& w = s.wall;
  for (auto* v : {&w.fn_bottom, &w.ft_bottom, &w.overlap_bottom, &w.fn_top, &w.ft_top, &w.overlap_top})
    v->resize(n * copies);
  for (std::size_t q = 0; q < copies; ++q) {
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t from = order[r], to = q * n + r;
      g.id[to] = static_cast<std::int64_t>(q) * id_stride + ga.id[from];
      g.x[to] = ga.x[from] + static_cast<double>(q) * W;
      for (auto [dst, src_col] : {std::pair{&g.y, &ga.y}, {&g.vx, &ga.vx}, {&g.vy, &ga.vy}, {&g.omega, &ga.omega},
                                  {&g.radius, &ga.radius}, {&g.mass, &ga.mass}, {&g.inertia, &ga.inertia},
                                  {&g.fx, &ga.fx}, {&g.fy, &ga.fy}, {&g.torque, &ga.torque},
                                  {&g.wall_spring_bottom, &ga.wall_spring_bottom},
                                  {&g.wall_spring_top, &ga.wall_spring_top}})
        (*dst)[to] = (*src_col)[from];
      for (auto [dst, src_col] : {std::pair{&w.fn_bottom, &a.wall.fn_bottom}, {&w.ft_bottom, &a.wall.ft_bottom},
                                  {&w.overlap_bottom, &a.wall.overlap_bottom}, {&w.fn_top, &a.wall.fn_top},
                                  {&w.ft_top, &a.wall.ft_top}, {&w.overlap_top, &a.wall.overlap_top}})
        (*dst)[to] = (*src_col)[from];
    }
  }

  // Contacts: copy q's (i, j). Across the seam (minimum image wrapped) j's image lies in the
  // neighbouring copy. Rows are renumbered, so a pair may turn round (i > j): then n and t
  // flip, and fn, ft and the spring (along t, of i relative to j) keep their values.
  const ContactHistory h = contact_history(a);
  struct Contact {
    std::int32_t i, j;
    double spring, fn, ft, overlap, nx, ny;
  };
  std::vector<Contact> all;
  all.reserve(h.i.size() * copies);
  for (std::size_t q = 0; q < copies; ++q) {
    for (std::size_t e = 0; e < h.i.size(); ++e) {
      const double dx = ga.x[h.i[e]] - ga.x[h.j[e]];
      const std::int64_t shift = dx < -0.5 * W ? -1 : (dx > 0.5 * W ? 1 : 0);
      const std::int64_t qj = (static_cast<std::int64_t>(q) + shift + k) % k;
      auto ri = static_cast<std::int32_t>(q * n + row_of[h.i[e]]);
      auto rj = static_cast<std::int32_t>(static_cast<std::size_t>(qj) * n + row_of[h.j[e]]);
      double nx = h.nx[e], ny = h.ny[e];
      if (ri > rj) {
        std::swap(ri, rj);
        nx = -nx;
        ny = -ny;
      }
      all.push_back({ri, rj, h.spring[e], h.fn[e], h.ft[e], h.overlap[e], nx, ny});
    }
  }
  std::sort(all.begin(), all.end(), [](const Contact& p, const Contact& q) { return std::tie(p.i, p.j) < std::tie(q.i, q.j); });
  ContactHistory t;
  for (const Contact& e : all) {
    t.i.push_back(e.i);
    t.j.push_back(e.j);
    t.spring.push_back(e.spring);
    t.fn.push_back(e.fn);
    t.ft.push_back(e.ft);
    t.overlap.push_back(e.overlap);
    t.nx.push_back(e.nx);
    t.ny.push_back(e.ny);
  }
  build_neighbors(s);
  set_history(s, t);

  cfg.packing.grains = static_cast<std::int64_t>(n * copies);
  cfg.packing.width *= static_cast<double>(copies);
  const std::string toml = to_toml(cfg);
  parse_config(toml, file + " tiled x" + std::to_string(k) + ":/config");  // still a valid run.toml
  return make_checkpoint(s, src.protocol, CycleRecord{}, RunInfo{toml, run_id_of(toml)});
}

}  // namespace gs
