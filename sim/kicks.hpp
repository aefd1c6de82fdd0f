#pragma once
// Velocity Verlet's per-grain passes over grains [k0, k1), on the raw arrays (the step loop's
// phases call them tile by tile: sim/verlet.cpp, sim/forces.cpp). Compiled once per x86-64
// level (sim/kernel.hpp), the same bits in each.
#include <cstddef>


namespace gs {

// The arrays and scalars of a drift pass: positions, velocities and spins (updated), the
// forces at the current positions, masses and moments of inertia, radii and r omega (written
// for the pair kernel), the skin references, dt, the periodic width W, (skin/2)^2 and
// (skin/4)^2, the square of the watch's speed, and whether this pass reads the skin references
// (check) or only compares every grain's speed with the watch's (SkinWatch, sim/system.hpp).
struct DriftArrays {
  double *x, *y, *vx, *vy, *omega;
  const double *fx, *fy, *torque, *mass, *inertia, *radius;
  double* r_omega;
  const double *x_ref, *y_ref;
  double dt, width, limit, near, speed2;
  bool check;
};

// What a drift pass found, or-ed over grains (order-free): with check, whether some grain
// moved more than skin/2 since the last rebuild (Moved) and more than skin/4 (Near); without,
// whether some grain is faster than the watch's speed (Fast).
enum DriftFlag : unsigned { kDriftChecked = 1, kDriftMoved = 2, kDriftNear = 4, kDriftFast = 8 };

// Half kick with the forces, drift to t + dt (x wrapped into [0, W)), and on the way the skin
// criterion (check) or the speed test. Returns DriftFlag bits; skin_after_drift reads them.
unsigned kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1);

// Between two steps of a batch (advance_steps): the second half kick of one step with the
// forces just computed, then the first half kick and drift of the next, in one pass. The same
// operations in the same order as half_kick followed by kick_drift, so the same bits.
unsigned kick_kick_drift(const DriftArrays& a, std::size_t k0, std::size_t k1);

// Velocity Verlet's second half kick with the forces just computed.
void half_kick(double* vx, double* vy, double* omega, const double* fx, const double* fy, const double* torque,
               const double* mass, const double* inertia, std::size_t k0, std::size_t k1, double half);

}  // namespace gs
