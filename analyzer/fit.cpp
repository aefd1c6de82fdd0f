#include "analyzer/fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

// The points a fit uses: finite y and x, positive weight.
struct Points {
  std::vector<double> x, y, w;
};
Points usable(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  Points p;
  for (std::size_t k = 0; k < std::min(x.size(), y.size()); ++k) {
    const double wk = w.empty() ? 1.0 : (k < w.size() ? w[k] : 0.0);
    if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || !(wk > 0) || !std::isfinite(wk)) continue;
    p.x.push_back(x[k]);
    p.y.push_back(y[k]);
    p.w.push_back(wk);
  }
  return p;
}

// Weighted residuals r = sqrt(w) (y - f) and Jacobian J = sqrt(w) df/dparams.
double evaluate(const FitModel& model, const Points& pts, const Eigen::VectorXd& params,
                Eigen::VectorXd& r, Eigen::MatrixXd& jac) {
  const auto n = static_cast<Eigen::Index>(pts.x.size());
  r.resize(n);
  jac.resize(n, params.size());
  Eigen::VectorXd grad(params.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    double f = 0;
    grad.setZero();
    model(params, pts.x[k], f, grad);
    const double s = std::sqrt(pts.w[k]);
    r(k) = s * (pts.y[k] - f);
    jac.row(k) = s * grad.transpose();
  }
  return r.squaredNorm();
}

// Wraps an angle into (-half, half].
double wrap(double angle, double half) {
  const double period = 2 * half;
  double a = std::fmod(angle + half, period);
  if (a <= 0) a += period;
  return a - half;
}

// Exact weighted linear fit y = c + A cos(2 phi) + B sin(2 phi) (with_offset) or
// y = A cos 2phi + B sin 2phi: the p = 2 start of both laws.
Eigen::Vector3d harmonic_start(const Points& pts, bool with_offset) {
  const auto n = static_cast<Eigen::Index>(pts.x.size());
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double s = std::sqrt(pts.w[k]);
    a(k, 0) = with_offset ? s : 0.0;
    a(k, 1) = s * std::cos(2 * pts.x[k]);
    a(k, 2) = s * std::sin(2 * pts.x[k]);
    b(k) = s * pts.y[k];
  }
  if (!with_offset) {
    Eigen::MatrixXd a2 = a.rightCols(2);
    Eigen::Vector2d c = a2.completeOrthogonalDecomposition().solve(b);
    return {0.0, c(0), c(1)};
  }
  return a.completeOrthogonalDecomposition().solve(b);
}

}  // namespace

FitResult levenberg_marquardt(const FitModel& model, const std::vector<double>& x,
                              const std::vector<double>& y, const std::vector<double>& w,
                              Eigen::VectorXd start, const FitOptions& options) {
  const Points pts = usable(x, y, w);
  const auto np = start.size();
  FitResult out;
  out.points = pts.x.size();
  out.dof = out.points > static_cast<std::size_t>(np) ? out.points - static_cast<std::size_t>(np) : 0;
  out.value = start;
  out.error = Eigen::VectorXd::Constant(np, kNaN);
  out.covariance = Eigen::MatrixXd::Constant(np, np, kNaN);
  if (out.points < static_cast<std::size_t>(np) || out.points == 0) return out;

  // Levenberg-Marquardt with Marquardt's diagonal scaling: solve
  // (J^T J + lambda diag(J^T J)) delta = J^T r; shrink lambda on success, grow on failure.
  Eigen::VectorXd params = start, r, r_trial;
  Eigen::MatrixXd jac, jac_trial;
  double rss = evaluate(model, pts, params, r, jac);
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < options.max_iterations && std::isfinite(rss); ++it) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    if (jtr.cwiseAbs().maxCoeff() <= 1e-15 * std::max(1.0, rss)) { converged = true; break; }
    Eigen::VectorXd diag = jtj.diagonal().cwiseMax(1e-12 * std::max(1.0, jtj.diagonal().maxCoeff()));
    bool accepted = false;
    for (int tries = 0; tries < 40; ++tries) {
      Eigen::MatrixXd lhs = jtj;
      lhs.diagonal() += lambda * diag;
      const Eigen::VectorXd delta = lhs.ldlt().solve(jtr);
      const Eigen::VectorXd trial = params + delta;
      const double rss_trial = evaluate(model, pts, trial, r_trial, jac_trial);
      if (std::isfinite(rss_trial) && rss_trial <= rss) {
        const double drss = rss - rss_trial;
        const double step = delta.norm() / (params.norm() + 1e-12);
        params = trial;
        r = r_trial;
        jac = jac_trial;
        const double old = rss;
        rss = rss_trial;
        lambda = std::max(lambda / 3, 1e-12);
        accepted = true;
        if (drss <= options.tolerance * std::max(old, 1e-300) && step <= std::sqrt(options.tolerance))
          converged = true;
        if (rss == 0) converged = true;
        break;
      }
      lambda *= 4;
    }
    if (!accepted) { converged = true; break; }   // no descent left: a (local) minimum
    if (converged) break;
  }
  out.value = params;
  out.rss = rss;
  out.iterations = it;
  out.converged = converged && std::isfinite(rss);

  // Covariance sigma^2 (J^T W J)^-1 with sigma^2 = RSS_w / (n - p).
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (out.dof > 0 && lu.isInvertible()) {
    out.covariance = (rss / static_cast<double>(out.dof)) * lu.inverse();
    out.error = out.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  return out;
}

