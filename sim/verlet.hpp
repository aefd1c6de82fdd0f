#pragma once
// The velocity-Verlet step (sim/verlet.cpp): half kick, drift, neighbours, contact forces,
// half kick, over the phases' units; and the making of a system ready to step.
#include <span>

#include "sim/model.hpp"
#include "sim/state.hpp"
#include "sim/system.hpp"

namespace gs {

// Make a system from grains (x, y, radius, id set; masses filled here) and walls.
System make_system(const Model& model, Grains grains, const Walls& walls);

// One velocity-Verlet step. The walls move to the given positions at the end of the step
// (prescribed motion, no accumulation error). Velocities used by the dashpots are the
// half-step velocities, as in LAMMPS's granular integrators.
void advance(System& s, double y_bottom_next, double y_top_next);

// targets.size() velocity-Verlet steps, the k-th ending with the walls at targets[k]: the same
// bits as as many calls of advance(). Between two steps of the batch the second half kick of
// one and the first half kick and drift of the next are one pass over each tile's grains,
// right after its forces, instead of two passes over all grains: one stream of the grain
// arrays per step less. Velocities at whole steps exist only after the batch's last step, so
// whatever reads them (samples, health checks) goes between batches.
void advance_steps(System& s, std::span<const WallTarget> targets);

// The first half of advance: half kick with the forces at t and drift to t + dt. Returns
// whether the skin criterion (needs_rebuild) now asks for a rebuild.
bool kick_and_drift(System& s);

}  // namespace gs
