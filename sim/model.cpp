#include "sim/model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim/hertz_mindlin.hpp"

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

// Hertz with the Tsuji dashpot, head-on: m* xi'' = -fn, fn = max(0, K xi^(3/2) + gamma_n xi'),
// gamma_n = 2 eta sqrt(m* S_n), S_n = (3/2) K xi^(1/2). With k = K / m*, the length
// L = (v0^2 / k)^(2/5) and the time L / v0, X = xi / L obeys
//   X'' = -max(0, X^(3/2) + c X^(1/4) X'),  c = 2 eta sqrt(3/2),  X(0) = 0, X'(0) = 1,
// with no parameter left: the restitution e = -X'(end) depends on eta alone, not on the impact
// velocity nor on K and m* (Tsuji et al. 1992). The contact ends when the clamped force first
// vanishes with X' < 0; from then on the grains separate at constant speed. Fixed-step RK4
// (h = 1e-4 of a duration ~3.2) gives e to ~1e-6 (1e-3: 3e-6, 2e-5: 1e-7; the root of the
// start and the linear interpolation of the crossing limit the order).
double hertz_restitution_for_damping(double eta) {
  if (!(eta >= 0.0)) throw std::invalid_argument("Hertz damping must be >= 0");
  const double c = 2.0 * eta * std::sqrt(1.5);
  const auto force = [c](double x, double v) {
    if (x <= 0.0) return 0.0;
    return std::fmax(0.0, x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * v);
  };
  const auto unclamped = [c](double x, double v) {
    return x <= 0.0 ? -1.0 : x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * v;
  };
  const double h = 1e-4;
  double x = 0.0, v = 1.0;
  for (long k = 0; k < 10'000'000; ++k) {
    const double k1x = v, k1v = -force(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = -force(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = -force(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = -force(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (vn < 0.0 && unclamped(xn, vn) <= 0.0) {
      // Between the last positive force and this step: interpolate the zero of the force.
      const double f0 = unclamped(x, v), f1 = unclamped(xn, vn);
      const double w = f0 > 0.0 ? f0 / (f0 - f1) : 0.0;
      return -(v + w * (vn - v));
    }
    x = xn;
    v = vn;
  }
  throw std::runtime_error("hertz_restitution_for_damping: the collision did not end");
}

double hertz_damping_for_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 0.25;
  while (hertz_restitution_for_damping(hi) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e3) throw std::invalid_argument("restitution too small for the Hertz dashpot");
  }
  for (int k = 0; k < 60 && hi - lo > 1e-11 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution_for_damping(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Undamped: X'' = -X^(3/2) conserves X'^2/2 + (2/5) X^(5/2) = 1/2, so X_max = (5/4)^(2/5) and
// T = 2 int_0^Xmax dX / sqrt(1 - (4/5) X^(5/2)) = 2 X_max int_0^1 du / sqrt(1 - u^(5/2))
//   = 2 (5/4)^(2/5) Gamma(1 + 2/5) Gamma(1/2) / Gamma(2/5 + 1/2) = 3.2181;
// in time units L / v0 = k^(-2/5) v0^(-1/5). (Johnson, Contact Mechanics, 1985, Sec. 11.4:
// t = 2.87 (m*^2 / (R* E*^2 v))^(1/5) = 3.2181 (3/4)^(2/5) (...)^(1/5).)
double hertz_duration_factor() {
  return 2.0 * std::pow(1.25, 0.4) * std::tgamma(1.4) * std::sqrt(std::numbers::pi) / std::tgamma(0.9);
}

Model make_model(const Config& c, double smallest_radius) {
  Model m;
  if (c.contact.law == "hertz_mindlin") {
    m.law = ContactLawKind::HertzMindlin;
    const double young = young_modulus_of(c), nu = c.contact.poisson_ratio;
    m.young_eff = hertz_effective_young(young, nu);
    m.shear_eff = hertz_effective_shear(young, nu);
  } else if (c.contact.law == "linear_scaled") {
    m.law = ContactLawKind::LinearScaled;
  }
  m.kn = c.contact.normal_stiffness;
  m.kt = c.contact.tangential_stiffness;
  if (c.damping.mode == DampingMode::Restitution) {
    if (m.law == ContactLawKind::HertzMindlin) m.hertz_eta = hertz_damping_for_restitution(c.damping.restitution);
    else m.zeta = damping_ratio_for_restitution(c.damping.restitution);
    m.tfrac = c.damping.tangential_fraction;
  } else {
    m.gamma_n0 = c.damping.normal_coefficient;
    m.gamma_t0 = c.damping.tangential_coefficient;
  }
  m.background = c.damping.background;
  m.mean_radius = c.packing.mean_radius;
  m.density = c.packing.density;
  m.skin = c.neighbors.skin * c.packing.mean_radius;
  m.dt = time_step(c, smallest_radius);
  return m;
}

}  // namespace gs
