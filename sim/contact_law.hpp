#pragma once
// Linear spring-dashpot contact with a Coulomb limit on the tangential spring (Cundall &
// Strack), the law of Sec. II and Table I. One pure function used for grain-grain and
// grain-wall contacts alike; a Hertz-Mindlin law can sit beside it with the same signature.
#include <cmath>

namespace gs {

// Kinematics of one contact, from the pair loop. n points from j (or the wall) to i,
// t = (-n_y, n_x).
struct ContactKinematics {
  double overlap;  // xi = r_i + r_j - |x_i - x_j| [m], > 0 in contact
  double vn;       // relative velocity of the contact points along n [m/s] (> 0 separating)
  double vt;       // relative velocity of the contact points along t [m/s]
};

struct LinearLaw {
  double kn;       // [N/m per m]
  double kt;       // [N/m per m]
  double mu;       // Coulomb friction coefficient
};

struct PairDashpots {
  double gamma_n;  // [kg/(m s)]
  double gamma_t;  // [kg/(m s)]
};

// Force on grain i: fn along n (repulsive positive), ft along t. The force on j is opposite;
// the torque on each of the two grains is -r * ft (r its radius). `sliding`: the Coulomb
// limit truncated the trial tangential force.
struct ContactForce {
  double fn;
  double ft;
  bool sliding;
};

// The law at a given spring elongation, which it does not change: the one evaluation shared
// by every integrator. `spring` is the contact's history, the tangential spring elongation
// along t [m]; in 2D the tangential direction is a scalar along t, so the spring turns with
// the contact by construction and needs no explicit rotation.
//   normal:     fn = max(0, kn xi - gamma_n vn)           (no cohesion: the dashpot cannot pull)
//   tangential: ft* = -kt s - gamma_t vt
//   Coulomb:    if |ft*| > mu fn: ft = mu fn sign(ft*)    (sliding)
// Out of contact (xi <= 0) there is no force.
inline ContactForce contact_force(const ContactKinematics& c, const LinearLaw& law,
                                  const PairDashpots& d, double spring) {
  if (c.overlap <= 0.0) return {0.0, 0.0, false};
  const double fn = std::fmax(0.0, law.kn * c.overlap - d.gamma_n * c.vn);
  double ft = -law.kt * spring - d.gamma_t * c.vt;
  const double limit = law.mu * fn;
  const bool sliding = std::fabs(ft) > limit;
  if (sliding) ft = std::copysign(limit, ft);
  return {fn, ft, sliding};
}

// One velocity-Verlet time step of the law: the incremental spring update around
// contact_force (these operations, in this order, are what the checkpoint digests pin down).
//   s += vt dt, then the force at s; if sliding: s = -ft / kt (the spring alone carries the
//   sliding force; the dashpot is idle while sliding), computed as -ft * (1 / kt): the pair
//   kernel multiplies by the reciprocal it holds, since a division per pair would occupy the
//   divider that the normal's 1 / d and the sqrt already queue on.
// Out of contact (xi <= 0) the history is erased.
inline ContactForce linear_spring_dashpot(const ContactKinematics& c, const LinearLaw& law,
                                          const PairDashpots& d, double dt, double& spring) {
  if (c.overlap <= 0.0) {
    spring = 0.0;
    return {0.0, 0.0, false};
  }
  spring += c.vt * dt;
  const ContactForce f = contact_force(c, law, d, spring);
  if (f.sliding) spring = -f.ft * (1.0 / law.kt);
  return f;
}

// The same law in rate form, for the ODE integrators (sim/sundials_integrators.cpp), whose
// state holds the springs. The continuous limit of the incremental update above is: while
// sticking the spring follows ds/dt = vt; while sliding it is held within the Coulomb limit
// s_lim = -sign(ft) mu fn / kt, which moves with fn. Its rate is therefore projected:
//   Stick  (|ft*| <= mu fn):               ds/dt = vt
//   Load   (sliding, kt |s| < mu fn):      ds/dt = vt      (the dashpot tipped the trial force
//          over the limit while the spring is still inside it: the spring keeps loading, which
//          moves it towards the limit, since sliding here implies sign(ft) vt < 0)
//   Track  (sliding, spring at the limit): the spring stays on the moving limit,
//          ds/dt = d s_lim/dt = -sign(ft) mu (dfn/dt) / kt, while the contact keeps sliding.
//          With a tangential dashpot that is as long as vt points out of the limit (the trial
//          force -kt s_lim - gamma_t vt then exceeds mu fn); without one (gamma_t = 0) the
//          spring moves with vt whenever that keeps it within the limit:
//          ds/dt = -sign(ft) min(-sign(ft) vt, mu (dfn/dt) / kt). Both are the continuous
//          form of Verlet's "s += vt dt, then the Coulomb reset".
// Track needs the rate of the normal force, dfn/dt = -kn vn - gamma_n dvn/dt while the clamp
// is inactive (0 when fn = 0), hence the grains' accelerations: the caller evaluates it
// (sim/forces.cpp) after the forces are gathered.
// Verlet's limit differs in one place: when the dashpot tips a sticking contact over the limit
// (Load), Verlet puts the spring on the limit at once, a jump of gamma_t vt / kt; the rate form
// loads it there at the rate vt, over a time of order gamma_t / kt (docs/INTEGRATORS.md).
enum class SpringMode { Stick, Load, Track };

inline SpringMode spring_mode(const ContactForce& f, const LinearLaw& law, double spring) {
  if (!f.sliding) return SpringMode::Stick;
  // The spring's own force along the direction of sliding, -sign(ft) kt s, against mu fn.
  const double held = -std::copysign(law.kt, f.ft) * spring;
  return held < law.mu * f.fn ? SpringMode::Load : SpringMode::Track;
}

// ds/dt of a Track contact, from its vt [m/s], the normal-force rate fn_rate [N/(m s)] and
// the contact's tangential dashpot gamma_t.
inline double tracking_spring_rate(const ContactForce& f, const LinearLaw& law, double gamma_t, double vt,
                                   double fn_rate) {
  const double sigma = std::copysign(1.0, f.ft);
  const double limit_rate = law.mu * fn_rate / law.kt;  // of -sign(ft) s_lim
  if (gamma_t > 0.0 && sigma * vt < 0.0) return -sigma * limit_rate;
  return -sigma * std::fmin(-sigma * vt, limit_rate);
}

}  // namespace gs
