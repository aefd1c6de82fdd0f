// Neighbour search: a cell list over the periodic-in-x box between the walls gives the Verlet
// list of candidate pairs; history moves from the old list to the new one by a sorted merge.
#include "sim/neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "sim/kicks.hpp"
#include "sim/system.hpp"

namespace gs {

namespace {

struct CellGrid {
  int nx = 1, ny = 1;
  double cw = 0, ch = 0, y0 = 0;
  std::vector<std::int32_t> start;   // nx*ny + 1
  std::vector<std::int32_t> grains;  // grain rows, by cell, ascending within a cell

  int cell_x(double x) const { return std::clamp(static_cast<int>(x / cw), 0, nx - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>((y - y0) / ch), 0, ny - 1); }
};

CellGrid make_grid(const System& s, double cutoff) {
  CellGrid g;
  const auto& gr = s.grains;
  const double W = s.walls.width;
  const double H = std::max(s.walls.gap(), cutoff);
  g.nx = std::max(1, static_cast<int>(W / cutoff));
  g.ny = std::max(1, static_cast<int>(H / cutoff));
  g.cw = W / g.nx;
  g.ch = H / g.ny;
  g.y0 = s.walls.y_bottom;
  const std::size_t n = gr.size();
  std::vector<std::int32_t> cell(n);
  g.start.assign(static_cast<std::size_t>(g.nx) * g.ny + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    cell[k] = g.cell_x(gr.x[k]) + g.nx * g.cell_y(gr.y[k]);
    ++g.start[cell[k] + 1];
  }
  std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
  g.grains.resize(n);
  std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) g.grains[fill[cell[k]]++] = static_cast<std::int32_t>(k);
  return g;
}

// The distinct periodic x-offsets of the 3-cell stencil (fewer than 3 when nx < 3).
std::vector<int> stencil_x(int cx, int nx) {
  std::vector<int> c;
  for (int d = -1; d <= 1; ++d) {
    const int v = ((cx + d) % nx + nx) % nx;
    if (std::find(c.begin(), c.end(), v) == c.end()) c.push_back(v);
  }
  return c;
}

}  // namespace

