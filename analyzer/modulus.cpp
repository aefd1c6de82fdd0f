#include "analyzer/modulus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Straight line y = a + b x by least squares, with the standard errors of a and b and their
// covariance (s^2 (X^T X)^-1, s^2 = RSS / (n - 2)). Errors are NaN for n <= 2.
struct Line {
  double a = kNaN, b = kNaN, a_error = kNaN, b_error = kNaN, cov_ab = kNaN, r_squared = kNaN;
  std::size_t n = 0;
};

Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  Line L;
  L.n = x.size();
  if (L.n < 2) return L;
  Eigen::MatrixXd X(L.n, 2);
  Eigen::VectorXd Y(L.n);
  for (std::size_t k = 0; k < L.n; ++k) {
    X(k, 0) = 1.0;
    X(k, 1) = x[k];
    Y(k) = y[k];
  }
  const Eigen::Matrix2d XtX = X.transpose() * X;
  const Eigen::Vector2d beta = XtX.ldlt().solve(X.transpose() * Y);
  L.a = beta(0);
  L.b = beta(1);
  const Eigen::VectorXd r = Y - X * beta;
  const double rss = r.squaredNorm();
  const double tss = (Y.array() - Y.mean()).matrix().squaredNorm();
  L.r_squared = tss > 0 ? 1.0 - rss / tss : 1.0;
  if (L.n > 2) {
    const Eigen::Matrix2d cov = rss / static_cast<double>(L.n - 2) * XtX.inverse();
    L.a_error = std::sqrt(cov(0, 0));
    L.b_error = std::sqrt(cov(1, 1));
    L.cov_ab = cov(0, 1);
  }
  return L;
}

}  // namespace

ModulusCurve bulk_modulus(const std::vector<double>& eps, const std::vector<double>& sxx,
                          const std::vector<double>& syy) {
  ModulusCurve m;
  const std::size_t n = eps.size();
  if (n < 2) return m;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? n - 1 : k + 1;
    const double de = eps[hi] - eps[lo];
    if (de == 0.0) continue;
    const double dyy = syy[hi] - syy[lo], dxx = sxx[hi] - sxx[lo];
    m.eps_yy.push_back(eps[k]);
    m.sigma_xx.push_back(sxx[k]);
    m.sigma_yy.push_back(syy[k]);
    m.K.push_back((dyy + 2.0 * dxx) / (3.0 * de));  // Eq. (1)
    m.K2D.push_back(0.5 * (dxx + dyy) / de);        // 2D: d(trace sigma / 2) / d(eps_vol)
  }
  return m;
}

ModulusCurve branch_modulus(const Samples& s, std::int64_t phase) {
  std::vector<double> e, xx, yy;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.phase[k] != phase) continue;
    e.push_back(s.eps_yy[k]);
    xx.push_back(s.sigma_xx[k]);
    yy.push_back(s.sigma_yy[k]);
  }
  return bulk_modulus(e, xx, yy);
}

PowerLawFit fit_power_law(const std::vector<double>& sigma, const std::vector<double>& K, double sigma_lo,
                          double sigma_hi) {
  PowerLawFit f;
  f.sigma_lo = sigma_lo;
  f.sigma_hi = sigma_hi;
  f.sigma_ref = sigma_hi;
  std::vector<double> x, y;
  for (std::size_t k = 0; k < sigma.size() && k < K.size(); ++k) {
    if (!(sigma[k] >= sigma_lo && sigma[k] <= sigma_hi && sigma[k] > 0 && K[k] > 0)) continue;
    x.push_back(std::log(sigma[k] / f.sigma_ref));
    y.push_back(std::log(K[k]));
  }
  const Line L = fit_line(x, y);
  f.points = L.n;
  f.alpha = L.b;
  f.alpha_error = L.b_error;
  f.r_squared = L.r_squared;
  // ln K = a + alpha (ln sigma - ln sigma_ref): K_ref = e^a, ln K0 = a - alpha ln sigma_ref.
  f.K_ref = std::exp(L.a);
  f.K_ref_error = f.K_ref * L.a_error;
  const double ls = std::log(f.sigma_ref);
  f.K0 = std::exp(L.a - L.b * ls);
  const double var_ln_K0 = L.a_error * L.a_error + ls * ls * L.b_error * L.b_error - 2.0 * ls * L.cov_ab;
  f.K0_error = f.K0 * std::sqrt(std::max(0.0, var_ln_K0));
  if (std::isnan(L.cov_ab)) f.K0_error = kNaN;
  return f;
}

