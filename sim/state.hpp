#pragma once
// The engine's mutable state as flat arrays (structure of arrays). Parameters live in
// model.hpp; everything derivable (neighbour lists, per-contact forces) lives elsewhere.
// SI units, per unit thickness: disks of thickness 1 m, so masses are kg/m, forces N/m.
#include <cstdint>
#include <vector>

#include "sim/column.hpp"

namespace gs {

// Grains: N disks. Row i is grain i; `id` is the stable label that survives reordering.
struct Grains {
  Column<std::int64_t> id;
  Column<double> x, y;        // centre [m]; x wrapped into [0, W)
  Column<double> vx, vy;      // velocity [m/s]
  Column<double> omega;       // angular velocity [rad/s], counter-clockwise positive
  Column<double> radius;      // [m]
  Column<double> mass;        // rho * pi * r^2 [kg/m]
  Column<double> inertia;     // disk: m r^2 / 2 [kg m]
  Column<double> fx, fy;      // total force at the current positions [N/m]
  Column<double> torque;      // total torque [N]
  // Contact history with the walls: the tangential spring [m] (0 when not touching).
  Column<double> wall_spring_bottom, wall_spring_top;

  std::size_t size() const { return x.size(); }
  // n rows; new rows are zero.
  void resize(std::size_t n) {
    id.resize(n);
    for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inertia, &fx, &fy, &torque, &wall_spring_bottom,
                    &wall_spring_top})
      v->resize(n, 0.0);
  }
};

// Periodic minimum image of a separation along x (width W), for |dx| < W: the pair kernel's
// expression, the one every caller uses so that all agree to the bit.
inline double periodic_dx(double dx, double W) {
  const double hw = 0.5 * W;
  dx = dx > hw ? dx - W : dx;
  return dx < -hw ? dx + W : dx;
}

// The two flat walls bounding the box in y. Their motion is prescribed by the protocol.
struct Walls {
  double width = 0;                // periodic length in x, W [m]
  double y_bottom = 0, y_top = 0;  // [m]
  double v_bottom = 0, v_top = 0;  // [m/s]
  double gap() const { return y_top - y_bottom; }
};

// Grain-grain contacts in force: pairs (i < j, row indices) sorted by (i, j), with their
// history (tangential spring) and the contact forces at the current time. The forces are
// state, not derived: the dashpots saw half-step velocities, which a restore cannot recompute.
struct ContactHistory {
  std::vector<std::int32_t> i, j;
  std::vector<double> spring;      // [m]
  std::vector<double> fn, ft;      // [N/m]
  std::vector<double> overlap;     // [m] (> 0)
  std::vector<double> nx, ny;      // unit normal from j to i
};

}  // namespace gs
