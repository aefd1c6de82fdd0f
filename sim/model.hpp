#pragma once
// Immutable model parameters, resolved once from the configuration (config.hpp).
#include "sim/config.hpp"

namespace gs {

struct Model {
  double kn = 0;             // normal stiffness k_n [N/m per m] (Table I)
  double kt = 0;             // tangential stiffness k_s [N/m per m] (Table I)
  // Dashpots of a contact with effective mass m_eff [kg/m]:
  //   gamma_n = gamma_n0 + 2 zeta sqrt(k_n m_eff),  gamma_t = gamma_t0 + tfrac 2 zeta sqrt(k_n m_eff)
  // so that mode "coefficient" sets gamma_*0 and mode "restitution" sets zeta (one restitution
  // coefficient for every pair of a polydisperse packing).
  double gamma_n0 = 0, gamma_t0 = 0;  // [kg/(m s)]
  double zeta = 0;                    // damping ratio of the normal oscillator
  double tfrac = 0;                   // gamma_t / gamma_n in mode restitution
  double background = 0;              // drag rate towards the affine velocity field [1/s]
  double dt = 0;                      // time step [s]
  double skin = 0;                    // Verlet skin [m]
  double mean_radius = 0;             // Rav [m]
  double density = 0;                 // [kg/m^3]
};

// Damping ratio zeta that gives normal restitution e for the linear spring-dashpot with the
// normal force clamped at zero (no cohesion). See contact_law.hpp for the derivation.
double damping_ratio_for_restitution(double e);
// Restitution of the clamped linear spring-dashpot with damping ratio zeta (analytic).
double restitution_for_damping_ratio(double zeta);
// Duration of that collision: time from first touch until the normal force vanishes [s],
// for undamped angular frequency omega0 = sqrt(k_n/m_eff).
double contact_duration(double zeta, double omega0);

Model make_model(const Config& c, double smallest_radius);

}  // namespace gs
