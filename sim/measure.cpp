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
    const double d = g.radius[pl.i[p]] + g.radius[pl.j[p]] - pl.overlap[p];  // |l|
    const double lx = d * pl.nx[p], ly = d * pl.ny[p];
    xx += pl.fx[p] * lx;
    yy += pl.fy[p] * ly;
    xy += pl.fx[p] * ly;
    yx += pl.fy[p] * lx;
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
