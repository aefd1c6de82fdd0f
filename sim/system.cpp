// Grains set-up and the velocity-Verlet step.
#include "sim/system.hpp"

#include "sim/parallel.hpp"

#include <cmath>
#include <numbers>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace gs {

void Grains::resize(std::size_t n) {
  id.resize(n);
  for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inertia, &fx, &fy, &torque,
                  &wall_spring_bottom, &wall_spring_top})
    v->resize(n, 0.0);
}

System make_system(const Model& model, Grains grains, const Walls& walls) {
  System s;
  s.model = model;
  s.walls = walls;
  const std::size_t n = grains.size();
  grains.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = grains.radius[k];
    grains.mass[k] = model.density * std::numbers::pi * r * r;  // disk of unit thickness
    grains.inertia[k] = 0.5 * grains.mass[k] * r * r;           // uniform disk: m r^2 / 2
  }
  s.grains = std::move(grains);
  build_neighbors(s);
  compute_forces(s);
  return s;
}

void advance(System& s, double y_bottom_next, double y_top_next) {
  Grains& g = s.grains;
  const double dt = s.model.dt;
  const double half = 0.5 * dt;
  const double W = s.walls.width;
  const std::size_t n = g.size();

  // Half kick with the forces at t, then drift to t + dt (x wrapped into [0, W)).
  parallel_for(n, [&](std::size_t k) {
    g.vx[k] += half * g.fx[k] / g.mass[k];
    g.vy[k] += half * g.fy[k] / g.mass[k];
    g.omega[k] += half * g.torque[k] / g.inertia[k];
    double x = g.x[k] + dt * g.vx[k];
    if (x < 0.0) x += W;
    if (x >= W) x -= W;  // also catches -tiny + W rounding up to W
    g.x[k] = x;
    g.y[k] += dt * g.vy[k];
  });
  s.walls.v_bottom = (y_bottom_next - s.walls.y_bottom) / dt;
  s.walls.v_top = (y_top_next - s.walls.y_top) / dt;
  s.walls.y_bottom = y_bottom_next;
  s.walls.y_top = y_top_next;

  if (needs_rebuild(s)) build_neighbors(s);
  compute_forces(s);

  // Second half kick with the forces at t + dt.
  parallel_for(n, [&](std::size_t k) {
    g.vx[k] += half * g.fx[k] / g.mass[k];
    g.vy[k] += half * g.fy[k] / g.mass[k];
    g.omega[k] += half * g.torque[k] / g.inertia[k];
  });
  ++s.step;
  s.time = static_cast<double>(s.step) * dt;
}

void set_threads(int n) {
#if defined(_OPENMP)
  omp_set_num_threads(n < 1 ? 1 : n);
#else
  (void)n;
#endif
}

int threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

}  // namespace gs