PeakTangent peak_tangent(const Samples& s, std::int64_t phase, double strain_fraction) {
  double emax = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.phase[k] == phase) emax = std::max(emax, s.eps_yy[k]);
  std::vector<double> e, mean3, mean2;
  for (std::size_t k = 0; k < s.size(); ++k) {
    // The grid's strains carry round-off (eps_max may read 0.1000000000000001): a relative
    // slack of 1e-9 keeps the sample that sits on the window's edge.
    if (s.phase[k] != phase || s.eps_yy[k] < (1.0 - strain_fraction - 1e-9) * emax) continue;
    e.push_back(s.eps_yy[k]);
    mean3.push_back((s.sigma_yy[k] + 2.0 * s.sigma_xx[k]) / 3.0);  // Eq. (1): d/d eps of this
    mean2.push_back(0.5 * (s.sigma_xx[k] + s.sigma_yy[k]));       // 2D pressure
  }
  const Line a = fit_line(e, mean3), b = fit_line(e, mean2);
  return PeakTangent{a.b, a.b_error, b.b, b.b_error, a.n};
}

void add_modulus(const RunData& run, const Cycle& chosen, const ModulusOptions& o, Report& report) {
  // K and K2D along both branches of every loop.
  std::vector<double> cyc, br, eps, syy, sxx, K, K2D;
  for (const Cycle& c : run.cycles) {
    if (c.cycle < 1) continue;
    for (const std::int64_t phase : {kLoading, kUnloading}) {
      const ModulusCurve m = branch_modulus(c.samples, phase);
      for (std::size_t k = 0; k < m.K.size(); ++k) {
        cyc.push_back(static_cast<double>(c.cycle));
        br.push_back(static_cast<double>(phase));
        eps.push_back(m.eps_yy[k]);
        syy.push_back(m.sigma_yy[k]);
        sxx.push_back(m.sigma_xx[k]);
        K.push_back(m.K[k]);
        K2D.push_back(m.K2D[k]);
      }
    }
  }
  Table curves;
  curves.description =
      "bulk modulus along the loading (branch 1) and unloading (branch 2) of every cycle, central differences on "
      "the sampled strain grid: K by Eq. (1), K_2d = 1/2 d(sigma_xx + sigma_yy)/d eps_vol (true 2D bulk modulus)";
  curves.add("cycle", "1", cyc);
  curves.add("branch", "1", br);
  curves.add("eps_yy", "1", eps);
  curves.add("sigma_yy", "Pa", syy);
  curves.add("sigma_xx", "Pa", sxx);
  curves.add("K", "Pa", K);
  curves.add("K_2d", "Pa", K2D);
  report.tables["modulus/curves"] = std::move(curves);

  // The power law on the chosen loop's loading branch.
  const std::string sec = "modulus";
  const ModulusCurve load = branch_modulus(chosen.samples, kLoading);
  double peak = 0;
  for (double v : load.sigma_yy) peak = std::max(peak, v);
  for (std::size_t k = 0; k < chosen.samples.size(); ++k)
    if (chosen.samples.phase[k] == kLoading) peak = std::max(peak, chosen.samples.sigma_yy[k]);
  const PowerLawFit fit = fit_power_law(load.sigma_yy, load.K, o.fit_lo * peak, o.fit_hi * peak);
  const PowerLawFit fit2d = fit_power_law(load.sigma_yy, load.K2D, o.fit_lo * peak, o.fit_hi * peak);

  Table ft;
  ft.description = "the fitted power law K = K0 sigma_yy^alpha on the fit window of the chosen cycle's loading branch";
  std::vector<double> fs, fk;
  const std::size_t nfit = 50;
  for (std::size_t k = 0; k < nfit && fit.points >= 2 && fit.sigma_lo > 0; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(nfit - 1);
    const double sg = fit.sigma_lo * std::pow(fit.sigma_hi / fit.sigma_lo, t);
    fs.push_back(sg);
    fk.push_back(fit.K_ref * std::pow(sg / fit.sigma_ref, fit.alpha));
  }
  ft.add("sigma_yy", "Pa", fs);
  ft.add("K_fit", "Pa", fk);
  report.tables["modulus/fit"] = std::move(ft);

  const double cycle = static_cast<double>(chosen.cycle);
  report.scalar(sec, "cycle", cycle, "1", "the cycle whose loading branch is fitted and whose peak K is given");
  report.scalar(sec, "alpha", fit.alpha, "1", "exponent of K = K0 sigma_yy^alpha (Eq. 1 K, loading branch, fit window)",
                fit.alpha_error);
  report.scalar(sec, "K0", fit.K0, "Pa^(1-alpha)", "prefactor of K = K0 sigma_yy^alpha (sigma_yy in Pa)", fit.K0_error);
  report.scalar(sec, "K_fit_at_peak", fit.K_ref, "Pa", "the fitted power law at the top of the fit window", fit.K_ref_error);
  report.scalar(sec, "fit_sigma_min", fit.sigma_lo, "Pa", "fit window: lowest sigma_yy");
  report.scalar(sec, "fit_sigma_max", fit.sigma_hi, "Pa", "fit window: highest sigma_yy");
  report.scalar(sec, "fit_window_low", o.fit_lo, "1", "fit window: lowest sigma_yy / peak sigma_yy");
  report.scalar(sec, "fit_window_high", o.fit_hi, "1", "fit window: highest sigma_yy / peak sigma_yy");
  report.scalar(sec, "fit_points", static_cast<double>(fit.points), "1", "points of the loading branch in the fit window");
  report.scalar(sec, "fit_r_squared", fit.r_squared, "1", "coefficient of determination of the log-log fit");
  report.scalar(sec, "alpha_2d", fit2d.alpha, "1", "exponent of the same fit to the true 2D bulk modulus K_2d",
                fit2d.alpha_error);

  // K at the peak: the tangent over the last strain_fraction of the loading branch (the
  // headline, Eq. 1) and, beside it, the tangent at the start of unloading.
  const PeakTangent tl = peak_tangent(chosen.samples, kLoading, o.peak_strain_fraction);
  const PeakTangent tu = peak_tangent(chosen.samples, kUnloading, o.peak_strain_fraction);
  report.scalar(sec, "K_peak", tl.K, "Pa",
                "Eq. (1) K at the peak: tangent slope of (sigma_yy + 2 sigma_xx)/3 over the last strain window of loading",
                tl.K_error);
  report.scalar(sec, "K_2d_peak", tl.K2D, "Pa",
                "true 2D bulk modulus at the peak: tangent of (sigma_xx + sigma_yy)/2 over the same window", tl.K2D_error);
  report.scalar(sec, "K_peak_unloading", tu.K, "Pa",
                "Eq. (1) K at the peak from the first strain window of unloading (tangent)", tu.K_error);
  report.scalar(sec, "K_2d_peak_unloading", tu.K2D, "Pa", "true 2D bulk modulus at the start of unloading (tangent)",
                tu.K2D_error);
  report.scalar(sec, "peak_strain_window", o.peak_strain_fraction, "1",
                "strain window of the peak tangent, as a fraction of the maximum strain");
  report.scalar(sec, "peak_tangent_points", static_cast<double>(tl.points), "1", "samples in the peak tangent's window");
  report.scalar(sec, "sigma_yy_peak", peak, "Pa", "largest sigma_yy of the chosen cycle's loading branch");
}

}  // namespace gs::analysis
