#include "sim/verlet.hpp"

#include <algorithm>
#include <functional>
#include <numbers>
#include <numeric>
#include <vector>

#include "sim/forces.hpp"
#include "sim/kicks.hpp"
#include "sim/neighbors.hpp"
#include "sim/parallel.hpp"

namespace gs {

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

bool kick_and_drift(System& s) {
  Grains& g = s.grains;
  const std::size_t n = g.size();
  // In ranges of one tile (per-grain work: the ranges change no bit, only who does it).
  bool rebuild = s.x_ref.size() != n || s.plan.tiles() * s.plan.tile < n;
  if (s.x_ref.size() != n) {
    s.x_ref.assign(n, 0.0);
    s.y_ref.assign(n, 0.0);
  }
  s.r_omega.resize(n);
  // The first pass of a batch reads the skin references: whatever ran since the last pass
  // (another integrator, a test) may have moved grains behind the watch's back.
  s.skin_watch.bound = 0.5 * s.model.skin;
  const std::size_t tile = std::max<std::size_t>(1, s.plan.tile), ranges = (n + tile - 1) / tile;
  std::vector<unsigned> flags(ranges, 0);
  const DriftArrays a = drift_arrays(s);
  parallel_tiles(ranges, n, [&](std::size_t t) { flags[t] = kick_drift(a, t * tile, std::min(n, (t + 1) * tile)); });
  const unsigned found = std::accumulate(flags.begin(), flags.end(), 0u, std::bit_or<>());
  return skin_after_drift(s, found) || rebuild;
}

namespace {

// The walls move at constant velocity to their positions at the end of the step.
void move_walls(System& s, WallTarget w) {
  const double dt = s.model.dt;
  s.walls.v_bottom = (w.y_bottom - s.walls.y_bottom) / dt;
  s.walls.v_top = (w.y_top - s.walls.y_top) / dt;
  s.walls.y_bottom = w.y_bottom;
  s.walls.y_top = w.y_top;
}

void end_step(System& s) {
  ++s.step;
  s.time = static_cast<double>(s.step) * s.model.dt;
}

}  // namespace

void advance(System& s, double y_bottom_next, double y_top_next) {
  const WallTarget w{y_bottom_next, y_top_next};
  advance_steps(s, {&w, 1});
}

void advance_steps(System& s, std::span<const WallTarget> targets) {
  if (targets.empty()) return;
  // Half kick with the forces at t, then drift to t + dt.
  bool rebuild = kick_and_drift(s);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    move_walls(s, targets[k]);
    // The wall candidates hold while no wall moved more than skin/2 either.
    if (rebuild || walls_moved(s)) build_neighbors(s);
    // Forces at t + dt, then the second half kick (the last step) or that and the next
    // step's first half kick and drift.
    const bool last = k + 1 == targets.size();
    // The same precondition as kick_and_drift's (a list that covers every grain), which a
    // build just established.
    const std::size_t n = s.grains.size();
    rebuild = verlet_forces(s, last ? Finish::HalfKick : Finish::KickDrift) || s.x_ref.size() != n ||
              s.plan.tiles() * s.plan.tile < n;
    end_step(s);
  }
}

}  // namespace gs
