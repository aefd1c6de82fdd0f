#pragma once
// The simulated system: model parameters, state, and the derived data of the step loop
// (Verlet list with contact history, per-contact forces). The step reads as its phases:
// half kick, drift, neighbours, contact forces, half kick (sim/system.cpp).
#include <cstdint>
#include <vector>

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace gs {

// Verlet list: candidate pairs (i < j) within r_i + r_j + skin, sorted by (i, j), with the
// history of each pair (tangential spring) and its per-step results. Non-contact pairs carry
// spring = 0 and zero forces, so forces do not depend on which extra pairs the list holds.
struct PairList {
  std::vector<std::int32_t> i, j;
  std::vector<double> spring;             // tangential spring [m] (history)
  std::vector<double> gamma_n, gamma_t;   // dashpots from the pair's masses [kg/(m s)]
  // Written by compute_forces:
  std::vector<double> fn, ft;             // normal / tangential force on i [N/m]
  std::vector<double> nx, ny;             // unit normal from j to i
  std::vector<double> overlap;            // xi [m] (<= 0: apart)
  std::vector<double> fx, fy;             // force on i [N/m] (on j: minus)
  // Incidence of each grain in summation order (CSR): entries 2p (grain is i of pair p) or
  // 2p+1 (grain is j). Filled in pair order, so each grain adds its contacts in the order
  // a serial scatter would: this makes the threaded gather bit-identical to a serial loop.
  std::vector<std::int32_t> start, entry;
  std::size_t size() const { return i.size(); }
};

// Grain-wall contacts: at most one wall per grain; per-grain results of compute_forces.
struct WallContacts {
  std::vector<double> fn_bottom, ft_bottom, overlap_bottom;
  std::vector<double> fn_top, ft_top, overlap_top;
};

struct System {
  Model model;
  Grains grains;
  Walls walls;
  PairList pairs;
  WallContacts wall;
  double mu = 0;                 // Coulomb coefficient in force now (protocol phase)
  std::int64_t step = 0;
  double time = 0;               // [s]
  // Neighbour bookkeeping: positions at the last rebuild (skin criterion).
  std::vector<double> x_ref, y_ref;
  std::int64_t rebuilds = 0;
};

// Make a system from grains (x, y, radius, id set; masses filled here) and walls.
System make_system(const Model& model, Grains grains, const Walls& walls);

// Rebuild the Verlet list by cell list, keeping the history of pairs that stay listed.
void build_neighbors(System& s);
// The skin criterion: rebuild once some grain moved more than skin/2 since the last build.
bool needs_rebuild(const System& s);

// Contact forces, wall forces and background damping at the current positions and velocities.
// Velocity Verlet's form: each tangential spring first advances by vt dt (contact_law.hpp).
void compute_forces(System& s);

// The right-hand side of the tangential springs for the ODE integrators: ds/dt of every listed
// pair and of each grain's wall contacts [m/s], in the rate form of contact_law.hpp.
struct SpringRates {
  std::vector<double> pair;            // by pair of s.pairs
  std::vector<double> bottom, top;     // by grain
  // The SpringMode (contact_law.hpp) of each contact: Stick, Load or Track.
  std::vector<std::uint8_t> pair_mode, bottom_mode, top_mode;
};
// The same forces as compute_forces with the springs held at their current values (the law
// evaluated at the state, nothing updated but the per-contact results), and their rates.
void compute_forces_and_spring_rates(System& s, SpringRates& r);

// One velocity-Verlet step. The walls move to the given positions at the end of the step
// (prescribed motion, no accumulation error). Velocities used by the dashpots are the
// half-step velocities, as in LAMMPS's granular integrators.
void advance(System& s, double y_bottom_next, double y_top_next);

// Restore the history of grain-grain contacts into a freshly built list.
void set_history(System& s, const ContactHistory& h);
ContactHistory contact_history(const System& s);

// Number of threads used by the step loop (1 without OpenMP). Results do not depend on it.
void set_threads(int n);
int threads();

}  // namespace gs
