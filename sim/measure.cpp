#include "sim/measure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gs {

// Sums run serially in pair and grain order, so the results are independent of threads.
Stress contact_stress(const System& s) {
  const PairList& pl = s.pairs;
  const Grains& g = s.grains;
  double xx = 0, yy = 0, xy = 0, yx = 0;
  for (std::size_t p = 0; p < pl.size(); ++p) {
    if (pl.overlap[p] <= 0.0) continue;
    const PairNormal n = pair_normal(s, p);  // branch vector l = d n from j to i
    const double lx = n.d * n.nx, ly = n.d * n.ny;
    const double fx = pair_fx(pl.fn[p], pl.ft[p], n), fy = pair_fy(pl.fn[p], pl.ft[p], n);
    xx += fx * lx;
    yy += fy * ly;
    xy += fx * ly;
    yx += fy * lx;
  }
  const WallContacts& w = s.wall;
  for (std::size_t k = 0; k < g.size(); ++k) {
    // Bottom: n = (0, 1), t = (-1, 0), l = (0, y - y_bottom). Top: n = (0,-1), t = (1, 0).
    if (w.overlap_bottom[k] > 0.0) {
      const double ly = g.y[k] - s.walls.y_bottom;
      yy += w.fn_bottom[k] * ly;
      xy += -w.ft_bottom[k] * ly;
    }
    if (w.overlap_top[k] > 0.0) {
      const double ly = g.y[k] - s.walls.y_top;
      yy += -w.fn_top[k] * ly;
      xy += w.ft_top[k] * ly;
    }
  }
  const double area = s.walls.width * s.walls.gap();
  return {xx / area, yy / area, xy / area, yx / area};
}

double porosity(const System& s) {
  double solid = 0.0;
  for (double r : s.grains.radius) solid += std::numbers::pi * r * r;
  return 1.0 - solid / (s.walls.width * s.walls.gap());
}

double segment_area(double r, double h) {
  if (h >= r) return 0.0;
  if (h <= -r) return std::numbers::pi * r * r;
  return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
}

double lens_area(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return std::numbers::pi * r * r;
  }
  // The chord sits at distance h1 from centre 1 and h2 = d - h1 from centre 2.
  const double h1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  return segment_area(r1, h1) + segment_area(r2, d - h1);
}

double void_fraction(const System& s) {
  const Grains& g = s.grains;
  const PairList& pl = s.pairs;
  double covered = 0.0;
  for (double r : g.radius) covered += std::numbers::pi * r * r;
  for (std::size_t p = 0; p < pl.size(); ++p) {
    if (pl.overlap[p] <= 0.0) continue;
    const double r1 = g.radius[pl.i[p]], r2 = g.radius[pl.j[p]];
    covered -= lens_area(r1, r2, r1 + r2 - pl.overlap[p]);
  }
  // The part of a disk beyond a wall lies outside the box.
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (s.wall.overlap_bottom[k] > 0.0) covered -= segment_area(g.radius[k], g.radius[k] - s.wall.overlap_bottom[k]);
    if (s.wall.overlap_top[k] > 0.0) covered -= segment_area(g.radius[k], g.radius[k] - s.wall.overlap_top[k]);
  }
  return 1.0 - covered / (s.walls.width * s.walls.gap());
}

std::int64_t contacts_in_force(const System& s) {
  return std::count_if(s.pairs.fn.begin(), s.pairs.fn.end(), [](double f) { return f > 0.0; });
}

double coordination(const System& s) {
  const std::size_t n = s.grains.size();
  return n ? 2.0 * static_cast<double>(contacts_in_force(s)) / static_cast<double>(n) : 0.0;
}

double kinetic_energy(const System& s) {
  const Grains& g = s.grains;
  double e = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k)
    e += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k]) +
         0.5 * g.inertia[k] * g.omega[k] * g.omega[k];
  return e;
}

WallLoad wall_load(const System& s) {
  WallLoad l;
  const WallContacts& w = s.wall;
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    l.bottom += w.fn_bottom[k];
    l.top += w.fn_top[k];
    l.bottom_shear += w.ft_bottom[k];
    l.top_shear += w.ft_top[k];
  }
  return l;
}

double max_relative_overlap(const System& s) {
  const Grains& g = s.grains;
  double worst = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p) {
    const double r = std::min(g.radius[s.pairs.i[p]], g.radius[s.pairs.j[p]]);
    worst = std::max(worst, s.pairs.overlap[p] / r);
  }
  for (std::size_t k = 0; k < g.size(); ++k)
    worst = std::max({worst, s.wall.overlap_bottom[k] / g.radius[k], s.wall.overlap_top[k] / g.radius[k]});
  return worst;
}

}  // namespace gs
