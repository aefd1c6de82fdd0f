#pragma once
// Shared helpers of the physics tests: Table I parameters, a System built by hand from a list
// of disks, a deterministic random packing, compression and relaxation loops, energies.
// SI per unit thickness (disks of 1 m thickness): masses kg/m, stiffnesses Pa, forces N/m.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sim/generate.hpp"
#include "sim/measure.hpp"
#include "sim/model.hpp"
#include "sim/system.hpp"
#include "sim/verlet.hpp"
#include "sim/forces.hpp"

namespace gs::test {

// Table I (quartz) and the mean radius used throughout the tests.
inline constexpr double kKn = 191.30e9;     // normal stiffness k_n [Pa]
inline constexpr double kKt = 183.32e9;     // tangential stiffness k_s [Pa]
inline constexpr double kDensity = 2650.0;  // rho [kg/m^3]
inline constexpr double kRav = 0.02;        // mean radius Rav [m]

inline double disk_mass(double r) { return kDensity * std::numbers::pi * r * r; }  // [kg/m]
inline double reduced_mass(double ma, double mb) { return ma * mb / (ma + mb); }
// Undamped contact duration pi sqrt(m_eff/k_n) [s].
inline double undamped_duration(double kn, double m_eff) {
  return std::numbers::pi * std::sqrt(m_eff / kn);
}

// A model with Table I stiffnesses, no damping and no background drag unless set afterwards.
inline Model table_one_model(double dt) {
  Model m;
  m.kn = kKn;
  m.kt = kKt;
  m.dt = dt;
  m.skin = 0.1 * kRav;
  m.mean_radius = kRav;
  m.density = kDensity;
  return m;
}

// One disk: centre [m], radius [m], velocity [m/s], spin [rad/s]; id = its index by default.
struct Disk {
  double x = 0, y = 0, r = kRav;
  double vx = 0, vy = 0, omega = 0;
  std::int64_t id = -1;
};

inline Grains make_grains(const std::vector<Disk>& disks) {
  Grains g;
  g.resize(disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const Disk& d = disks[k];
    g.id[k] = d.id >= 0 ? d.id : static_cast<std::int64_t>(k);
    g.x[k] = d.x;
    g.y[k] = d.y;
    g.radius[k] = d.r;
    g.vx[k] = d.vx;
    g.vy[k] = d.vy;
    g.omega[k] = d.omega;
  }
  return g;
}

inline Walls make_walls(double width, double y_bottom, double y_top) {
  Walls w;
  w.width = width;
  w.y_bottom = y_bottom;
  w.y_top = y_top;
  return w;
}

// make_system with friction mu in force from the start, on one thread (the tests' systems are
// small; results do not depend on the thread count anyway). make_system evaluates the forces
// with mu = 0; compute_forces advances each spring by vt dt, so the springs are cleared before
// evaluating again with mu: the result is what make_system would give with mu preset.
inline System build(const Model& m, const std::vector<Disk>& disks, const Walls& w, double mu) {
  set_threads(1);
  System s = make_system(m, make_grains(disks), w);
  s.mu = mu;
  std::fill(s.pairs.spring.begin(), s.pairs.spring.end(), 0.0);
  std::fill(s.grains.wall_spring_bottom.begin(), s.grains.wall_spring_bottom.end(), 0.0);
  std::fill(s.grains.wall_spring_top.begin(), s.grains.wall_spring_top.end(), 0.0);
  compute_forces(s);
  return s;
}

// The row of grain `id` (ids are unique).
inline std::size_t row_of(const System& s, std::int64_t id) {
  return static_cast<std::size_t>(std::find(s.grains.id.begin(), s.grains.id.end(), id) -
                                  s.grains.id.begin());
}

// Elastic energy stored in the contacts [J/m]: 0.5 k_n xi^2 + 0.5 k_t s^2 over grain pairs and
// grain-wall contacts in force.
inline double elastic_energy(const System& s) {
  const Model& m = s.model;
  double e = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p)
    if (s.pairs.overlap[p] > 0.0)
      e += 0.5 * m.kn * s.pairs.overlap[p] * s.pairs.overlap[p] +
           0.5 * m.kt * s.pairs.spring[p] * s.pairs.spring[p];
  const Grains& g = s.grains;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double ob = s.wall.overlap_bottom[k], ot = s.wall.overlap_top[k];
    if (ob > 0.0) e += 0.5 * m.kn * ob * ob + 0.5 * m.kt * g.wall_spring_bottom[k] * g.wall_spring_bottom[k];
    if (ot > 0.0) e += 0.5 * m.kn * ot * ot + 0.5 * m.kt * g.wall_spring_top[k] * g.wall_spring_top[k];
  }
  return e;
}

// A loose random packing of cols x rows disks, one per square cell of side `cell` [m], radii
// uniform in [Rav(1-delta), Rav(1+delta)], each placed at random inside its cell (so no two
// disks and no disk and wall overlap). Box: W = cols*cell, walls at 0 and rows*cell.
struct LoosePacking {
  std::vector<Disk> disks;
  Walls walls;
};
inline LoosePacking loose_packing(int cols, int rows, double cell, double delta, std::uint64_t seed) {
  if (cell < 2.0 * kRav * (1.0 + delta)) throw std::invalid_argument("loose_packing: cell < 2 r_max");
  Rng rng(seed);
  LoosePacking p;
  p.walls = make_walls(cols * cell, 0.0, rows * cell);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      Disk d;
      d.r = kRav * (1.0 + delta * (2.0 * rng.uniform() - 1.0));
      const double room = 0.5 * cell - d.r;  // the centre may move this far from the cell centre
      d.x = (col + 0.5) * cell + room * (2.0 * rng.uniform() - 1.0);
      d.y = (row + 0.5) * cell + room * (2.0 * rng.uniform() - 1.0);
      p.disks.push_back(d);
    }
  return p;
}

// Mean wall load per width, (bottom + top) / (2 W) [Pa].
inline double wall_pressure(const System& s) {
  const WallLoad l = wall_load(s);
  return 0.5 * (l.bottom + l.top) / s.walls.width;
}

// Both walls move towards the centre at `speed` [m/s] each until the porosity falls to
// `target` (or max_steps). Returns the number of steps taken.
inline std::int64_t compress_to_porosity(System& s, double target, double speed, std::int64_t max_steps) {
  const double dy = speed * s.model.dt;
  std::int64_t k = 0;
  for (; k < max_steps && porosity(s) > target; ++k)
    advance(s, s.walls.y_bottom + dy, s.walls.y_top - dy);
  return k;
}

// Walls held still until the kinetic energy falls below ke_ratio times the elastic energy,
// checked every 100 steps (or max_steps). Returns the number of steps taken.
inline std::int64_t relax_until_static(System& s, double ke_ratio, std::int64_t max_steps) {
  std::int64_t k = 0;
  while (k < max_steps) {
    for (int q = 0; q < 100; ++q, ++k) advance(s, s.walls.y_bottom, s.walls.y_top);
    if (kinetic_energy(s) < ke_ratio * elastic_energy(s)) break;
  }
  return k;
}

}  // namespace gs::test