void build_neighbors(System& s) {
  const auto& gr = s.grains;
  const std::size_t n = gr.size();
  const double r_max = n ? *std::max_element(gr.radius.begin(), gr.radius.end()) : 0.0;
  const double skin = s.model.skin;
  const CellGrid g = make_grid(s, 2.0 * r_max + skin);
  const double W = s.walls.width;

  PairList next;
  // About as many pairs as before (a rebuild moves few of them): no doubling of capacity.
  next.i.reserve(s.pairs.size() + s.pairs.size() / 16 + 64);
  next.j.reserve(next.i.capacity());
  std::vector<std::int32_t> partners;
  for (std::size_t a = 0; a < n; ++a) {
    partners.clear();
    const int cy = g.cell_y(gr.y[a]);
    for (int cx : stencil_x(g.cell_x(gr.x[a]), g.nx)) {
      for (int yy = std::max(0, cy - 1); yy <= std::min(g.ny - 1, cy + 1); ++yy) {
        const int c = cx + g.nx * yy;
        for (std::int32_t q = g.start[c]; q < g.start[c + 1]; ++q) {
          const std::int32_t b = g.grains[q];
          if (b <= static_cast<std::int32_t>(a)) continue;
          const double dx = periodic_dx(gr.x[a] - gr.x[b], W);
          const double dy = gr.y[a] - gr.y[b];
          const double cut = gr.radius[a] + gr.radius[b] + skin;
          if (dx * dx + dy * dy < cut * cut) partners.push_back(b);
        }
      }
    }
    std::sort(partners.begin(), partners.end());
    for (std::int32_t b : partners) {
      next.i.push_back(static_cast<std::int32_t>(a));
      next.j.push_back(b);
    }
  }

  // History: both lists are sorted by (i, j), so one merge carries every spring and current
  // contact force over. Every pair in contact is in both lists (no grain moved more than
  // skin/2), so nothing in force is lost; pairs apart start from zero, as on a restore.
  // Inside a batch the overlaps are stale (PairList::outputs_stale) and cannot tell which
  // pairs touch: then every matched pair carries its values over (the spring of a pair apart
  // is 0 already; fn, ft and overlap are rewritten before anything reads them).
  const std::size_t m = next.size();
  for (auto* v : {&next.spring, &next.fn, &next.ft, &next.overlap}) v->assign(m, 0.0);
  const PairList& old = s.pairs;
  next.outputs_stale = old.outputs_stale;
  for (std::size_t p = 0, q = 0; p < m && q < old.size();) {
    if (old.i[q] < next.i[p] || (old.i[q] == next.i[p] && old.j[q] < next.j[p])) {
      ++q;
    } else if (old.i[q] == next.i[p] && old.j[q] == next.j[p]) {
      if (old.outputs_stale || old.overlap[q] > 0.0) {
        next.spring[p] = old.spring[q];
        next.fn[p] = old.fn[q];
        next.ft[p] = old.ft[q];
        next.overlap[p] = old.overlap[q];
      }
      ++p;
      ++q;
    } else {
      ++p;
    }
  }

  // Dashpots: gamma = gamma0 + 2 zeta sqrt(k m_eff), m_eff = m_i m_j / (m_i + m_j), k the
  // pair's normal stiffness (k_n; linear_scaled: k_n 2 R* / Rav); the list keeps the
  // mass-dependent part (pair_gamma_n / pair_gamma_t add the constants).
  const Model& md = s.model;
  next.crit.resize(m);
  next.rsum.resize(m);
  for (std::size_t p = 0; p < m; ++p) {
    const double mi = gr.mass[next.i[p]], mj = gr.mass[next.j[p]];
    const double ri = gr.radius[next.i[p]], rj = gr.radius[next.j[p]];
    const double k = md.kn * stiffness_scale(md, ri * rj / (ri + rj));  // the linear law: k_n x 1, exactly
    next.crit[p] = 2.0 * md.zeta * std::sqrt(k * mi * mj / (mi + mj));
    next.rsum[p] = ri + rj;
  }

  s.pairs = std::move(next);
  install_step_plan(s, make_step_plan(s, tile_grains()));
  s.x_ref = gr.x;
  s.y_ref = gr.y;
  s.skin_watch.bound = 0;  // its speed stays: the grains are as fast as before the rebuild
  s.y_bottom_ref = s.walls.y_bottom;
  s.y_top_ref = s.walls.y_top;
  ++s.rebuilds;
}

namespace {

std::size_t tile_of(const StepPlan& plan, std::int32_t k) { return static_cast<std::size_t>(k) / plan.tile; }

// Pairs by tile of i: the list is sorted by i, so each tile's pairs are one range.
void plan_pair_ranges(StepPlan& plan, const PairList& pl, std::size_t tiles) {
  plan.pair_start.assign(tiles + 1, 0);
  for (std::size_t p = 0; p < pl.size(); ++p) ++plan.pair_start[tile_of(plan, pl.i[p]) + 1];
  std::partial_sum(plan.pair_start.begin(), plan.pair_start.end(), plan.pair_start.begin());
}

// Each grain's pairs inside its tile: first those in which it is j (entry 2q + 1, q the
// pair's offset in the tile's range), then its own run as i (entry 2q), both in pair order.
void plan_own_entries(StepPlan& plan, const PairList& pl, std::size_t n, std::size_t tiles) {
  const std::size_t m = pl.size();
  plan.own_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < m; ++p)
    if (tile_of(plan, pl.i[p]) == tile_of(plan, pl.j[p])) {
      ++plan.own_start[static_cast<std::size_t>(pl.i[p]) + 1];
      ++plan.own_start[static_cast<std::size_t>(pl.j[p]) + 1];
    }
  std::partial_sum(plan.own_start.begin(), plan.own_start.end(), plan.own_start.begin());
  // Entries 2q + 1 < 2^16 for every tile of fewer than 2^15 pairs: then 16 bits (own16), else
  // 32 (own); decided before filling, so the two forms never coexist (the build is the peak
  // of a restore's memory).
  std::int32_t most = 0;
  for (std::size_t t = 0; t < tiles; ++t) most = std::max(most, plan.pair_start[t + 1] - plan.pair_start[t]);
  const auto fill_own = [&](auto& own) {
    own.resize(static_cast<std::size_t>(plan.own_start.back()));
    std::vector<std::int32_t> at(plan.own_start.begin(), plan.own_start.end() - 1);
    // All pairs with j = k precede k's own run in the list, so one pass in pair order fills
    // each grain's entries j-side first.
    using Entry = typename std::decay_t<decltype(own)>::value_type;
    for (std::size_t p = 0; p < m; ++p) {
      const std::size_t t = tile_of(plan, pl.i[p]);
      if (t != tile_of(plan, pl.j[p])) continue;
      const std::int32_t q = static_cast<std::int32_t>(p) - plan.pair_start[t];
      own[static_cast<std::size_t>(at[static_cast<std::size_t>(pl.j[p])]++)] = static_cast<Entry>(2 * q + 1);
      own[static_cast<std::size_t>(at[static_cast<std::size_t>(pl.i[p])]++)] = static_cast<Entry>(2 * q);
    }
  };
  if (compact_plan_entries() && most <= (1 << 15))
    fill_own(plan.own16);
  else
    fill_own(plan.own);
}

