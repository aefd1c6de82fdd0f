// Eq. (2) and (3) fits: known laws in, their parameters out within the standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analyzer/fit.hpp"

namespace gs::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

// The 18 bin centres of the default histogram: -85, -75, ..., 85 deg.
std::vector<double> bin_centres(int bins = 18) {
  std::vector<double> x;
  for (int q = 0; q < bins; ++q) x.push_back((-90.0 + (q + 0.5) * 180.0 / bins) * kDeg);
  return x;
}

// Small deterministic "noise" of amplitude `amp` (no random generator: reproducible anywhere).
double noise(int k, double amp) { return amp * std::sin(7.31 * k + 0.4) * std::cos(3.17 * k); }

TEST(Fit, NormalLawRecoveredWithinItsStandardErrors) {
  // Truth m = 1, a = 0.4, p = 2, phi = 10 deg, noise 0.01: each parameter lands within 3 of its
  // standard errors of the truth, and the errors are small (about noise / sqrt(18) per term).
  const NormalLaw truth{1.0, 0.4, 2.0, 10 * kDeg};
  const auto x = bin_centres();
  std::vector<double> y;
  for (std::size_t k = 0; k < x.size(); ++k) y.push_back(truth(x[k]) + noise(static_cast<int>(k), 0.01));
  const NormalLawFit f = fit_normal_law(x, y);
  ASSERT_TRUE(f.converged);
  EXPECT_EQ(f.points, 18u);
  EXPECT_EQ(f.dof, 14u);
  EXPECT_NEAR(f.value.m, truth.m, 3 * f.error.m);
  EXPECT_NEAR(f.value.a, truth.a, 3 * f.error.a);
  EXPECT_NEAR(f.value.p, truth.p, 3 * f.error.p);
  EXPECT_NEAR(f.value.phi, truth.phi, 3 * f.error.phi);
  EXPECT_LT(f.error.a, 0.01);
  EXPECT_LT(f.error.p, 0.05);
  EXPECT_LT(f.error.phi, 1.0 * kDeg);
}

TEST(Fit, TangentialLawRecoveredWithinItsStandardErrors) {
  // Truth a_t = 0.15, p_t = 2, phi_t = -5 deg, noise 0.005.
  const TangentialLaw truth{0.15, 2.0, -5 * kDeg};
  const auto x = bin_centres();
  std::vector<double> y;
  for (std::size_t k = 0; k < x.size(); ++k) y.push_back(truth(x[k]) + noise(static_cast<int>(k) + 3, 0.005));
  const TangentialLawFit f = fit_tangential_law(x, y);
  ASSERT_TRUE(f.converged);
  EXPECT_EQ(f.dof, 15u);
  EXPECT_NEAR(f.value.a, truth.a, 3 * f.error.a);
  EXPECT_NEAR(f.value.p, truth.p, 3 * f.error.p);
  EXPECT_NEAR(f.value.phi, truth.phi, 3 * f.error.phi);
  EXPECT_LT(f.error.a, 0.005);
}

TEST(Fit, FreeExponentOtherThanTwoIsFound) {
  // p = 2.5 is not the p = 2 start; the fit walks there. Noise-free data: exact to 1e-6.
  const NormalLaw truth{0.9, 0.3, 2.5, -8 * kDeg};
  const auto x = bin_centres(36);
  std::vector<double> y;
  for (const double v : x) y.push_back(truth(v));
  const NormalLawFit f = fit_normal_law(x, y);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.value.m, 0.9, 1e-6);
  EXPECT_NEAR(f.value.a, 0.3, 1e-6);
  EXPECT_NEAR(f.value.p, 2.5, 1e-6);
  EXPECT_NEAR(f.value.phi, -8 * kDeg, 1e-6);
}

