// Contact forces. Two phases so that threads never write the same memory and every sum runs
// in one fixed order: (1) each pair computes its own force (pure, parallel over pairs);
// (2) each grain gathers its pairs in list order, then its wall contact, then the background
// drag (parallel over grains). Any thread count gives the same bits.
//
// Two spring policies share every line of kinematics and the one law of contact_law.hpp:
// Verlet's incremental update (s += vt dt, Coulomb reset; compute_forces), and the held
// springs of the ODE integrators, which evaluate the law at the state's springs and return
// their rates instead (compute_forces_and_spring_rates). The policy is a template parameter,
// so the Verlet loop has no extra branch. So is the contact law (contact_law.hpp or
// hertz_mindlin.hpp): compute_forces dispatches on it once per call, and the linear path is the
// code it was before the law became a parameter. The ODE integrators take the linear law only.
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "sim/contact_law.hpp"
#include "sim/hertz_mindlin.hpp"
#include "sim/parallel.hpp"
#include "sim/system.hpp"

namespace gs {

namespace {

inline double minimum_image(double dx, double width) {
  if (dx > 0.5 * width) return dx - width;
  if (dx < -0.5 * width) return dx + width;
  return dx;
}

enum class Springs { Increment, Held };

template <class Law>
inline constexpr bool kLinear = std::is_same_v<Law, LinearLaw>;

template <class Law>
Law law_of(const System& s);
template <>
inline LinearLaw law_of<LinearLaw>(const System& s) {
  return {s.model.kn, s.model.kt, s.mu};
}
template <>
inline HertzMindlinLaw law_of<HertzMindlinLaw>(const System& s) {
  const Model& m = s.model;
  return {m.young_eff, m.shear_eff, s.mu, m.hertz_eta, m.gamma_n0, m.gamma_t0, m.tfrac};
}

// Phase 1: the force of pair p on its grain i, from the law in contact_law.hpp. Held: the
// spring is the ODE state's; its rate goes to r (Track pairs are finished in phase 3).
template <Springs kSprings, class Law>
inline void pair_force(System& s, std::size_t p, const Law& law, SpringRates* r) {
  const Grains& g = s.grains;
  PairList& pl = s.pairs;
  const std::int32_t a = pl.i[p], b = pl.j[p];
  const double dx = minimum_image(g.x[a] - g.x[b], s.walls.width);
  const double dy = g.y[a] - g.y[b];
  const double d2 = dx * dx + dy * dy;
  const double rsum = g.radius[a] + g.radius[b];
  if (d2 >= rsum * rsum) {  // apart: no force, history erased
    pl.spring[p] = 0.0;
    pl.fn[p] = pl.ft[p] = pl.fx[p] = pl.fy[p] = 0.0;
    pl.overlap[p] = rsum - std::sqrt(d2);
    if constexpr (kSprings == Springs::Held) {
      r->pair[p] = 0.0;
      r->pair_mode[p] = static_cast<std::uint8_t>(SpringMode::Stick);
    }
    return;
  }
  const double d = std::sqrt(d2);
  const double nx = dx / d, ny = dy / d;  // from j to i
  const double tx = -ny, ty = nx;
  // Relative velocity of the contact points: v_i - v_j - (r_i w_i + r_j w_j) t.
  const double spin = g.radius[a] * g.omega[a] + g.radius[b] * g.omega[b];
  const double rvx = g.vx[a] - g.vx[b] - spin * tx;
  const double rvy = g.vy[a] - g.vy[b] - spin * ty;
  const ContactKinematics k{rsum - d, rvx * nx + rvy * ny, rvx * tx + rvy * ty};
  const PairDashpots dash{pl.gamma_n[p], pl.gamma_t[p]};
  ContactForce f;
  if constexpr (!kLinear<Law>) {
    const double ma = g.mass[a], mb = g.mass[b];
    const ContactBodies bodies{g.radius[a] * g.radius[b] / rsum, ma * mb / (ma + mb), pl.overlap[p]};
    f = hertz_mindlin_step(k, law, bodies, s.model.dt, pl.spring[p]);
  } else if constexpr (kSprings == Springs::Increment) {
    f = linear_spring_dashpot(k, law, dash, s.model.dt, pl.spring[p]);
  } else {
    f = contact_force(k, law, dash, pl.spring[p]);
    r->pair[p] = k.vt;  // Track pairs: replaced in phase 3
    r->pair_mode[p] = static_cast<std::uint8_t>(spring_mode(f, law, pl.spring[p]));
  }
  pl.fn[p] = f.fn;
  pl.ft[p] = f.ft;
  pl.nx[p] = nx;
  pl.ny[p] = ny;
  pl.overlap[p] = k.overlap;
  pl.fx[p] = f.fn * nx + f.ft * tx;
  pl.fy[p] = f.fn * ny + f.ft * ty;
}

// A grain against a flat wall moving with velocity (0, vw). n = (0, side): +1 for the bottom
// wall (pushing up), -1 for the top. Same law, with the wall as an infinite mass.
// Held: vt, vn and the dashpots for the spring rate, which is vt unless the spring tracks the
// Coulomb limit; then it needs dfn/dt, known once the grain's acceleration is (forces()).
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
  const double crit = 2.0 * md.zeta * std::sqrt(md.kn * g.mass[k]);  // m_eff = m (wall: infinite)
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

template <Springs kSprings, class Law>
void forces(System& s, SpringRates* rates) {
  Grains& g = s.grains;
  PairList& pl = s.pairs;
  WallContacts& wc = s.wall;
  const Model& md = s.model;
  const Law law = law_of<Law>(s);
  const std::size_t m = pl.size(), n = g.size();
  for (auto* v : {&wc.fn_bottom, &wc.ft_bottom, &wc.overlap_bottom, &wc.fn_top, &wc.ft_top,
                  &wc.overlap_top})
    if (v->size() != n) v->assign(n, 0.0);
  if constexpr (kSprings == Springs::Held) {
    rates->pair.resize(m);
    rates->pair_mode.resize(m);
    rates->bottom.resize(n);
    rates->top.resize(n);
    rates->bottom_mode.resize(n);
    rates->top_mode.resize(n);
  }

  parallel_for(m, [&](std::size_t p) { pair_force<kSprings, Law>(s, p, law, rates); });

    const double yb = s.walls.y_bottom, yt = s.walls.y_top;
    const double vb = s.walls.v_bottom, vt = s.walls.v_top;
    const double H = s.walls.gap();
    parallel_for(n, [&](std::size_t k) {
      double fx = 0.0, fy = 0.0, tq = 0.0;
      const double r = g.radius[k];
      for (std::int32_t q = pl.start[k]; q < pl.start[k + 1]; ++q) {
        const std::int32_t e = pl.entry[q];
        const std::size_t p = static_cast<std::size_t>(e >> 1);
        if (e & 1) {  // this grain is j: opposite force
          fx -= pl.fx[p];
          fy -= pl.fy[p];
        } else {
          fx += pl.fx[p];
          fy += pl.fy[p];
        }
        tq -= r * pl.ft[p];  // torque -r ft on both grains of the pair
      }
      const WallResult bot = wall_force<kSprings>(s, k, g.y[k] - yb, vb, +1.0, g.wall_spring_bottom[k],
                                                       wc.overlap_bottom[k], law);
      const WallResult top = wall_force<kSprings>(s, k, yt - g.y[k], vt, -1.0, g.wall_spring_top[k],
                                                       wc.overlap_top[k], law);
      wc.fn_bottom[k] = bot.fn;
      wc.ft_bottom[k] = bot.ft;
      wc.overlap_bottom[k] = bot.overlap;
      wc.fn_top[k] = top.fn;
      wc.ft_top[k] = top.ft;
      wc.overlap_top[k] = top.overlap;
      fx += bot.fx + top.fx;
      fy += bot.fy + top.fy;
      tq += bot.torque + top.torque;
      if (md.background > 0.0) {
        // Drag towards the affine field of the walls' motion: v_aff = (0, vb + (y-yb)/H (vt-vb)).
        const double vaff = vb + (g.y[k] - yb) / H * (vt - vb);
        fx -= md.background * g.mass[k] * g.vx[k];
        fy -= md.background * g.mass[k] * (g.vy[k] - vaff);
        tq -= md.background * g.inertia[k] * g.omega[k];
      }
      g.fx[k] = fx;
      g.fy[k] = fy;
      g.torque[k] = tq;
      if constexpr (kSprings == Springs::Held) {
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
      }
    });

  if constexpr (kSprings == Springs::Held) {
    // Phase 3: pair springs that track the Coulomb limit, from the normal-force rate
    // dfn/dt = kn dxi/dt - gamma_n dvn/dt (fn > 0), with dxi/dt = -vn and, for n = (x_i - x_j)/d,
    // dvn/dt = a_rel . n + v_rel . dn/dt = a_rel . n + (v_rel . t)^2 / d.
    parallel_for(m, [&](std::size_t p) {
      if (rates->pair_mode[p] != static_cast<std::uint8_t>(SpringMode::Track)) return;
      double fn_rate = 0.0;
      if (pl.fn[p] > 0.0) {
        const std::int32_t a = pl.i[p], b = pl.j[p];
        const double nx = pl.nx[p], ny = pl.ny[p], tx = -ny, ty = nx;
        const double d = g.radius[a] + g.radius[b] - pl.overlap[p];
        const double dvx = g.vx[a] - g.vx[b], dvy = g.vy[a] - g.vy[b];
        const double dax = g.fx[a] / g.mass[a] - g.fx[b] / g.mass[b];
        const double day = g.fy[a] / g.mass[a] - g.fy[b] / g.mass[b];
        const double vn = dvx * nx + dvy * ny, vtc = dvx * tx + dvy * ty;
        const double dvn = dax * nx + day * ny + vtc * vtc / d;
        fn_rate = -md.kn * vn - pl.gamma_n[p] * dvn;
      }
      rates->pair[p] = tracking_spring_rate({pl.fn[p], pl.ft[p], true}, law, pl.gamma_t[p], rates->pair[p], fn_rate);
    });
  }
}

}  // namespace

void compute_forces(System& s) {
  if (s.model.law == ContactLawKind::HertzMindlin)
    forces<Springs::Increment, HertzMindlinLaw>(s, nullptr);
  else
    forces<Springs::Increment, LinearLaw>(s, nullptr);
}

// The rate form exists for the linear law only (config refuses the ODE integrators with
// contact.law = "hertz_mindlin": docs/CONTACT_LAWS.md).
void compute_forces_and_spring_rates(System& s, SpringRates& r) {
  if (s.model.law != ContactLawKind::Linear)
    throw std::invalid_argument("the ODE integrators support the linear contact law only");
  forces<Springs::Held, LinearLaw>(s, &r);
}

}  // namespace gs
