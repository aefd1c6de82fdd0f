// Contact forces, in the fixed summation order of the step plan (system.hpp, StepPlan), so any
// thread count gives the same bits:
//   phase A (per tile): each pair of the tile computes its force (a branch-free loop over the
//     tile's pairs, which the compiler vectorises, into the tile's buffers), and each grain of
//     the tile sums its pairs inside the tile in list order, in registers;
//   phase B (per tile): the tile's grains add their pairs shared with other tiles (computed in
//     phase A) in list order, then their walls (wall candidates only), then the background drag;
//     in the step loop also the second half kick (and, inside a batch, the next first half
//     kick and drift).
// Each tile's phase B follows its phase A at once (parallel_tile_pipeline), the tile's data
// still in cache; threads take contiguous blocks of tiles.
// A listed pair that is apart adds exactly +0.0 (and keeps spring 0), which changes no sum.
//
// Two spring policies share the law of contact_law.hpp: Verlet's incremental update (s += vt
// dt, Coulomb reset; compute_forces, the kernels above), and the held springs of the ODE
// integrators, which evaluate the law at the state's springs and return their rates instead
// (compute_forces_and_spring_rates: the validation path, written for clarity, not speed).
// The contact law is a template parameter (contact_law.hpp or hertz_mindlin.hpp), dispatched
// once per call: the linear law has the vectorised pair kernel; the linear law with stiffnesses
// scaled by the contact's R* (linear_scaled) and Hertz-Mindlin have scalar ones with the same
// outputs. The ODE integrators take the linear law only.
#include "sim/forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "sim/contact_law.hpp"
#include "sim/hertz_mindlin.hpp"
#include "sim/kernel.hpp"
#include "sim/kicks.hpp"
#include "sim/neighbors.hpp"
#include "sim/parallel.hpp"
#include "sim/system.hpp"