double NormalLaw::operator()(double angle) const { return m + a * std::cos(p * (angle - phi)); }
double TangentialLaw::operator()(double angle) const { return a * std::sin(p * (angle - phi)); }

NormalLawFit fit_normal_law(const std::vector<double>& phi, const std::vector<double>& y,
                            const std::vector<double>& w, double fixed_p) {
  NormalLawFit out;
  out.p_fixed = fixed_p > 0;
  const Points pts = usable(phi, y, w);
  const std::size_t needed = out.p_fixed ? 3 : 4;
  out.points = pts.x.size();
  out.value = NormalLaw{kNaN, kNaN, out.p_fixed ? fixed_p : kNaN, kNaN};
  out.error = NormalLaw{kNaN, kNaN, out.p_fixed ? 0.0 : kNaN, kNaN};
  if (out.points < needed) return out;

  // Start: the exact p = 2 harmonic fit, m = c, a = |(A, B)|, phi_n = atan2(B, A) / 2.
  const Eigen::Vector3d h = harmonic_start(pts, true);
  const double m0 = h(0), a0 = std::hypot(h(1), h(2)), phi0 = 0.5 * std::atan2(h(2), h(1));

  // Eq. (2) with p held (3 parameters m, a, phi) or free (4 parameters m, a, p, phi).
  const FitModel fixed = [fixed_p](const Eigen::VectorXd& q, double x, double& f, Eigen::VectorXd& g) {
    const double arg = fixed_p * (x - q(2));
    f = q(0) + q(1) * std::cos(arg);
    g << 1.0, std::cos(arg), q(1) * fixed_p * std::sin(arg);
  };
  const FitModel free = [](const Eigen::VectorXd& q, double x, double& f, Eigen::VectorXd& g) {
    const double arg = q(2) * (x - q(3));
    f = q(0) + q(1) * std::cos(arg);
    g << 1.0, std::cos(arg), -q(1) * (x - q(3)) * std::sin(arg), q(1) * q(2) * std::sin(arg);
  };

  FitResult best;
  if (out.p_fixed) {
    Eigen::VectorXd s(3);
    s << m0, a0, phi0;
    best = levenberg_marquardt(fixed, pts.x, pts.y, pts.w, s);
    out.value = NormalLaw{best.value(0), best.value(1), fixed_p, best.value(2)};
    out.error = NormalLaw{best.error(0), best.error(1), 0.0, best.error(2)};
  } else {
    // Several starts near p = 2 (the paper's p ~ 2); keep the smallest RSS with a sane p.
    bool have = false;
    for (const double p0 : {2.0, 1.5, 2.5, 3.0}) {
      Eigen::VectorXd s(4);
      s << m0, a0, p0, phi0;
      FitResult r = levenberg_marquardt(free, pts.x, pts.y, pts.w, s);
      const bool sane = std::isfinite(r.rss) && std::abs(r.value(2)) > 0.1 && std::abs(r.value(2)) < 20;
      if (sane && (!have || r.rss < best.rss * (1 - 1e-12))) { best = r; have = true; }
    }
    if (!have) return out;
    out.value = NormalLaw{best.value(0), best.value(1), best.value(2), best.value(3)};
    out.error = NormalLaw{best.error(0), best.error(1), best.error(2), best.error(3)};
  }
  out.rss = best.rss;
  out.dof = best.dof;
  out.converged = best.converged;

  // Canonical branch: cos is even, so p -> -p changes nothing; a < 0 is a > 0 with the phase
  // shifted by half a period (pi / p); then phi in (-pi/p, pi/p].
  NormalLaw& v = out.value;
  if (v.p < 0) v.p = -v.p;
  if (v.a < 0) { v.a = -v.a; v.phi += kPi / v.p; }
  v.phi = wrap(v.phi, kPi / v.p);
  return out;
}

