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
// the torque on each of the two grains is -r * ft (r its radius).
struct ContactForce {
  double fn;
  double ft;
};

// One time step of the law. `spring` is the contact's history: the tangential spring
// elongation along t [m]. In 2D the tangential direction is a scalar along t, so the spring
// turns with the contact by construction and needs no explicit rotation.
//   normal:     fn = max(0, kn xi - gamma_n vn)           (no cohesion: the dashpot cannot pull)
//   tangential: s += vt dt;  ft* = -kt s - gamma_t vt
//   Coulomb:    if |ft*| > mu fn: ft = mu fn sign(ft*), s = -ft / kt   (slip: the spring alone
//               carries the sliding force; the dashpot is idle while sliding)
// Out of contact (xi <= 0) the history is erased.
inline ContactForce linear_spring_dashpot(const ContactKinematics& c, const LinearLaw& law,
                                          const PairDashpots& d, double dt, double& spring) {
  if (c.overlap <= 0.0) {
    spring = 0.0;
    return {0.0, 0.0};
  }
  const double fn = std::fmax(0.0, law.kn * c.overlap - d.gamma_n * c.vn);
  spring += c.vt * dt;
  double ft = -law.kt * spring - d.gamma_t * c.vt;
  const double limit = law.mu * fn;
  if (std::fabs(ft) > limit) {
    ft = std::copysign(limit, ft);
    spring = -ft / law.kt;
  }
  return {fn, ft};
}

}  // namespace gs