namespace gs {

namespace {

enum class Springs { Increment, Held };

// A grain against a flat wall moving with velocity (0, vw). n = (0, side): +1 for the bottom
// wall (pushing up), -1 for the top. Same law, with the wall as an infinite mass.
// Held: vt, vn and the dashpots for the spring rate, which is vt unless the spring tracks the
// Coulomb limit; then it needs dfn/dt, known once the grain's acceleration is (forces_held()).
struct WallResult {
  double fn, ft, overlap, fx, fy, torque;
  double vt = 0.0, vn = 0.0, gamma_n = 0.0, gamma_t = 0.0;
  SpringMode mode = SpringMode::Stick;
};

template <Springs kSprings>
inline WallResult wall_force(const System& s, std::size_t k, double gap, double vw, double side,
                             double& spring, double /*previous_overlap*/, const LinearLaw& law) {
  const Grains& g = s.grains;
  const double r = g.radius[k];
  const double overlap = r - gap;
  if (overlap <= 0.0) {
    spring = 0.0;
    return {0, 0, overlap, 0, 0, 0};
  }
  const Model& md = s.model;
  const double ny = side, tx = -ny;  // n = (0, ny), t = (-ny, 0)
  const double rvx = g.vx[k] - r * g.omega[k] * tx;
  const double rvy = g.vy[k] - vw;
  const double crit = 2.0 * md.zeta * std::sqrt(law.kn * g.mass[k]);  // m_eff = m (wall: infinite)
  const PairDashpots d{md.gamma_n0 + crit, md.gamma_t0 + md.tfrac * crit};
  const ContactKinematics kin{overlap, rvy * ny, rvx * tx};
  if constexpr (kSprings == Springs::Increment) {
    const ContactForce f = linear_spring_dashpot(kin, law, d, md.dt, spring);
    return {f.fn, f.ft, overlap, f.ft * tx, f.fn * ny, -r * f.ft};
  } else {
    const ContactForce f = contact_force(kin, law, d, spring);
    return {f.fn, f.ft, overlap, f.ft * tx, f.fn * ny, -r * f.ft, kin.vt, kin.vn, d.gamma_n, d.gamma_t, spring_mode(f, law, spring)};
  }
}

// The linear law with its stiffnesses times 2 R* / Rav (linear_scaled; Verlet only): a wall's
// R* is the grain's radius, so the linear wall contact with k_n, k_s times 2 r / Rav (its
// dashpot follows from that k, wall_force above).
struct ScaledLinearLaw {
  LinearLaw reference;  // Table I's k_n, k_s: those of two grains of radius Rav
  double mean_radius;   // Rav [m]
  LinearLaw at(double r_eff) const {
    const double f = size_scale(r_eff, mean_radius);
    return {reference.kn * f, reference.kt * f, reference.mu};
  }
};

template <Springs kSprings>
inline WallResult wall_force(const System& s, std::size_t k, double gap, double vw, double side,
                             double& spring, double previous_overlap, const ScaledLinearLaw& law) {
  static_assert(kSprings == Springs::Increment, "linear_scaled has no rate form");
  return wall_force<kSprings>(s, k, gap, vw, side, spring, previous_overlap, law.at(s.grains.radius[k]));
}

// The same wall contact under Hertz-Mindlin (Verlet only): R* = r, m* = m (a flat wall of
// infinite mass), stiffnesses and dashpots from the overlap (hertz_mindlin.hpp).
template <Springs kSprings>
inline WallResult wall_force(const System& s, std::size_t k, double gap, double vw, double side,
                             double& spring, double previous_overlap, const HertzMindlinLaw& law) {
  static_assert(kSprings == Springs::Increment, "Hertz-Mindlin has no rate form");
  const Grains& g = s.grains;
  const double r = g.radius[k];
  const double overlap = r - gap;
  if (overlap <= 0.0) {
    spring = 0.0;
    return {0, 0, overlap, 0, 0, 0};
  }
  const double ny = side, tx = -ny;  // n = (0, ny), t = (-ny, 0)
  const double rvx = g.vx[k] - r * g.omega[k] * tx;
  const double rvy = g.vy[k] - vw;
  const ContactKinematics kin{overlap, rvy * ny, rvx * tx};
  const ContactForce f = hertz_mindlin_step(kin, law, {r, g.mass[k], previous_overlap}, s.model.dt, spring);
  return {f.fn, f.ft, overlap, f.ft * tx, f.fn * ny, -r * f.ft};
}

// ---------------------------------------------------------------------------------------------
// Verlet's kernels.

// The scalars of the pair kernel (the arrays are its parameters: GCC honours __restrict on
// parameters, which lets it vectorise the indexed loads).
struct PairLaw {
  double width, kn, kt, mu, dt, gamma_n0, gamma_t0, tfrac;
};

// The kernels are gs::Kernel (sim/kernel.hpp): one version per x86-64 level, the same bits.

// Pairs [p0, p1): kinematics, the law of contact_law.hpp (linear_spring_dashpot, written with
// selects instead of branches: the same operations in the same order for pairs in contact),
// the per-pair results, and the force on i and the tangential force into the tile's buffers.
template <bool kStoreForces>
[[gnu::always_inline]] inline void pair_chunk_body(const std::int32_t* __restrict I, const std::int32_t* __restrict J,
                          const double* __restrict X, const double* __restrict Y, const double* __restrict VX,
                          const double* __restrict VY, const double* __restrict RW, const double* __restrict RSUM,
                          const double* __restrict CRIT, double* __restrict SPRING, double* __restrict FN,
                          double* __restrict FT, double* __restrict OV, const PairLaw k, std::size_t p0, std::size_t p1,
                          double* __restrict bf, double* __restrict bft) {
  const double W = k.width;
  const double kn = k.kn, kt = k.kt, mu = k.mu, dt = k.dt, inv_kt = 1.0 / k.kt;
  const double gn0 = k.gamma_n0, gt0 = k.gamma_t0, tfrac = k.tfrac;
  const std::size_t len = p1 - p0;
  for (std::size_t q = 0; q < len; ++q) {
    const std::size_t p = p0 + q;
    const std::int32_t a = I[p], b = J[p];
    const PairNormal n = unit_normal(periodic_dx(X[a] - X[b], W), Y[a] - Y[b]);
    const ContactKinematics kin = pair_kinematics(n, RSUM[p], VX[a] - VX[b], VY[a] - VY[b], RW[a] + RW[b]);
    const double ov = kin.overlap, vn = kin.vn, vt = kin.vt;
    const double cr = CRIT[p];
    const double gn = gn0 + cr, gt = gt0 + tfrac * cr;
    // linear_spring_dashpot: s += vt dt; fn = max(0, kn xi - gn vn); ft* = -kt s - gt vt;
    // Coulomb: |ft*| > mu fn -> ft = mu fn sign(ft*), s = -ft (1 / kt). Apart: all zero.
    const bool touching = ov > 0.0;
    double s = SPRING[p] + vt * dt;
    double fn = kn * ov - gn * vn;
    fn = fn > 0.0 ? fn : 0.0;
    double ft = -kt * s - gt * vt;
    const double limit = mu * fn;
    const bool sliding = std::fabs(ft) > limit;
    ft = sliding ? std::copysign(limit, ft) : ft;
    s = sliding ? -ft * inv_kt : s;
    fn = touching ? fn : 0.0;
    ft = touching ? ft : 0.0;
    s = touching ? s : 0.0;
    SPRING[p] = s;
    if constexpr (kStoreForces) {
      OV[p] = ov;
      FN[p] = fn;
      FT[p] = ft;
    }
    bf[2 * q] = pair_fx(fn, ft, n);
    bf[2 * q + 1] = pair_fy(fn, ft, n);
    bft[q] = ft;
  }
}

// The two versions of the kernel: with the per-pair outputs fn and ft, and without (a step
// inside a batch, Finish::KickDrift). Two functions, not a run-time flag: a branch in the loop,
// even loop-invariant, kept GCC from vectorising it (the step ran at half speed).
using PairChunk = Kernel<&pair_chunk_body<true>>;
using PairChunkNoOutputs = Kernel<&pair_chunk_body<false>>;

// The scalar pair loop of the laws without a vectorised kernel, with the kernel's outputs:
// `contact(p, a, b, n)` is the law's time step on pair p (grains a = i, b = j, unit normal n
// from j to i), which updates the pair's history and returns its force and overlap. An apart
// pair's zero force may reach the buffers as -0.0, which changes no sum (x + -0.0 = x, and
// the sums never hold -0.0, starting from +0.0).
struct PairStep {
  ContactForce force;
  double overlap;
};

template <class Contact>
void pair_chunk_scalar(System& s, std::size_t p0, std::size_t p1, double* __restrict bf, double* __restrict bft,
                       Contact contact) {
  PairList& pl = s.pairs;
  for (std::size_t p = p0; p < p1; ++p) {
    const std::size_t q = p - p0;
    const PairNormal n = pair_normal(s, p);
    const PairStep r = contact(p, pl.i[p], pl.j[p], n);
    pl.fn[p] = r.force.fn;
    pl.ft[p] = r.force.ft;
    pl.overlap[p] = r.overlap;
    bf[2 * q] = pair_fx(r.force.fn, r.force.ft, n);
    bf[2 * q + 1] = pair_fy(r.force.fn, r.force.ft, n);
    bft[q] = r.force.ft;
  }
}

// Hertz-Mindlin: the law needs the pair's previous overlap, its R* and m* (hertz_mindlin.hpp).
// Apart pairs: no force, history erased.
void pair_chunk(System& s, const HertzMindlinLaw& law, std::size_t p0, std::size_t p1, double* __restrict bf,
                double* __restrict bft) {
  const Grains& g = s.grains;
  PairList& pl = s.pairs;
  pair_chunk_scalar(s, p0, p1, bf, bft, [&](std::size_t p, std::int32_t a, std::int32_t b, const PairNormal& n) {
    const double rsum = g.radius[a] + g.radius[b];
    if (!(n.d < rsum)) {
      pl.spring[p] = 0.0;
      return PairStep{{0.0, 0.0, false}, rsum - n.d};
    }
    const double spin = g.radius[a] * g.omega[a] + g.radius[b] * g.omega[b];
    const ContactKinematics k = pair_kinematics(n, rsum, g.vx[a] - g.vx[b], g.vy[a] - g.vy[b], spin);
    const double ma = g.mass[a], mb = g.mass[b];
    const ContactBodies bodies{g.radius[a] * g.radius[b] / rsum, ma * mb / (ma + mb), pl.overlap[p]};
    return PairStep{hertz_mindlin_step(k, law, bodies, s.model.dt, pl.spring[p]), k.overlap};
  });
}

// linear_scaled: linear_spring_dashpot with k_n, k_s times 2 R* / Rav and the dashpots of the
// pair list (whose crit uses the pair's k, sim/neighbors.cpp).
void pair_chunk(System& s, const ScaledLinearLaw& law, std::size_t p0, std::size_t p1, double* __restrict bf,
                double* __restrict bft) {
  const Grains& g = s.grains;
  PairList& pl = s.pairs;
  pair_chunk_scalar(s, p0, p1, bf, bft, [&](std::size_t p, std::int32_t a, std::int32_t b, const PairNormal& n) {
    const double ra = g.radius[a], rb = g.radius[b];
    const ContactKinematics k =
        pair_kinematics(n, pl.rsum[p], g.vx[a] - g.vx[b], g.vy[a] - g.vy[b], s.r_omega[a] + s.r_omega[b]);
    const PairDashpots d{pair_gamma_n(s.model, pl, p), pair_gamma_t(s.model, pl, p)};
    return PairStep{linear_spring_dashpot(k, law.at(ra * rb / (ra + rb)), d, s.model.dt, pl.spring[p]), k.overlap};
  });
}

// Each grain k of [k0, k1) sums the tile's buffered pair forces of its entries (StepPlan::own
// or own16: 2q + 1 where k is the pair's j, 2q where it is i) in registers and writes its
// force and torque once. A pair's (fx, fy) is one 16-byte vector: one load, one sign flip and
// one addition for both components, the same additions as two scalar ones.
using Vec2 = double __attribute__((vector_size(16)));
using Bits2 = std::uint64_t __attribute__((vector_size(16)));
constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
constexpr Bits2 kFlip[2] = {{0, 0}, {kSign, kSign}};  // by the entry's low bit: i, j

template <class Entry>
inline void grain_sums(const Entry* __restrict own, const std::int32_t* __restrict own_start,
                       const double* __restrict r, const double* __restrict bf, const double* __restrict bft,
                       double* __restrict fx, double* __restrict fy, double* __restrict tq, std::size_t k0,
                       std::size_t k1) {
  for (std::size_t k = k0; k < k1; ++k) {
    Vec2 a = {0.0, 0.0};
    double at = 0.0;
    const double rk = r[k];
    for (std::int32_t e = own_start[k]; e < own_start[k + 1]; ++e) {
      const auto q = static_cast<std::size_t>(own[e] >> 1);
      // Where k is the pair's j, the opposite force (a - b is a + (-b), bit for bit): the sign
      // bits flipped by an xor, not a branch, which the mix of i and j entries would mispredict.
      Bits2 f;
      std::memcpy(&f, bf + 2 * q, sizeof f);
      f ^= kFlip[own[e] & 1];
      Vec2 v;
      std::memcpy(&v, &f, sizeof v);
      a += v;
      at -= rk * bft[q];  // torque -r ft on both grains of the pair
    }
    fx[k] = a[0];
    fy[k] = a[1];
    tq[k] = at;
  }
}

// Phase A of tile t: its pairs' forces, and the sums over the pairs inside the tile.
// The kernel fills the tile's force buffers in one call; the pairs shared with a later tile
// copy theirs to their slots; then each grain of the tile sums in registers, in one loop, the
// pairs in which it is j and then those in which it is i (StepPlan::own, list order in each
// part): the additions of adding each pair to both grains in list order, without a store and
// reload of fx[j] per pair, and each grain's forces written once (no zeroing pass).
template <class Law>
void tile_pairs(System& s, const Law& law, const PairLaw& pair_law, std::size_t t, bool store_forces) {
  Grains& g = s.grains;
  const StepPlan& plan = s.plan;
  const std::size_t k0 = t * plan.tile, k1 = std::min(g.size(), k0 + plan.tile);
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  const double* __restrict r = g.radius.data();
  const std::int32_t* I = s.pairs.i.data();
  const std::int32_t* J = s.pairs.j.data();
  const auto pb = static_cast<std::size_t>(plan.pair_start[t]);
  const auto pe = static_cast<std::size_t>(plan.pair_start[t + 1]);
  const std::size_t np = pe - pb;
  // The tile's buffers: about 2.5 pairs per grain, 60 KiB for a tile of 1024 grains (in L2).
  thread_local Column<double> buffers;
  if (buffers.size() < 3 * np) buffers.resize(3 * np);
  double* __restrict bf = buffers.data();  // (fx, fy) of pair q at 2q, 2q + 1
  double* __restrict bft = bf + 2 * np;
  PairList& pl = s.pairs;
  if constexpr (std::is_same_v<Law, LinearLaw>) {
    (store_forces ? PairChunk::version() : PairChunkNoOutputs::version())(
        I, J, g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), s.r_omega.data(), pl.rsum.data(), pl.crit.data(),
        pl.spring.data(), pl.fn.data(), pl.ft.data(), pl.overlap.data(), pair_law, pb, pe, bf, bft);
  } else {
    pair_chunk(s, law, pb, pe, bf, bft);
  }
  // Pairs shared with a later tile: their forces wait for phase B.
  double* __restrict cross_force = s.cross_force.data();
  const std::int32_t* __restrict cross_q = plan.cross_q.data();
  const auto slot_end = static_cast<std::size_t>(plan.cross_slot_start[t + 1]);
  for (auto slot = static_cast<std::size_t>(plan.cross_slot_start[t]); slot < slot_end; ++slot) {
    const auto q = static_cast<std::size_t>(cross_q[slot]);
    cross_force[3 * slot] = bf[2 * q];
    cross_force[3 * slot + 1] = bf[2 * q + 1];
    cross_force[3 * slot + 2] = bft[q];
  }
  if (plan.own16.empty())
    grain_sums(plan.own.data(), plan.own_start.data(), r, bf, bft, fx, fy, tq, k0, k1);
  else
    grain_sums(plan.own16.data(), plan.own_start.data(), r, bf, bft, fx, fy, tq, k0, k1);
}

// How many wall candidates ahead phase B asks for their cache lines.
constexpr std::int32_t kWallPrefetch = 8;

// Phase B of tile t: shared pairs, walls, background drag, then what `finish` asks for (the
// second half kick, or that and the next step's first half kick and drift). Reads only the
// tile's own grains and the pair slots of phase A, so moving the tile's grains here is safe.
// Returns the drift pass's DriftFlag bits (KickDrift), else 0.
template <class Law>
unsigned tile_finish(System& s, const Law& law, std::size_t t, Finish finish) {
  Grains& g = s.grains;
  const StepPlan& plan = s.plan;
  const Model& md = s.model;
  WallRecord* __restrict wr = s.wall_records.rec.data();
  const std::size_t k0 = t * plan.tile, k1 = std::min(g.size(), k0 + plan.tile);
  for (std::int32_t q = plan.cross_start[t]; q < plan.cross_start[t + 1]; ++q) {
    const std::int32_t e = plan.cross[static_cast<std::size_t>(q)];
    const auto k = static_cast<std::size_t>(e >> 1);
    // The force phase A's kernel computed (pair_fx, pair_fy of the pair).
    const auto slot = static_cast<std::size_t>(plan.cross_slot[static_cast<std::size_t>(q)]);
    const double fx = s.cross_force[3 * slot], fy = s.cross_force[3 * slot + 1], ft = s.cross_force[3 * slot + 2];
    if (e & 1) {  // this grain is j: opposite force
      g.fx[k] -= fx;
      g.fy[k] -= fy;
    } else {
      g.fx[k] += fx;
      g.fy[k] += fy;
    }
    g.torque[k] -= g.radius[k] * ft;
  }
  const double yb = s.walls.y_bottom, yt = s.walls.y_top;
  const double vb = s.walls.v_bottom, vt = s.walls.v_top;
  const std::int32_t wall_end = plan.wall_start[t + 1];
  for (std::int32_t q = plan.wall_start[t]; q < wall_end; ++q) {
    const auto k = static_cast<std::size_t>(plan.wall_grains[static_cast<std::size_t>(q)]);
    // The candidates are a sparse 5 % of the grain rows: at 1e6 grains their lines come from
    // memory, unannounced to the hardware prefetcher (their wall records are one stream).
    // Ask for the lines of the candidate kPrefetch ahead.
    if (q + kWallPrefetch < wall_end) {
      const auto f = static_cast<std::size_t>(plan.wall_grains[static_cast<std::size_t>(q + kWallPrefetch)]);
      for (const double* a : {g.vx.data(), g.vy.data(), g.omega.data(), g.y.data(), g.radius.data(), g.mass.data(),
                              g.fx.data(), g.fy.data(), g.torque.data()})
        __builtin_prefetch(a + f);
    }
    WallRecord& w = wr[static_cast<std::size_t>(q)];
    const WallResult bot = wall_force<Springs::Increment>(s, k, g.y[k] - yb, vb, +1.0, w.spring_bottom, w.overlap_bottom, law);
    const WallResult top = wall_force<Springs::Increment>(s, k, yt - g.y[k], vt, -1.0, w.spring_top, w.overlap_top, law);
    w.fn_bottom = bot.fn;
    w.ft_bottom = bot.ft;
    w.overlap_bottom = bot.overlap;
    w.fn_top = top.fn;
    w.ft_top = top.ft;
    w.overlap_top = top.overlap;
    g.fx[k] += bot.fx + top.fx;
    g.fy[k] += bot.fy + top.fy;
    g.torque[k] += bot.torque + top.torque;
  }
  if (md.background > 0.0) {
    for (std::size_t k = k0; k < k1; ++k) {
      const Drag drag = background_drag(md.background, s.walls, g.mass[k], g.inertia[k], g.y[k], g.vx[k], g.vy[k], g.omega[k]);
      g.fx[k] -= drag.fx;
      g.fy[k] -= drag.fy;
      g.torque[k] -= drag.torque;
    }
  }
  if (finish == Finish::HalfKick)
    half_kick(g.vx.data(), g.vy.data(), g.omega.data(), g.fx.data(), g.fy.data(), g.torque.data(), g.mass.data(),
              g.inertia.data(), k0, k1, 0.5 * md.dt);
  if (finish != Finish::KickDrift) return 0;
  return kick_kick_drift(drift_arrays(s), k0, k1);
}

// ---------------------------------------------------------------------------------------------
// The held-spring path of the ODE integrators: each pair's law in parallel (own slots only),
// then one serial scatter in list order, then walls and drag per grain, then the rates.

inline void pair_force_held(System& s, std::size_t p, const LinearLaw& law, SpringRates* r) {
  const Grains& g = s.grains;
  PairList& pl = s.pairs;
  const std::int32_t a = pl.i[p], b = pl.j[p];
  const PairNormal n = pair_normal(s, p);
  const double d = n.d;  // n from j to i
  const double rsum = g.radius[a] + g.radius[b];
  if (!(d < rsum)) {  // apart: no force, history erased
    pl.spring[p] = 0.0;
    pl.fn[p] = pl.ft[p] = 0.0;
    pl.overlap[p] = rsum - d;
    r->pair[p] = 0.0;
    r->pair_mode[p] = static_cast<std::uint8_t>(SpringMode::Stick);
    return;
  }
  const double spin = g.radius[a] * g.omega[a] + g.radius[b] * g.omega[b];
  const ContactKinematics k = pair_kinematics(n, rsum, g.vx[a] - g.vx[b], g.vy[a] - g.vy[b], spin);
  const PairDashpots dash{pair_gamma_n(s.model, pl, p), pair_gamma_t(s.model, pl, p)};
  const ContactForce f = contact_force(k, law, dash, pl.spring[p]);
  r->pair[p] = k.vt;  // Track pairs: replaced in phase 3
  r->pair_mode[p] = static_cast<std::uint8_t>(spring_mode(f, law, pl.spring[p]));
  pl.fn[p] = f.fn;
  pl.ft[p] = f.ft;
  pl.overlap[p] = k.overlap;
}

void forces_held(System& s, SpringRates* rates) {
  Grains& g = s.grains;
  PairList& pl = s.pairs;
  WallContacts& wc = s.wall;
  const Model& md = s.model;
  const LinearLaw law{md.kn, md.kt, s.mu};
  const std::size_t m = pl.size(), n = g.size();
  for (auto* v : {&wc.fn_bottom, &wc.ft_bottom, &wc.overlap_bottom, &wc.fn_top, &wc.ft_top, &wc.overlap_top})
    if (v->size() != n) v->assign(n, 0.0);
  rates->pair.resize(m);
  rates->pair_mode.resize(m);
  rates->bottom.resize(n);
  rates->top.resize(n);
  rates->bottom_mode.resize(n);
  rates->top_mode.resize(n);

  parallel_for(m, [&](std::size_t p) { pair_force_held(s, p, law, rates); });
  std::fill(g.fx.begin(), g.fx.end(), 0.0);
  std::fill(g.fy.begin(), g.fy.end(), 0.0);
  std::fill(g.torque.begin(), g.torque.end(), 0.0);
  for (std::size_t p = 0; p < m; ++p) {
    if (!(pl.overlap[p] > 0.0)) continue;  // apart: adds nothing
    const std::int32_t a = pl.i[p], b = pl.j[p];
    const PairNormal nv = pair_normal(s, p);
    const double fx = pair_fx(pl.fn[p], pl.ft[p], nv), fy = pair_fy(pl.fn[p], pl.ft[p], nv);
    g.fx[a] += fx;
    g.fy[a] += fy;
    g.torque[a] -= g.radius[a] * pl.ft[p];
    g.fx[b] -= fx;
    g.fy[b] -= fy;
    g.torque[b] -= g.radius[b] * pl.ft[p];
  }

  const double yb = s.walls.y_bottom, yt = s.walls.y_top;
  const double vb = s.walls.v_bottom, vt = s.walls.v_top;
  parallel_for(n, [&](std::size_t k) {
    const WallResult bot = wall_force<Springs::Held>(s, k, g.y[k] - yb, vb, +1.0, g.wall_spring_bottom[k],
                                                     wc.overlap_bottom[k], law);
    const WallResult top = wall_force<Springs::Held>(s, k, yt - g.y[k], vt, -1.0, g.wall_spring_top[k],
                                                     wc.overlap_top[k], law);
    wc.fn_bottom[k] = bot.fn;
    wc.ft_bottom[k] = bot.ft;
    wc.overlap_bottom[k] = bot.overlap;
    wc.fn_top[k] = top.fn;
    wc.ft_top[k] = top.ft;
    wc.overlap_top[k] = top.overlap;
    double fx = g.fx[k] + (bot.fx + top.fx);
    double fy = g.fy[k] + (bot.fy + top.fy);
    double tq = g.torque[k] + (bot.torque + top.torque);
    if (md.background > 0.0) {
      const Drag drag = background_drag(md.background, s.walls, g.mass[k], g.inertia[k], g.y[k], g.vx[k], g.vy[k], g.omega[k]);
      fx -= drag.fx;
      fy -= drag.fy;
      tq -= drag.torque;
    }
    g.fx[k] = fx;
    g.fy[k] = fy;
    g.torque[k] = tq;
    // Wall springs that track the Coulomb limit: n = (0, side), the wall moves at constant
    // velocity, so dvn/dt = a_y side and dfn/dt = -kn vn - gamma_n a_y side (fn > 0).
    const double ay = fy / g.mass[k];
    const auto rate = [&](const WallResult& w, double side) {
      if (w.mode != SpringMode::Track) return w.vt;
      const double fn_rate = w.fn > 0.0 ? -md.kn * w.vn - w.gamma_n * ay * side : 0.0;
      return tracking_spring_rate({w.fn, w.ft, true}, law, w.gamma_t, w.vt, fn_rate);
    };
    rates->bottom[k] = rate(bot, +1.0);
    rates->top[k] = rate(top, -1.0);
    rates->bottom_mode[k] = static_cast<std::uint8_t>(bot.mode);
    rates->top_mode[k] = static_cast<std::uint8_t>(top.mode);
  });

  // Phase 3: pair springs that track the Coulomb limit, from the normal-force rate
  // dfn/dt = kn dxi/dt - gamma_n dvn/dt (fn > 0), with dxi/dt = -vn and, for n = (x_i - x_j)/d,
  // dvn/dt = a_rel . n + v_rel . dn/dt = a_rel . n + (v_rel . t)^2 / d.
  parallel_for(m, [&](std::size_t p) {
    if (rates->pair_mode[p] != static_cast<std::uint8_t>(SpringMode::Track)) return;
    double fn_rate = 0.0;
    if (pl.fn[p] > 0.0) {
      const std::int32_t a = pl.i[p], b = pl.j[p];
      const PairNormal nv = pair_normal(s, p);
      const double nx = nv.nx, ny = nv.ny, tx = -ny, ty = nx;
      const double d = nv.d;
      const double dvx = g.vx[a] - g.vx[b], dvy = g.vy[a] - g.vy[b];
      const double dax = g.fx[a] / g.mass[a] - g.fx[b] / g.mass[b];
      const double day = g.fy[a] / g.mass[a] - g.fy[b] / g.mass[b];
      const double vn = dvx * nx + dvy * ny, vtc = dvx * tx + dvy * ty;
      const double dvn = dax * nx + day * ny + vtc * vtc / d;
      fn_rate = -md.kn * vn - pair_gamma_n(md, pl, p) * dvn;
    }
    rates->pair[p] = tracking_spring_rate({pl.fn[p], pl.ft[p], true}, law, pair_gamma_t(md, pl, p), rates->pair[p], fn_rate);
  });
}

template <class Law>
bool verlet_forces_with(System& s, const Law& law, Finish finish) {
  const Model& md = s.model;
  const PairLaw pair_law{s.walls.width, md.kn, md.kt, s.mu, md.dt, md.gamma_n0, md.gamma_t0, md.tfrac};
  const std::size_t tiles = s.plan.tiles(), n = s.grains.size();
  const bool store_forces = finish != Finish::KickDrift;
  if (!s.wall_records.live) pack_wall_records(s);
  // The linear kernel of a step inside a batch leaves fn, ft and the overlap as they were.
  s.pairs.outputs_stale = !store_forces && std::is_same_v<Law, LinearLaw>;
  // Phase B of a tile needs phase A of the tiles that compute its pairs (its own and earlier
  // ones: a pair belongs to its i's tile, j > i), and phase A of a tile reads only grains of
  // that tile and later ones (the j of its pairs), which no earlier tile's phase B moves. So
  // each tile's phase B can follow its phase A at once, while the tile's grains are in cache.
  std::vector<unsigned> flags(tiles, 0);
  parallel_tile_pipeline(
      tiles, n, s.plan.first_a, [&](std::size_t t) { tile_pairs(s, law, pair_law, t, store_forces); },
      [&](std::size_t t) { flags[t] = tile_finish(s, law, t, finish); });
  if (finish != Finish::KickDrift) {
    settle_wall_records(s);
    return false;
  }
  return skin_after_drift(s, std::accumulate(flags.begin(), flags.end(), 0u, std::bit_or<>()));
}

}  // namespace

