#include "sim/model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gs {

// Clamped linear spring-dashpot collision, overlap xi(t) with xi(0)=0, xi'(0)=v0 > 0:
// while the force m_eff (w0^2 xi + 2 zeta w0 xi') is positive, xi = (v0/wd) e^{-b t} sin(wd t)
// with b = zeta w0, wd = w0 sqrt(1-zeta^2). The force vanishes first at wd t* = theta,
//   (w0^2 - 2 b^2) sin(theta) + 2 b wd cos(theta) = 0  =>  theta = atan2(2 b wd, 2 b^2 - w0^2),
// and from then on the clamped force stays zero, so the grains leave with xi'(t*):
//   e = -xi'(t*)/v0 = e^{-b t*} ((b/wd) sin(theta) - cos(theta)).
// (Schwager & Poeschel, Phys. Rev. E 78, 051304 (2008).) For zeta = 0: theta = pi, e = 1.
static double theta_of(double zeta) {
  const double wd = std::sqrt(1.0 - zeta * zeta);
  return std::atan2(2.0 * zeta * wd, 2.0 * zeta * zeta - 1.0);
}

double restitution_for_damping_ratio(double zeta) {
  if (!(zeta >= 0.0 && zeta < 1.0)) throw std::invalid_argument("damping ratio must be in [0, 1)");
  const double wd = std::sqrt(1.0 - zeta * zeta);
  const double theta = theta_of(zeta);
  const double tstar = theta / wd;  // in units of 1/w0
  return std::exp(-zeta * tstar) * ((zeta / wd) * std::sin(theta) - std::cos(theta));
}

double contact_duration(double zeta, double omega0) {
  return theta_of(zeta) / (omega0 * std::sqrt(1.0 - zeta * zeta));
}

double damping_ratio_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  // e(zeta) decreases monotonically on [0, 1): bisection to machine precision.
  double lo = 0.0, hi = 0.999999;
  if (restitution_for_damping_ratio(hi) > e)
    throw std::invalid_argument("restitution too small for an underdamped contact");
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Model make_model(const Config& c, double smallest_radius) {
  Model m;
  m.kn = c.contact.normal_stiffness;
  m.kt = c.contact.tangential_stiffness;
  if (c.damping.mode == DampingMode::Restitution) {
    m.zeta = damping_ratio_for_restitution(c.damping.restitution);
    m.tfrac = c.damping.tangential_fraction;
  } else {
    m.gamma_n0 = c.damping.normal_coefficient;
    m.gamma_t0 = c.damping.tangential_coefficient;
  }
  m.background = c.damping.background;
  m.mean_radius = c.packing.mean_radius;
  m.density = c.packing.density;
  m.skin = c.neighbors.skin * c.packing.mean_radius;
  // dt: a fraction of the undamped contact duration of the two smallest grains,
  // t_c = pi sqrt(m_eff / k_n) with m_eff = m_min / 2.
  const double m_min = c.packing.density * std::numbers::pi * smallest_radius * smallest_radius;
  const double tc = std::numbers::pi * std::sqrt(0.5 * m_min / m.kn);
  m.dt = c.time.step > 0.0 ? c.time.step : c.time.step_fraction * tc;
  return m;
}

}  // namespace gs
