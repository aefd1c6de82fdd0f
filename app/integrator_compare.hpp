#pragma once
// `granular-sim compare-integrators`: advance one state by a time T with velocity Verlet at
// dt, dt/2 and dt/4 and with both SUNDIALS steppers at a tight tolerance, and measure how far
// each ends from the tightest reference (docs/INTEGRATORS.md).
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/integrator.hpp"
#include "sim/system.hpp"

namespace gs {

// The state to advance and the prescribed wall motion (constant velocities).
struct CompareStart {
  System system;
  double v_bottom = 0.0, v_top = 0.0;  // [m/s]
  std::string source;                  // file it came from
  std::string motion;                  // "loading", "unloading", "compaction", "at rest"
};

// From a checkpoint (its /state, restored with its own configuration; the walls continue the
// motion of the protocol phase that comes next, e.g. loading after cycle-0000), or from a
// configuration (the packing is made and compacted with Verlet, as `run` would, then loaded).
// Throws ConfigError / ckpt::CheckpointError / PackingError for bad input.
CompareStart compare_start(const std::string& path);

struct CompareOptions {
  double time = 0.0;                 // T [s]; <= 0: periods x t_c
  double periods = 1.0;              // T in contact durations t_c of the two smallest grains
  double reference_tolerance = 1e-9;  // rtol of both SUNDIALS steppers (atol = rtol / 100)
  double tolerance = 1e-2;           // verdict: contact-force deviation / largest contact force
};

// One advanced copy of the state, measured against the reference.
struct CompareRun {
  std::string name;                  // "verlet dt", "verlet dt/2", "verlet dt/4", "arkode", "cvode"
  IntegratorMethod method = IntegratorMethod::Verlet;
  std::string description;
  double step = 0.0;                 // Verlet: its dt; SUNDIALS: the output interval [s]
  double wall_seconds = 0.0;
  IntegratorStats stats;
  // Largest deviations from the reference at T (0 for the reference itself):
  double position = 0.0;             // |x - x_ref| over grains [m]
  double velocity = 0.0;             // |v - v_ref| over grains [m/s]
  double spin = 0.0;                 // r |omega - omega_ref| over grains [m/s]
  double contact_force = 0.0;        // |f - f_ref| over grain pairs and wall contacts [N/m]
  double stress_yy = 0.0;            // |sigma_yy - sigma_yy,ref| [Pa]
  System final;
};

struct Comparison {
  std::string source, motion;
  std::size_t grains = 0, contacts = 0;
  double dt = 0.0, contact_time = 0.0, time = 0.0;  // [s]
  std::int64_t steps = 0;                           // of Verlet at dt
  double v_bottom = 0.0, v_top = 0.0;
  std::string reference;                            // name of the reference run
  std::vector<CompareRun> runs;
  // Scales of the reference state at T, for relative deviations.
  double mean_overlap = 0.0, max_speed = 0.0, max_contact_force = 0.0, sigma_yy = 0.0;
  // Observed order of Verlet from the errors at dt, dt/2, dt/4 against the reference:
  // log2(e(dt) / e(dt/2)) and log2(e(dt/2) / e(dt/4)), and the reference-free Richardson
  // estimate log2(|y_dt - y_dt/2| / |y_dt/2 - y_dt/4|), for positions, velocities, forces.
  double order_position[3] = {0, 0, 0}, order_velocity[3] = {0, 0, 0}, order_force[3] = {0, 0, 0};
  double tolerance = 0.0;
  bool within_tolerance = false;   // contact_force(dt) / max_contact_force <= tolerance
  bool reference_resolved = false; // the two SUNDIALS steppers agree 10x better than Verlet at dt/4
};

// Needs SUNDIALS (throws std::runtime_error otherwise). Uses the calling thread count.
Comparison compare_integrators(const CompareStart& start, const CompareOptions& opt);

std::string comparison_text(const Comparison& c);
std::string comparison_json(const Comparison& c);

// Largest deviations between two systems with the same grains (rows), by grain and by contact
// (pairs matched by (i, j), so different neighbour lists compare fine).
struct Deviation {
  double position = 0.0, velocity = 0.0, spin = 0.0, contact_force = 0.0;
};
Deviation deviation(const System& a, const System& b);

}  // namespace gs