bool verlet_forces(System& s, Finish finish) {
  const Model& m = s.model;
  if (finish == Finish::KickDrift && (s.x_ref.size() != s.grains.size() || s.r_omega.size() != s.grains.size()))
    throw std::logic_error("verlet_forces: KickDrift needs a built neighbour list and r_omega (advance_steps)");
  if (m.law == ContactLawKind::HertzMindlin)
    return verlet_forces_with(s, HertzMindlinLaw{m.young_eff, m.shear_eff, s.mu, m.hertz_eta, m.gamma_n0, m.gamma_t0, m.tfrac}, finish);
  if (m.law == ContactLawKind::LinearScaled)
    return verlet_forces_with(s, ScaledLinearLaw{{m.kn, m.kt, s.mu}, m.mean_radius}, finish);
  return verlet_forces_with(s, LinearLaw{m.kn, m.kt, s.mu}, finish);
}

void compute_forces(System& s) {
  const Grains& g = s.grains;
  s.r_omega.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) s.r_omega[k] = g.radius[k] * g.omega[k];
  verlet_forces(s, Finish::None);
}

// The rate form exists for the linear law only (config refuses the ODE integrators with
// contact.law = "linear_scaled" or "hertz_mindlin": docs/CONTACT_LAWS.md).
void compute_forces_and_spring_rates(System& s, SpringRates& r) {
  if (s.model.law != ContactLawKind::Linear)
    throw std::invalid_argument("the ODE integrators support the linear contact law only");
  forces_held(s, &r);
}

}  // namespace gs
