#pragma once
// Velocity Verlet's per-grain passes over grains [k0, k1), on the raw arrays (the step loop's
// phases call them tile by tile: sim/system.cpp, sim/forces.cpp). Compiled once per x86-64
// level (sim/kernel.hpp), the same bits in each.
#include <cstddef>

#include "sim/system.hpp"

namespace gs {

// The arrays and scalars of a drift pass: positions, velocities and spins (updated), the
// forces at the current positions, masses and moments of inertia, radii and r omega (written
// for the pair kernel), the skin references, and dt, the periodic width W and (skin/2)^2.
struct DriftArrays {
  double *x, *y, *vx, *vy, *omega;
  const double *fx, *fy, *torque, *mass, *inertia, *radius;
  double* r_omega;
  const double *x_ref, *y_ref;
  double dt, width, limit;
};

// The drift pass's view of s (its r_omega, x_ref and y_ref sized to the grains).
inline DriftArrays drift_arrays(System& s) {
  Grains& g = s.grains;
  const double half_skin = 0.5 * s.model.skin;
  return {g.x.data(),      g.y.data(),       g.vx.data(),     g.vy.data(),    g.omega.data(),
          g.fx.data(),     g.fy.data(),      g.torque.data(), g.mass.data(),  g.inertia.data(),
          g.radius.data(), s.r_omega.data(), s.x_ref.data(),  s.y_ref.data(), s.model.dt,
          s.walls.width,   half_skin * half_skin};
}

// Half kick with the forces, drift to t + dt (x wrapped into [0, W)), and the skin criterion
// of needs_rebuild on the way (an or-reduction: order-free). Returns whether some grain moved
// more than skin/2 since the last rebuild.
bool kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1);

// Between two steps of a batch (advance_steps): the second half kick of one step with the
// forces just computed, then the first half kick and drift of the next, in one pass. The same
// operations in the same order as half_kick followed by kick_drift, so the same bits.
bool kick_kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1);

// Velocity Verlet's second half kick with the forces just computed.
void half_kick(double* vx, double* vy, double* omega, const double* fx, const double* fy, const double* torque,
               const double* mass, const double* inertia, std::size_t k0, std::size_t k1, double half);

}  // namespace gs
