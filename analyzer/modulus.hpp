#pragma once
// Bulk modulus (Sec. III): Eq. (1) K = (d sigma_yy + 2 d sigma_xx) / (3 d eps_yy) along the
// loading and the unloading branch of every cycle as a function of sigma_yy, the true 2D bulk
// modulus beside it, the power law K = K0 sigma_yy^alpha fitted over a stated window, and K at
// the peak. Pure functions of /samples; docs/ANALYSIS.md defines each one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

inline constexpr std::int64_t kLoading = 1, kUnloading = 2;  // /samples phase

// K along one branch, point by point on the sampled strain grid.
struct ModulusCurve {
  std::vector<double> eps_yy, sigma_xx, sigma_yy;  // the branch's samples
  std::vector<double> K;    // Eq. (1) [Pa]
  std::vector<double> K2D;  // true 2D bulk modulus 1/2 (d sigma_xx + d sigma_yy) / d eps_vol [Pa],
                            // eps_vol = eps_yy since eps_xx = 0 (periodic in x)
};

// Derivatives by central differences, (f[k+1] - f[k-1]) / (eps[k+1] - eps[k-1]), one-sided at
// the two ends; second-order on the simulator's uniform grid and exact for straight lines.
// Points where the strain does not change are left out. Needs >= 2 distinct strains.
ModulusCurve bulk_modulus(const std::vector<double>& eps_yy, const std::vector<double>& sigma_xx,
                          const std::vector<double>& sigma_yy);

// The samples of one branch (phase kLoading or kUnloading) of a cycle, in order.
ModulusCurve branch_modulus(const Samples& s, std::int64_t phase);

// K = K0 sigma^alpha by linear least squares on ln K = ln K(sigma_ref) + alpha ln(sigma / sigma_ref)
// over the points with sigma_lo <= sigma <= sigma_hi and K > 0. Standard errors from the
// residual variance, s^2 = RSS / (n - 2), times (X^T X)^-1. sigma_ref = sigma_hi decorrelates
// the two parameters; K0 [Pa^(1 - alpha)] and its error follow by error propagation.
struct PowerLawFit {
  double alpha = 0, alpha_error = 0;
  double K0 = 0, K0_error = 0;                  // [Pa^(1-alpha)]
  double sigma_ref = 0, K_ref = 0, K_ref_error = 0;  // the fit's K at sigma_ref [Pa]
  double sigma_lo = 0, sigma_hi = 0;            // the window [Pa]
  double r_squared = 0;
  std::size_t points = 0;
};
PowerLawFit fit_power_law(const std::vector<double>& sigma, const std::vector<double>& K, double sigma_lo,
                          double sigma_hi);

// Tangent modulus at the peak: slope of a straight-line least-squares fit of
// (sigma_yy + 2 sigma_xx) / 3 (Eq. 1) and of (sigma_xx + sigma_yy) / 2 (2D) against eps_yy over
// the branch's samples with eps_yy >= (1 - strain_fraction) max eps_yy, with standard errors.
struct PeakTangent {
  double K = 0, K_error = 0, K2D = 0, K2D_error = 0;
  std::size_t points = 0;
};
PeakTangent peak_tangent(const Samples& s, std::int64_t phase, double strain_fraction);

struct ModulusOptions {
  double fit_lo = 0.1, fit_hi = 1.0;   // fit window in units of the chosen loop's peak sigma_yy
  double peak_strain_fraction = 0.05;  // strain window of the tangent at the peak
};

// Adds the table "modulus/curves" (K and K2D against sigma_yy along both branches of every
// cycle), "modulus/fit" (the fitted law on the window) and the section "modulus" for the chosen
// cycle: the power-law fit on its loading branch and K at its peak.
void add_modulus(const RunData& run, const Cycle& chosen, const ModulusOptions& options, Report& report);

}  // namespace gs::analysis