// Cross pairs (j in a later tile than i), listed for both tiles (2k: the tile's grain k is
// the pair's i; 2k + 1: it is j) in pair order, each with its slot in System::cross_force and
// its offset in its i's tile; and the first tile whose phase A computes a pair of each tile.
void plan_cross_entries(StepPlan& plan, const PairList& pl, std::size_t tiles) {
  const std::size_t m = pl.size();
  plan.cross_start.assign(tiles + 1, 0);
  for (std::size_t p = 0; p < m; ++p)
    if (tile_of(plan, pl.i[p]) != tile_of(plan, pl.j[p])) {
      ++plan.cross_start[tile_of(plan, pl.i[p]) + 1];
      ++plan.cross_start[tile_of(plan, pl.j[p]) + 1];
    }
  std::partial_sum(plan.cross_start.begin(), plan.cross_start.end(), plan.cross_start.begin());
  plan.cross.resize(static_cast<std::size_t>(plan.cross_start.back()));
  plan.cross_slot.resize(plan.cross.size());
  plan.cross_slot_start.assign(tiles + 1, 0);
  std::vector<std::int32_t> fill(plan.cross_start.begin(), plan.cross_start.end() - 1);
  std::int32_t slot = 0;
  plan.first_a.resize(tiles);
  std::iota(plan.first_a.begin(), plan.first_a.end(), 0);
  for (std::size_t p = 0; p < m; ++p)
    if (tile_of(plan, pl.i[p]) != tile_of(plan, pl.j[p])) {
      const std::size_t ti = tile_of(plan, pl.i[p]), tj = tile_of(plan, pl.j[p]);
      const auto ei = static_cast<std::size_t>(fill[ti]++);
      const auto ej = static_cast<std::size_t>(fill[tj]++);
      plan.cross[ei] = 2 * pl.i[p];
      plan.cross[ej] = 2 * pl.j[p] + 1;
      plan.cross_slot[ei] = plan.cross_slot[ej] = slot++;
      plan.cross_q.push_back(static_cast<std::int32_t>(p) - plan.pair_start[ti]);
      ++plan.cross_slot_start[ti + 1];
      auto& first = plan.first_a[tj];
      first = std::min(first, static_cast<std::int32_t>(ti));
    }
  std::partial_sum(plan.cross_slot_start.begin(), plan.cross_slot_start.end(), plan.cross_slot_start.begin());
}

