#pragma once
// Least-squares fits of the orientation laws of the paper, Eqs. (2) and (3):
//   <Fn>_phi / <Fn> = m_n + a_n cos(p_n (phi - phi_n))     (2)
//   <Ft>_phi / <Fn> = a_t sin(p_t (phi - phi_t))           (3)
// by Levenberg-Marquardt (Eigen), with standard errors from sigma^2 (J^T W J)^-1,
// sigma^2 = RSS_w / (n - p). Angles in radians. Method and start values:
// docs/ANALYSIS_SECTION4.md.
#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Dense>

namespace gs::analysis {

// A generic weighted nonlinear least-squares problem: model(params, x, value, gradient) writes
// f(x; params) and df/dparams.
using FitModel =
    std::function<void(const Eigen::VectorXd& params, double x, double& value, Eigen::VectorXd& gradient)>;

struct FitOptions {
  int max_iterations = 200;
  double tolerance = 1e-12;   // relative change of the weighted RSS and of the step
};

struct FitResult {
  Eigen::VectorXd value, error;   // parameters and standard errors (NaN when dof = 0)
  Eigen::MatrixXd covariance;     // sigma^2 (J^T W J)^-1
  double rss = 0;                 // weighted residual sum of squares
  std::size_t points = 0, dof = 0;
  int iterations = 0;
  bool converged = false;
};

// x, y: data; w: weights (empty = all 1; points with w <= 0 or non-finite y are dropped).
FitResult levenberg_marquardt(const FitModel& model, const std::vector<double>& x,
                              const std::vector<double>& y, const std::vector<double>& w,
                              Eigen::VectorXd start, const FitOptions& options = {});

// Eq. (2) parameters (phi in radians, from the loading axis y).
struct NormalLaw {
  double m = 1, a = 0, p = 2, phi = 0;
  double operator()(double angle) const;
};
// Eq. (3) parameters.
struct TangentialLaw {
  double a = 0, p = 2, phi = 0;
  double operator()(double angle) const;
};

struct NormalLawFit {
  NormalLaw value, error;     // error.p = 0 when p is held fixed
  double rss = 0;
  std::size_t points = 0, dof = 0;
  bool converged = false, p_fixed = false;
};
struct TangentialLawFit {
  TangentialLaw value, error;
  double rss = 0;
  std::size_t points = 0, dof = 0;
  bool converged = false, p_fixed = false;
};

// Fits Eq. (2) / Eq. (3) to (phi, y) points (bin centres and bin means; points with NaN y, e.g.
// empty bins, are dropped). fixed_p > 0 holds p at that value (the Rothenburg-Bathurst fit has
// p = 2); fixed_p <= 0 fits p too, from starts p0 = 2, 1.5, 2.5, 3 (smallest RSS wins). The other
// start values come from the exact linear p = 2 harmonic fit. The result is canonical: a >= 0,
// p > 0 and phi in (-pi/p, pi/p] (a < 0 is a > 0 with phi shifted by pi/p).
NormalLawFit fit_normal_law(const std::vector<double>& phi, const std::vector<double>& y,
                            const std::vector<double>& w = {}, double fixed_p = 0);
TangentialLawFit fit_tangential_law(const std::vector<double>& phi, const std::vector<double>& y,
                                    const std::vector<double>& w = {}, double fixed_p = 0);

// Ordinary least-squares line y = c0 + c1 x with standard errors.
struct LineFit {
  double c0 = 0, c1 = 0, c0_error = 0, c1_error = 0, rss = 0;
  std::size_t points = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace gs::analysis
