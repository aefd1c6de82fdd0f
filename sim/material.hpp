#pragma once
// Physics derived from the configured material and contact parameters: the contact duration
// t_c, the effective moduli of Hertz-Mindlin and the time step. Header-only, so that the
// configuration's checks (sim/config.cpp) and the model (sim/model.cpp) use one definition
// without the parameter table depending on the engine.
#include <cmath>
#include <numbers>

#include "sim/parameters.hpp"

namespace gs {

// Velocity Verlet is stable for dt < t_c / pi; a tenth of t_c also covers the tangential mode
// of disks, whose period is shorter by about sqrt(3 k_s / k_n) ~ 1.7. An explicit time.step
// must not exceed it (sim/config.cpp).
inline constexpr double kMaxStepOverContactTime = 0.1;

// Hertz-Mindlin's effective Young modulus E* = E / (2 (1 - nu^2)) of the run [Pa], E from
// contact.young_modulus or, with contact.match_overlap > 0, from equal normal stiffness with
// the linear law: S_n = 2 E* a = k_n with a = sqrt(R* xi_ref) = Rav sqrt(match_overlap / 2)
// for R* = Rav / 2, xi_ref = match_overlap Rav.
inline double effective_young_modulus(const Config& c) {
  const double nu = c.contact.poisson_ratio;
  if (c.contact.match_overlap <= 0.0) return c.contact.young_modulus / (2.0 * (1.0 - nu * nu));
  const double a = c.packing.mean_radius * std::sqrt(0.5 * c.contact.match_overlap);
  return c.contact.normal_stiffness / (2.0 * a);
}

// The Young modulus E that this gives [Pa].
inline double young_modulus_of(const Config& c) {
  const double nu = c.contact.poisson_ratio;
  return 2.0 * (1.0 - nu * nu) * effective_young_modulus(c);
}

// contact.law = "linear_scaled": the factor on k_n and k_s of a contact of effective radius
// r_eff [m] (R* = r_i r_j / (r_i + r_j) for two grains, r for a grain on a wall), 2 R* / Rav, so
// that two grains of radius Rav have Table I's stiffnesses.
inline double size_scale(double r_eff, double mean_radius) { return 2.0 * r_eff / mean_radius; }

// Undamped contact duration of two grains of radius r [s]: t_c = pi sqrt(m_eff / k_n) with
// m_eff = m / 2 and m = rho pi r^2 (mass per unit thickness). Damping only lengthens the
// contact, so this is the conservative duration.
// With contact.law = "linear_scaled" the two grains' stiffness is k_n 2 R* / Rav = k_n r / Rav
// (R* = r / 2). Of all contacts of a grain of radius r with a grain no smaller this is the
// shortest: for radii r and lambda r, lambda >= 1, m_eff / k = rho pi r Rav lambda (1 + lambda)
// / (2 k_n (1 + lambda^2)), which is least at lambda = 1 and tends to the same value as lambda
// -> infinity (the wall, R* = r, m_eff = m, is that limit); so the two smallest grains have the
// shortest contact, as for the linear law.
// With contact.law = "hertz_mindlin" the stiffness grows with the overlap, and t_c is that of
// the stiffness at the largest overlap a run accepts, xi = safety.max_overlap x r
// (docs/CONTACT_LAWS.md): pi sqrt(m_eff / S_n), S_n = 2 E* sqrt(R* xi), R* = r / 2.
inline double contact_time(const Config& c, double r) {
  const double m_eff = 0.5 * c.packing.density * std::numbers::pi * r * r;
  if (c.contact.law == "linear_scaled")
    return std::numbers::pi * std::sqrt(m_eff / (c.contact.normal_stiffness * r / c.packing.mean_radius));
  if (c.contact.law != "hertz_mindlin") return std::numbers::pi * std::sqrt(m_eff / c.contact.normal_stiffness);
  const double sn = 2.0 * effective_young_modulus(c) * r * std::sqrt(0.5 * c.safety.max_overlap);
  return std::numbers::pi * std::sqrt(m_eff / sn);
}

// The same for the two smallest grains the configuration allows, r_min = Rav (1 - delta).
inline double contact_time_min(const Config& c) {
  return contact_time(c, c.packing.mean_radius * (1.0 - c.packing.polydispersity));
}

// The time step [s]: time.step when set, else time.step_fraction x t_c of the two smallest
// grains of the packing (radius smallest_radius).
inline double time_step(const Config& c, double smallest_radius) {
  return c.time.step > 0.0 ? c.time.step : c.time.step_fraction * contact_time(c, smallest_radius);
}

}  // namespace gs