TangentialLawFit fit_tangential_law(const std::vector<double>& phi, const std::vector<double>& y,
                                    const std::vector<double>& w, double fixed_p) {
  TangentialLawFit out;
  out.p_fixed = fixed_p > 0;
  const Points pts = usable(phi, y, w);
  const std::size_t needed = out.p_fixed ? 2 : 3;
  out.points = pts.x.size();
  out.value = TangentialLaw{kNaN, out.p_fixed ? fixed_p : kNaN, kNaN};
  out.error = TangentialLaw{kNaN, out.p_fixed ? 0.0 : kNaN, kNaN};
  if (out.points < needed) return out;

  // Start: y = A cos 2phi + B sin 2phi = a sin(2(phi - phi_t)) with B = a cos 2phi_t,
  // A = -a sin 2phi_t, so a = |(A, B)|, phi_t = atan2(-A, B) / 2.
  const Eigen::Vector3d h = harmonic_start(pts, false);
  const double a0 = std::hypot(h(1), h(2)), phi0 = 0.5 * std::atan2(-h(1), h(2));

  const FitModel fixed = [fixed_p](const Eigen::VectorXd& q, double x, double& f, Eigen::VectorXd& g) {
    const double arg = fixed_p * (x - q(1));
    f = q(0) * std::sin(arg);
    g << std::sin(arg), -q(0) * fixed_p * std::cos(arg);
  };
  const FitModel free = [](const Eigen::VectorXd& q, double x, double& f, Eigen::VectorXd& g) {
    const double arg = q(1) * (x - q(2));
    f = q(0) * std::sin(arg);
    g << std::sin(arg), q(0) * (x - q(2)) * std::cos(arg), -q(0) * q(1) * std::cos(arg);
  };

  FitResult best;
  if (out.p_fixed) {
    Eigen::VectorXd s(2);
    s << a0, phi0;
    best = levenberg_marquardt(fixed, pts.x, pts.y, pts.w, s);
    out.value = TangentialLaw{best.value(0), fixed_p, best.value(1)};
    out.error = TangentialLaw{best.error(0), 0.0, best.error(1)};
  } else {
    bool have = false;
    for (const double p0 : {2.0, 1.5, 2.5, 3.0}) {
      Eigen::VectorXd s(3);
      s << a0, p0, phi0;
      FitResult r = levenberg_marquardt(free, pts.x, pts.y, pts.w, s);
      const bool sane = std::isfinite(r.rss) && std::abs(r.value(1)) > 0.1 && std::abs(r.value(1)) < 20;
      if (sane && (!have || r.rss < best.rss * (1 - 1e-12))) { best = r; have = true; }
    }
    if (!have) return out;
    out.value = TangentialLaw{best.value(0), best.value(1), best.value(2)};
    out.error = TangentialLaw{best.error(0), best.error(1), best.error(2)};
  }
  out.rss = best.rss;
  out.dof = best.dof;
  out.converged = best.converged;

  // Canonical branch: sin is odd, so (a, p) -> (-a, -p) changes nothing; a < 0 is a > 0 with
  // the phase shifted by pi / p; then phi in (-pi/p, pi/p].
  TangentialLaw& v = out.value;
  if (v.p < 0) { v.p = -v.p; v.a = -v.a; }
  if (v.a < 0) { v.a = -v.a; v.phi += kPi / v.p; }
  v.phi = wrap(v.phi, kPi / v.p);
  return out;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit out;
  const Points pts = usable(x, y, {});
  out.points = pts.x.size();
  if (out.points < 2) {
    out.c0 = out.c1 = out.c0_error = out.c1_error = kNaN;
    return out;
  }
  const double n = static_cast<double>(out.points);
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < out.points; ++k) { mx += pts.x[k]; my += pts.y[k]; }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < out.points; ++k) {
    sxx += (pts.x[k] - mx) * (pts.x[k] - mx);
    sxy += (pts.x[k] - mx) * (pts.y[k] - my);
  }
  out.c1 = sxx > 0 ? sxy / sxx : kNaN;
  out.c0 = my - out.c1 * mx;
  for (std::size_t k = 0; k < out.points; ++k) {
    const double e = pts.y[k] - out.c0 - out.c1 * pts.x[k];
    out.rss += e * e;
  }
  if (out.points > 2 && sxx > 0) {
    const double s2 = out.rss / (n - 2);
    out.c1_error = std::sqrt(s2 / sxx);
    out.c0_error = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  } else {
    out.c0_error = out.c1_error = kNaN;
  }
  return out;
}

}  // namespace gs::analysis
