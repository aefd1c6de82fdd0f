#pragma once
// Neighbour search (sim/neighbors.cpp): the Verlet list by cell list with its contact history,
// the skin criterion, and the step plan that the force loop walks (StepPlan, sim/system.hpp).
#include <cstddef>

#include "sim/state.hpp"
#include "sim/system.hpp"

namespace gs {

// Rebuild the Verlet list by cell list, keeping the history of pairs that stay listed.
void build_neighbors(System& s);
// The skin criterion: rebuild once some grain moved more than skin/2 since the last build.
// advance() also rebuilds once a wall moved more than skin/2 (for its wall candidates).
bool needs_rebuild(const System& s);
// The step loop's form of it: after a drift pass that returned `flags` (sim/kicks.hpp), whether
// to rebuild, with the SkinWatch brought up to date. The same answer as needs_rebuild().
bool skin_after_drift(System& s, unsigned flags);
bool walls_moved(const System& s);
// The step plan of the current list for tiles of `tile` grains (build_neighbors calls it with
// tile_grains()): a function of the pair list, the grains and the walls.
StepPlan make_step_plan(const System& s, std::size_t tile);
// s steps by `plan` from now on: live wall records are written back first (they are indexed
// by the candidates the plan replaces), the shared pairs' slots are sized, and the wall
// contacts of grains that are not wall candidates are cleared.
void install_step_plan(System& s, StepPlan plan);
// Grains per tile of the step plan (default 1024). Tests lower it so that small systems
// exercise the tiled scatter; results depend on it (the order of sums), not on threads.
std::size_t& tile_grains();
// Whether step plans keep their per-grain entries in 16 bits where they fit (default true).
// Tests turn it off to compare the two forms.
bool& compact_plan_entries();

// Restore the history of grain-grain contacts into a freshly built list.
void set_history(System& s, const ContactHistory& h);
ContactHistory contact_history(const System& s);

}  // namespace gs