// Each tile's cross entries by grain (stable: pair order within a grain, the order of its
// sum), so that phase B walks the tile's grain rows forwards.
void sort_cross_entries_by_grain(StepPlan& plan, std::size_t tiles) {
  std::vector<std::pair<std::int32_t, std::int32_t>> entries;
  for (std::size_t t = 0; t < tiles; ++t) {
    const auto b = static_cast<std::size_t>(plan.cross_start[t]);
    const auto e = static_cast<std::size_t>(plan.cross_start[t + 1]);
    entries.clear();
    for (std::size_t q = b; q < e; ++q) entries.emplace_back(plan.cross[q], plan.cross_slot[q]);
    const auto by_grain = [](const auto& x, const auto& y) { return (x.first >> 1) < (y.first >> 1); };
    std::stable_sort(entries.begin(), entries.end(), by_grain);
    for (std::size_t q = b; q < e; ++q) std::tie(plan.cross[q], plan.cross_slot[q]) = entries[q - b];
  }
}

// Wall candidates: grains within one skin of a wall. Until the next rebuild no grain moves
// more than skin/2 and no wall more than skin/2 (advance's criterion), so no other grain can
// touch a wall.
void plan_wall_candidates(StepPlan& plan, const System& s, std::size_t tiles) {
  const Grains& gr = s.grains;
  const double skin = s.model.skin;
  plan.wall_start.assign(tiles + 1, 0);
  for (std::size_t k = 0; k < gr.size(); ++k) {
    const double r = gr.radius[k];
    if (gr.y[k] - s.walls.y_bottom - r < skin || s.walls.y_top - gr.y[k] - r < skin) {
      plan.wall_grains.push_back(static_cast<std::int32_t>(k));
      ++plan.wall_start[k / plan.tile + 1];
    }
  }
  std::partial_sum(plan.wall_start.begin(), plan.wall_start.end(), plan.wall_start.begin());
}

}  // namespace

StepPlan make_step_plan(const System& s, std::size_t tile) {
  const std::size_t n = s.grains.size();
  // Grain rows are int32 and the shared-pair entries 2k + 1 (StepPlan::cross).
  if (n >= (std::size_t{1} << 30))
    throw std::invalid_argument("the step plan takes fewer than 2^30 grains, not " + std::to_string(n));
  StepPlan plan;
  plan.tile = std::max<std::size_t>(1, tile);
  const std::size_t tiles = n == 0 ? 0 : (n + plan.tile - 1) / plan.tile;
  plan_pair_ranges(plan, s.pairs, tiles);
  plan_own_entries(plan, s.pairs, n, tiles);
  plan_cross_entries(plan, s.pairs, tiles);
  sort_cross_entries_by_grain(plan, tiles);
  plan_wall_candidates(plan, s, tiles);
  return plan;
}

void install_step_plan(System& s, StepPlan plan) {
  settle_wall_records(s);  // indexed by the candidates this plan replaces
  s.plan = std::move(plan);
  s.cross_force.assign(3 * s.plan.cross_q.size(), 0.0);
  // Grains that are no candidates touch no wall: their wall contacts are cleared (overlap 0).
  Grains& gr = s.grains;
  WallContacts& wc = s.wall;
  const std::size_t n = gr.size();
  for (auto* v : {&wc.fn_bottom, &wc.ft_bottom, &wc.overlap_bottom, &wc.fn_top, &wc.ft_top, &wc.overlap_top})
    if (v->size() != n) v->assign(n, 0.0);
  std::size_t next = 0;  // the candidates ascend
  const Column<std::int32_t>& cand = s.plan.wall_grains;
  for (std::size_t k = 0; k < n; ++k) {
    if (next < cand.size() && static_cast<std::size_t>(cand[next]) == k) {
      ++next;
      continue;
    }
    wc.fn_bottom[k] = wc.ft_bottom[k] = wc.overlap_bottom[k] = 0.0;
    wc.fn_top[k] = wc.ft_top[k] = wc.overlap_top[k] = 0.0;
    gr.wall_spring_bottom[k] = gr.wall_spring_top[k] = 0.0;
  }
}

std::size_t& tile_grains() {
  static std::size_t n = 1024;
  return n;
}

bool& compact_plan_entries() {
  static bool on = true;
  return on;
}

