#pragma once
// Immutable model parameters, resolved once from the configuration (config.hpp).
#include "sim/config.hpp"
#include "sim/material.hpp"

namespace gs {

// The contact law of a run (contact.law): sim/contact_law.hpp (linear, and linear_scaled: its
// stiffnesses times stiffness_scale(R*)) or sim/hertz_mindlin.hpp.
enum class ContactLawKind { Linear, LinearScaled, HertzMindlin };

struct Model {
  ContactLawKind law = ContactLawKind::Linear;
  double kn = 0;             // normal stiffness k_n [N/m per m] (Table I)
  double kt = 0;             // tangential stiffness k_s [N/m per m] (Table I)
  // Dashpots of a contact with effective mass m_eff [kg/m] and normal stiffness k (k_n, or
  // for linear_scaled k_n stiffness_scale(R*)):
  //   gamma_n = gamma_n0 + 2 zeta sqrt(k m_eff),  gamma_t = gamma_t0 + tfrac 2 zeta sqrt(k m_eff)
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
  // Hertz-Mindlin (sim/hertz_mindlin.hpp; docs/CONTACT_LAWS.md); unused by the linear law.
  double young_eff = 0;               // E* [Pa]
  double shear_eff = 0;               // G* [Pa]
  double hertz_eta = 0;               // restitution dashpot 2 eta sqrt(m* S_n)
};

// Damping ratio zeta that gives normal restitution e for the linear spring-dashpot with the
// normal force clamped at zero (no cohesion). See contact_law.hpp for the derivation.
double damping_ratio_for_restitution(double e);
// Restitution of the clamped linear spring-dashpot with damping ratio zeta (analytic).
double restitution_for_damping_ratio(double zeta);
// Duration of that collision: time from first touch until the normal force vanishes [s],
// for undamped angular frequency omega0 = sqrt(k_n/m_eff).
double contact_duration(double zeta, double omega0);

// Hertz-Mindlin with the Tsuji dashpot gamma_n = 2 eta sqrt(m* S_n(xi)) (sim/hertz_mindlin.hpp):
// the eta that gives normal restitution e for the clamped law, and the restitution of eta.
// Both are exact up to the integration of one dimensionless collision (sim/model.cpp).
double hertz_damping_for_restitution(double e);
double hertz_restitution_for_damping(double eta);
// Undamped Hertz collision: duration = kHertzDurationFactor (m*/K)^(2/5) v^(-1/5) with
// K = (4/3) E* sqrt(R*) (fn_el = K xi^(3/2)); the factor is 2 (5/4)^(2/5) Gamma(7/5)
// Gamma(1/2) / Gamma(9/10) = 3.2181 (sim/model.cpp).
double hertz_duration_factor();

Model make_model(const Config& c, double smallest_radius);

// The factor on k_n and k_s of a contact of effective radius r_eff [m]: size_scale (material.hpp)
// for linear_scaled, 1 for the other laws.
inline double stiffness_scale(const Model& m, double r_eff) {
  return m.law == ContactLawKind::LinearScaled ? size_scale(r_eff, m.mean_radius) : 1.0;
}

}  // namespace gs
