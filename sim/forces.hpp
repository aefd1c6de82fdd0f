#pragma once
// Contact forces, wall forces and background drag at the current state (sim/forces.cpp), in
// the step plan's fixed summation order, for velocity Verlet and for the ODE integrators.
#include <cstdint>
#include <vector>

#include "sim/system.hpp"

namespace gs {

// Contact forces, wall forces and background damping at the current positions and velocities.
// Velocity Verlet's form: each tangential spring first advances by vt dt (contact_law.hpp).
void compute_forces(System& s);
// The same, then tile by tile what velocity Verlet does next with the new forces: nothing,
// its second half kick (advance()), or that and the next step's first half kick and drift
// (advance_steps, between two steps of a batch). Returns, for KickDrift, whether the skin
// criterion asks for a rebuild; false otherwise. A KickDrift step is followed by another step
// before anything can look at it, so under the linear law it skips the per-pair outputs
// PairList::fn, ::ft and ::overlap (PairList::outputs_stale; the springs, which the law reads,
// are always written): they are fresh after the batch's last step.
enum class Finish { None, HalfKick, KickDrift };
bool verlet_forces(System& s, Finish finish);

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

}  // namespace gs
