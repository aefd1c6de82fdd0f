#pragma once
// The simulated system: model parameters, state, and the derived data of the step loop
// (Verlet list with contact history, per-contact forces, the step plan). The phases that
// work on it have their own units: neighbours (sim/neighbors.hpp), forces
// (sim/forces.hpp), the per-grain kicks (sim/kicks.hpp), and the velocity-Verlet step that
// runs them in turn (sim/verlet.hpp).
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/contact_law.hpp"
#include "sim/kicks.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"

namespace gs {

// Verlet list: candidate pairs (i < j) within r_i + r_j + skin, sorted by (i, j), with the
// history of each pair (tangential spring) and its per-step results. Non-contact pairs carry
// spring = 0 and zero forces, so forces do not depend on which extra pairs the list holds
// (Verlet's kernels write spring = 0 for a pair apart at every evaluation).
struct PairList {
  Column<std::int32_t> i, j;
  Column<double> spring;             // tangential spring [m] (history)
  Column<double> crit;               // 2 zeta sqrt(k_n m_eff) of the pair [kg/(m s)]
  Column<double> rsum;               // r_i + r_j [m]
  // Written by compute_forces:
  Column<double> fn, ft;             // normal / tangential force on i [N/m]
  Column<double> overlap;            // xi [m] (<= 0: apart)
  // fn, ft and overlap are those of an earlier step: the last evaluation was the linear law's
  // inside a batch (Finish::KickDrift), which writes only the springs. Nothing reads them
  // before the batch's last step rewrites them; a rebuild inside the batch carries them over.
  bool outputs_stale = false;
  // The unit normal is not stored: it is a function of the positions, which do not change
  // between a force evaluation and the end of the step; pair_geometry() recomputes it with the
  // kernel's own expressions (16 bytes per pair less to write and to hold).
  std::size_t size() const { return i.size(); }
};

// Centre distance d and unit normal n = (dx, dy) / d from j to i, one division for both
// components: the pair kernel's expressions, shared so every caller gets the same bits.
struct PairNormal {
  double d, nx, ny;
};
inline PairNormal unit_normal(double dx, double dy) {
  const double d = std::sqrt(dx * dx + dy * dy);
  const double inv = 1.0 / d;
  return {d, dx * inv, dy * inv};
}

// The kinematics of a pair contact (ContactKinematics, sim/contact_law.hpp) from its unit
// normal n (j to i), r_i + r_j, the relative velocity v_i - v_j and the spins' sum
// r_i w_i + r_j w_j: the contact points move apart at v_i - v_j - (r_i w_i + r_j w_j) t,
// t = (-n_y, n_x), split along n and t. Every pair force (both laws' kernels and the ODE
// integrators' right-hand side) takes these expressions, so all of them see the same bits.
[[gnu::always_inline]] inline ContactKinematics pair_kinematics(const PairNormal& n, double rsum, double dvx,
                                                                double dvy, double spin) {
  const double rvx = dvx - spin * -n.ny;
  const double rvy = dvy - spin * n.nx;
  return {rsum - n.d, rvx * n.nx + rvy * n.ny, rvx * -n.ny + rvy * n.nx};
}

// The background drag on a grain of mass m and moment of inertia I (damping.background, rate
// b [1/s]) towards the affine velocity field of the walls' motion,
// v_aff(y) = (0, v_b + (y - y_b) / H (v_t - v_b)): the force -b m (v - v_aff) and the torque
// -b I omega, as the amounts to subtract.
struct Drag {
  double fx, fy, torque;
};
[[gnu::always_inline]] inline Drag background_drag(double b, const Walls& w, double m, double I, double y, double vx,
                                                   double vy, double omega) {
  const double vaff = w.v_bottom + (y - w.y_bottom) / w.gap() * (w.v_top - w.v_bottom);
  return {b * m * vx, b * m * (vy - vaff), b * I * omega};
}

// The force of a pair on grain i [N/m] (on j: minus): fn n + ft t with t = (-n_y, n_x).
// The step loop adds exactly these expressions.
inline double pair_fx(double fn, double ft, const PairNormal& n) { return fn * n.nx + ft * -n.ny; }
inline double pair_fy(double fn, double ft, const PairNormal& n) { return fn * n.ny + ft * n.nx; }

// Grain-wall contacts: at most one wall per grain; per-grain results of compute_forces.
// Grains farther than the skin from both walls at the last rebuild hold zeros (no contact).
struct WallContacts {
  Column<double> fn_bottom, ft_bottom, overlap_bottom;
  Column<double> fn_top, ft_top, overlap_top;
};

// The wall contacts of the wall candidates (StepPlan::wall_grains), packed in the candidates'
// order: one 64-byte record each instead of eight per-grain arrays touched at a sparse 5 % of
// their rows (at 1e6 grains, eight cache misses per candidate and step). The records are the
// state only inside the step loop: verlet_forces packs them from the per-grain arrays
// (Grains::wall_spring_*, WallContacts) when they are not live, and writes them back after any
// step but one inside a batch (Finish::KickDrift); install_step_plan writes them back before it
// changes the candidates. Everything outside the step loop reads and writes the per-grain
// arrays only.
struct alignas(64) WallRecord {
  double spring_bottom, spring_top, overlap_bottom, overlap_top, fn_bottom, ft_bottom, fn_top, ft_top;
};
struct WallRecords {
  Column<WallRecord> rec;  // by wall candidate
  bool live = false;            // rec holds the state (the per-grain arrays are behind)
};

// How the step loop walks the list, derived from it at each rebuild (sim/neighbors.cpp).
// Grains are cut into tiles of `tile` consecutive rows, a fixed size that does not depend on
// the thread count. Each grain sums its forces in one fixed order: the pairs of its own tile
// (both grains inside) in list order, then the pairs shared with other tiles in list order,
// then its walls, then the background drag. Tiles are independent, so threads take whole
// tiles and any thread count adds the same numbers in the same order (docs/DETERMINISM.md).
struct StepPlan {
  std::size_t tile = 1;                      // grains per tile
  Column<std::int32_t> pair_start;      // tile t's pairs (i in t): [pair_start[t], pair_start[t+1])
  // Pairs whose grains lie in different tiles, listed under both tiles: entry 2k (the tile's
  // grain k is i of the pair) or 2k + 1 (it is j; so k < 2^30), by grain and, for each grain,
  // in list order; beside each entry the pair's slot in System::cross_force. Slots follow the
  // list order, so tile t's phase A writes slots [cross_slot_start[t], cross_slot_start[t + 1])
  // in turn.
  Column<std::int32_t> cross_start, cross, cross_slot, cross_slot_start;
  // The pairs inside a tile of each grain k: own[own_start[k] .. own_start[k + 1]) holds
  // first those in which k is j (entry 2q + 1, q the pair's offset in the tile's range
  // [pair_start[t], pair_start[t + 1])), then those in which it is i (entry 2q), each part in
  // list order: the order in which adding each pair to both grains in list order adds them.
  // Phase A sums each grain's forces in registers from these.
  Column<std::int32_t> own_start, own;
  // The same entries in 16 bits, which the step loop then reads instead (2 bytes per entry
  // less to stream: about 10 per grain and step), when every entry is below 2^16, i.e. every
  // tile has fewer than 2^15 pairs (a tile of 1024 grains has about 2500); own is then empty.
  // The entries and their order are the same, so either form gives the same bits.
  Column<std::uint16_t> own16;
  // Beside each shared-pair slot, the pair's offset in the range of its i's tile.
  Column<std::int32_t> cross_q;
  // The first tile whose phase A computes a pair of tile t (its i's tile; t itself if none
  // comes from an earlier tile): phase B of t may run once phase A of [first_a[t], t] has.
  Column<std::int32_t> first_a;
  // Grains within one skin of a wall (the only ones that can touch it before the next
  // rebuild), ascending; tile t's are [wall_start[t], wall_start[t+1]).
  Column<std::int32_t> wall_grains, wall_start;
  std::size_t tiles() const { return pair_start.empty() ? 0 : pair_start.size() - 1; }
};

// The skin criterion without reading the skin references at every step (16 bytes per grain
// and step from memory at large N). `bound` is an upper bound of every grain's displacement
// since the last rebuild [m]: a drift pass that only checks every grain's speed against
// `speed` [m/s] adds speed * dt to it, and the passes that do read x_ref, y_ref (once the bound
// comes near skin/2) make it exact again. So a rebuild happens at exactly the steps at which
// needs_rebuild() would ask for one (sim/neighbors.cpp, skin_after_drift).
struct SkinWatch {
  double bound = 0;  // >= max over grains of |x - x_ref| [m]
  double speed = 0;  // the drift passes report any grain faster than this [m/s]
};

struct System {
  Model model;
  Grains grains;
  Walls walls;
  PairList pairs;
  WallContacts wall;
  WallRecords wall_records;
  StepPlan plan;
  double mu = 0;                 // Coulomb coefficient in force now (protocol phase)
  std::int64_t step = 0;
  double time = 0;               // [s]
  // Neighbour bookkeeping: positions of grains and walls at the last rebuild (skin criterion).
  Column<double> x_ref, y_ref;
  double y_bottom_ref = 0, y_top_ref = 0;
  SkinWatch skin_watch;  // reset by every rebuild
  // r omega of every grain [m/s], for the pair kernel (written by kick_and_drift and by
  // compute_forces: one array gathered per pair instead of two).
  Column<double> r_omega;
  // The force on i (fx, fy) and the tangential force ft of each pair shared by two tiles (slot
  // k at 3k, 3k + 1, 3k + 2): phase A computes them, phase B adds them to both grains
  // (StepPlan::cross_slot). Phase B reads ft here, not in PairList::ft, which a step inside a
  // batch does not write (Finish::KickDrift).
  Column<double> cross_force;
  std::int64_t rebuilds = 0;
};

// Pair p's centre distance and unit normal at the current positions, bit for bit what the
// last force evaluation used (positions do not change between it and the end of a step).
inline PairNormal pair_normal(const System& s, std::size_t p) {
  const auto a = s.pairs.i[p], b = s.pairs.j[p];
  return unit_normal(periodic_dx(s.grains.x[a] - s.grains.x[b], s.walls.width), s.grains.y[a] - s.grains.y[b]);
}
// Pair p's force on grain i [N/m] at the current state.
inline double pair_fx(const System& s, std::size_t p) { return pair_fx(s.pairs.fn[p], s.pairs.ft[p], pair_normal(s, p)); }
inline double pair_fy(const System& s, std::size_t p) { return pair_fy(s.pairs.fn[p], s.pairs.ft[p], pair_normal(s, p)); }

// Dashpots of pair p: gamma = gamma0 + 2 zeta sqrt(k_n m_eff) (model.hpp).
inline double pair_gamma_n(const Model& m, const PairList& pl, std::size_t p) { return m.gamma_n0 + pl.crit[p]; }
inline double pair_gamma_t(const Model& m, const PairList& pl, std::size_t p) { return m.gamma_t0 + m.tfrac * pl.crit[p]; }

// Where the walls are at the end of one step [m].
struct WallTarget {
  double y_bottom, y_top;
};

// The wall state of the candidates between their records and the per-grain arrays
// (WallRecords): packing makes the records live; settling writes live records back, and
// does nothing if they are not live.
void pack_wall_records(System& s);
void settle_wall_records(System& s);

// The drift pass's view of s (sim/kicks.hpp) (its r_omega, x_ref and y_ref sized to the grains). It reads the
// skin references only when the watch's bound, plus one step at its speed, could pass skin/2
// (with 1 % to spare for the rounding of the positions).
inline DriftArrays drift_arrays(System& s) {
  Grains& g = s.grains;
  const double half_skin = 0.5 * s.model.skin;
  const SkinWatch& w = s.skin_watch;
  const bool check = w.bound + w.speed * s.model.dt > 0.99 * half_skin;
  return {g.x.data(),      g.y.data(),       g.vx.data(),     g.vy.data(),    g.omega.data(),
          g.fx.data(),     g.fy.data(),      g.torque.data(), g.mass.data(),  g.inertia.data(),
          g.radius.data(), s.r_omega.data(), s.x_ref.data(),  s.y_ref.data(), s.model.dt,
          s.walls.width,   half_skin * half_skin, 0.25 * half_skin * half_skin, w.speed * w.speed,
          check};
}

// Number of threads used by the step loop (1 without OpenMP). Results do not depend on it.
void set_threads(int n);
int threads();

}  // namespace gs