TEST(Fit, NegativeAmplitudeBranchIsReportedAsPositiveWithShiftedPhase) {
  // y = 1 - 0.3 cos(2 phi) is 1 + 0.3 cos(2 (phi - 90 deg)): a = 0.3 > 0 and phi_n = 90 deg
  // (the canonical interval is (-90, 90] deg for p = 2).
  const auto x = bin_centres();
  std::vector<double> y;
  for (const double v : x) y.push_back(1 - 0.3 * std::cos(2 * v));
  for (const double p : {0.0, 2.0}) {
    const NormalLawFit f = fit_normal_law(x, y, {}, p);
    ASSERT_TRUE(f.converged);
    EXPECT_NEAR(f.value.a, 0.3, 1e-8);
    EXPECT_NEAR(f.value.p, 2.0, 1e-6);
    EXPECT_NEAR(f.value.phi, 90 * kDeg, 1e-6);
  }
  // Eq. (3): y = -0.2 sin(2 phi) is 0.2 sin(2 (phi - 90 deg)).
  std::vector<double> yt;
  for (const double v : x) yt.push_back(-0.2 * std::sin(2 * v));
  const TangentialLawFit t = fit_tangential_law(x, yt, {}, 2.0);
  EXPECT_NEAR(t.value.a, 0.2, 1e-8);
  EXPECT_NEAR(t.value.phi, 90 * kDeg, 1e-6);
}

TEST(Fit, HeldExponentTwoIsExactOnHarmonicData) {
  // Rothenburg-Bathurst form: p = 2 held, three parameters, exact data -> exact parameters and
  // vanishing errors (RSS = 0).
  const auto x = bin_centres();
  std::vector<double> y;
  for (const double v : x) y.push_back(1.1 + 0.25 * std::cos(2 * (v - 30 * kDeg)));
  const NormalLawFit f = fit_normal_law(x, y, {}, 2.0);
  EXPECT_TRUE(f.p_fixed);
  EXPECT_EQ(f.dof, 15u);
  EXPECT_NEAR(f.value.m, 1.1, 1e-10);
  EXPECT_NEAR(f.value.a, 0.25, 1e-10);
  EXPECT_NEAR(f.value.phi, 30 * kDeg, 1e-10);
  EXPECT_EQ(f.value.p, 2.0);
  EXPECT_EQ(f.error.p, 0.0);
  EXPECT_LT(f.error.a, 1e-8);
}

TEST(Fit, LevenbergMarquardtOnALineGivesOrdinaryLeastSquaresErrors) {
  // For a linear model the Gauss-Newton covariance sigma^2 (J^T J)^-1 is the textbook OLS one:
  // Var(c1) = s^2 / Sxx, Var(c0) = s^2 (1/n + mean(x)^2 / Sxx), s^2 = RSS / (n - 2).
  std::vector<double> x, y;
  for (int k = 0; k < 25; ++k) {
    x.push_back(0.3 * k);
    y.push_back(2.0 - 0.7 * 0.3 * k + noise(k, 0.1));
  }
  const FitModel line = [](const Eigen::VectorXd& q, double v, double& f, Eigen::VectorXd& g) {
    f = q(0) + q(1) * v;
    g << 1.0, v;
  };
  Eigen::VectorXd start(2);
  start << 0.0, 0.0;
  const FitResult lm = levenberg_marquardt(line, x, y, {}, start);
  const LineFit ols = fit_line(x, y);
  ASSERT_TRUE(lm.converged);
  EXPECT_NEAR(lm.value(0), ols.c0, 1e-9);
  EXPECT_NEAR(lm.value(1), ols.c1, 1e-9);
  EXPECT_NEAR(lm.error(0), ols.c0_error, 1e-9);
  EXPECT_NEAR(lm.error(1), ols.c1_error, 1e-9);
  EXPECT_NEAR(lm.rss, ols.rss, 1e-12);
}

TEST(Fit, WeightsDropPointsAndEmptyDataGivesNaN) {
  // Points with weight 0 or NaN y are not data: a NaN bin (an empty histogram bin) is ignored.
  auto x = bin_centres();
  std::vector<double> y;
  for (const double v : x) y.push_back(1 + 0.2 * std::cos(2 * v));
  y[3] = std::nan("");
  const NormalLawFit f = fit_normal_law(x, y);
  EXPECT_EQ(f.points, 17u);
  EXPECT_NEAR(f.value.a, 0.2, 1e-8);
  const NormalLawFit none = fit_normal_law({0.1, 0.2}, {1.0, 1.0});
  EXPECT_FALSE(none.converged);
  EXPECT_TRUE(std::isnan(none.value.a));
}

}  // namespace
}  // namespace gs::analysis