namespace {

// The skin criterion read off the skin references (DriftFlag bits of a pass that reads them),
// and the largest squared speed of a grain [m^2/s^2].
struct SkinFlags {
  unsigned flags;
  double speed2;
};
SkinFlags exact_skin_flags(const System& s) {
  const auto& gr = s.grains;
  const std::size_t n = gr.size();
  if (s.x_ref.size() != n) return {kDriftChecked | kDriftMoved, 0.0};
  const double half = 0.5 * s.model.skin, limit = half * half, near_limit = 0.25 * limit;
  bool moved = false, near = false;
  double v2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = periodic_dx(gr.x[k] - s.x_ref[k], s.walls.width);
    const double dy = gr.y[k] - s.y_ref[k];
    const double d2 = dx * dx + dy * dy;
    moved = moved || d2 > limit;
    near = near || d2 > near_limit;
    v2 = std::max(v2, gr.vx[k] * gr.vx[k] + gr.vy[k] * gr.vy[k]);
  }
  return {kDriftChecked | (moved ? kDriftMoved : 0u) | (near ? kDriftNear : 0u), v2};
}

}  // namespace

bool needs_rebuild(const System& s) { return (exact_skin_flags(s).flags & kDriftMoved) != 0; }

bool skin_after_drift(System& s, unsigned flags) {
  SkinWatch& w = s.skin_watch;
  const double half = 0.5 * s.model.skin;
  if ((flags & kDriftChecked) == 0) {
    // Every grain moved by at most dt * speed this step (no Fast): the bound grows by that.
    if ((flags & kDriftFast) == 0) {
      w.bound += w.speed * s.model.dt;
      return false;
    }
    // A grain faster than the watch allowed for: the exact criterion decides, and the watch's
    // speed becomes twice the fastest grain's (so that the next passes rarely find a faster one).
    const SkinFlags exact = exact_skin_flags(s);
    flags = exact.flags;
    w.speed = 2.0 * std::sqrt(exact.speed2);
  }
  if ((flags & kDriftMoved) != 0) return true;  // build_neighbors resets the watch
  w.bound = (flags & kDriftNear) != 0 ? half : 0.5 * half;
  return false;
}

bool walls_moved(const System& s) {
  const double half = 0.5 * s.model.skin;
  return std::fabs(s.walls.y_bottom - s.y_bottom_ref) > half || std::fabs(s.walls.y_top - s.y_top_ref) > half;
}

void set_history(System& s, const ContactHistory& h) {
  PairList& pl = s.pairs;
  for (auto* v : {&pl.spring, &pl.fn, &pl.ft, &pl.overlap}) std::fill(v->begin(), v->end(), 0.0);
  std::size_t q = 0;
  for (std::size_t p = 0; p < pl.size() && q < h.i.size(); ++p) {
    if (h.i[q] != pl.i[p] || h.j[q] != pl.j[p]) continue;
    pl.spring[p] = h.spring[q];
    pl.fn[p] = h.fn[q];
    pl.ft[p] = h.ft[q];
    pl.overlap[p] = h.overlap[q];  // h.nx, h.ny follow from the positions (pair_normal)
    ++q;
  }
  if (q != h.i.size())
    throw std::invalid_argument("contact " + std::to_string(q) + " (" + std::to_string(h.i[q]) + ", " +
                                std::to_string(h.j[q]) + ") is farther apart than the neighbour cutoff");
}

ContactHistory contact_history(const System& s) {
  ContactHistory h;
  const PairList& pl = s.pairs;
  for (std::size_t p = 0; p < pl.size(); ++p) {
    if (pl.overlap[p] > 0.0) {
      h.i.push_back(pl.i[p]);
      h.j.push_back(pl.j[p]);
      h.spring.push_back(pl.spring[p]);
      h.fn.push_back(pl.fn[p]);
      h.ft.push_back(pl.ft[p]);
      h.overlap.push_back(pl.overlap[p]);
      const PairNormal n = pair_normal(s, p);
      h.nx.push_back(n.nx);
      h.ny.push_back(n.ny);
    }
  }
  return h;
}

}  // namespace gs
