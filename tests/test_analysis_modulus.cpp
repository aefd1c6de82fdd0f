// Bulk modulus (Eq. 1 and the true 2D modulus), the power-law fit and the peak tangent
// against synthetic stress-strain data with known slopes and exponents.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "analyzer/modulus.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::analysis {
namespace {

using test::loop_samples;
using test::straight_loop;

// Loading: sigma_yy = 1e8 + 3e10 eps, sigma_xx = 1.2e10 eps, so Eq. (1) gives
// K = (3e10 + 2 x 1.2e10) / 3 = 1.8e10 Pa and the 2D modulus (3e10 + 1.2e10) / 2 = 2.1e10 Pa
// at every point. Unloading: slopes 5e10 and 2e10, K = (5e10 + 4e10) / 3 = 3e10 Pa,
// K2D = 3.5e10 Pa (d sigma and d eps both negative: the modulus stays positive).
TEST(BulkModulus, StraightLinesGiveTheirExactModuliOnBothBranches) {
  const Samples s = loop_samples(straight_loop(3e10, 1.2e10, 5e10, 2e10, 1e8), 20);
  const ModulusCurve load = branch_modulus(s, kLoading), unload = branch_modulus(s, kUnloading);
  ASSERT_EQ(load.K.size(), 21u);
  ASSERT_EQ(unload.K.size(), 21u);
  for (std::size_t k = 0; k < load.K.size(); ++k) {
    EXPECT_NEAR(load.K[k], 1.8e10, 1.8e10 * 1e-9);
    EXPECT_NEAR(load.K2D[k], 2.1e10, 2.1e10 * 1e-9);
    EXPECT_NEAR(unload.K[k], 3e10, 3e10 * 1e-9);
    EXPECT_NEAR(unload.K2D[k], 3.5e10, 3.5e10 * 1e-9);
  }
  EXPECT_EQ(load.sigma_yy.front(), 1e8);
  EXPECT_NEAR(unload.eps_yy.front(), 0.1, 1e-15);  // unloading starts at the peak
}

// Central differences are exact for a parabola at interior points of a uniform grid:
// (a (e+h)^2 - a (e-h)^2) / 2h = 2 a e. With sigma_yy = a eps^2, sigma_xx = 0: K = 2 a eps / 3.
TEST(BulkModulus, CentralDifferencesAreExactForAParabolicLoadingCurve) {
  const double a = 4e12;
  std::vector<double> e, xx, yy;
  for (int k = 0; k <= 50; ++k) {
    e.push_back(0.002 * k);
    xx.push_back(0.0);
    yy.push_back(a * e.back() * e.back());
  }
  const ModulusCurve m = bulk_modulus(e, xx, yy);
  ASSERT_EQ(m.K.size(), 51u);
  for (std::size_t k = 1; k + 1 < m.K.size(); ++k) {
    EXPECT_NEAR(m.K[k], 2 * a * m.eps_yy[k] / 3, 1e-3);
    EXPECT_NEAR(m.K2D[k], a * m.eps_yy[k], 1e-3);
  }
}

TEST(BulkModulus, RepeatedStrainIsLeftOut) {
  const ModulusCurve m = bulk_modulus({0.0, 0.0}, {1.0, 2.0}, {1.0, 2.0});
  EXPECT_TRUE(m.K.empty());
}

// An exact power law K = K0 sigma^alpha (alpha = 0.4, K0 = 2e5 Pa^0.6) is recovered to
// round-off, with a perfect R^2 and zero standard errors.
TEST(PowerLawFit, RecoversAnExactPowerLaw) {
  std::vector<double> sigma, K;
  for (int k = 0; k <= 60; ++k) {
    sigma.push_back(1e9 * std::pow(10.0, k / 60.0));
    K.push_back(2e5 * std::pow(sigma.back(), 0.4));
  }
  const PowerLawFit f = fit_power_law(sigma, K, 0.0, 1e10);
  EXPECT_EQ(f.points, 61u);
  EXPECT_NEAR(f.alpha, 0.4, 1e-12);
  EXPECT_NEAR(f.K0, 2e5, 2e5 * 1e-9);
  EXPECT_NEAR(f.K_ref, 2e5 * std::pow(1e10, 0.4), 1e-6 * f.K_ref);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_LT(f.alpha_error, 1e-10);
}

// Multiplicative noise exp(eta), eta ~ N(0, s) with s = 0.03, on n = 100 points spread evenly
// in ln sigma over one decade: the least-squares slope has standard error
// s / sqrt(sum (x - xbar)^2) = s / sqrt(n (ln 10)^2 / 12) = 0.03 / 6.65 = 0.0045. The fit
// recovers alpha within 3 of its own standard errors, and that error is within 25 % of the
// prediction; the same holds for K0.
TEST(PowerLawFit, RecoversAlphaFromNoisyDataWithinItsStandardError) {
  std::mt19937_64 rng(12345);  // mt19937_64's sequence is fixed by the standard
  const auto gauss = [&] {     // Box-Muller on the raw engine: the same numbers everywhere
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) / 9007199254740992.0;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) / 9007199254740992.0;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
  };
  const double alpha = 0.4, K0 = 2e5, s = 0.03;
  const int n = 100;
  std::vector<double> sigma, K;
  for (int k = 0; k < n; ++k) {
    sigma.push_back(1e9 * std::pow(10.0, (k + 0.5) / n));
    K.push_back(K0 * std::pow(sigma.back(), alpha) * std::exp(s * gauss()));
  }
  const PowerLawFit f = fit_power_law(sigma, K, 1e9, 1e10);
  EXPECT_EQ(f.points, static_cast<std::size_t>(n));
  const double predicted = s / std::sqrt(n * std::log(10.0) * std::log(10.0) / 12.0);
  EXPECT_NEAR(f.alpha_error, predicted, 0.25 * predicted);
  EXPECT_LT(std::fabs(f.alpha - alpha), 3 * f.alpha_error) << f.alpha << " +- " << f.alpha_error;
  EXPECT_LT(std::fabs(f.K0 - K0), 3 * f.K0_error) << f.K0 << " +- " << f.K0_error;
}

// Points outside the window, or with K <= 0 (no log), do not enter the fit.
TEST(PowerLawFit, UsesOnlyThePointsInsideTheWindow) {
  std::vector<double> sigma{1e8, 2e9, 4e9, 8e9, 2e10, 5e9}, K;
  for (double sg : sigma) K.push_back(3.0 * std::pow(sg, 0.5));
  K[0] = 1e3;   // outside, below
  K[4] = 1e20;  // outside, above
  K[5] = -1.0;  // inside but not positive
  const PowerLawFit f = fit_power_law(sigma, K, 1e9, 1e10);
  EXPECT_EQ(f.points, 3u);
  EXPECT_NEAR(f.alpha, 0.5, 1e-12);
  EXPECT_NEAR(f.K0, 3.0, 3e-9);
}

// The tangent at the peak of straight branches is their Eq. (1) and 2D slope, for the last 5 %
// of strain (loading) and the first 5 % (unloading): 2 samples of 21 with S = 20 and
// eps_max = 0.1 (eps >= 0.095), 6 samples with S = 100.
TEST(PeakTangent, OfStraightBranchesIsTheirSlope) {
  const Samples s = loop_samples(straight_loop(3e10, 1.2e10, 5e10, 2e10, 1e8), 100);
  const PeakTangent load = peak_tangent(s, kLoading, 0.05), unload = peak_tangent(s, kUnloading, 0.05);
  EXPECT_EQ(load.points, 6u);
  EXPECT_NEAR(load.K, 1.8e10, 1.8e10 * 1e-9);
  EXPECT_NEAR(load.K2D, 2.1e10, 2.1e10 * 1e-9);
  EXPECT_NEAR(unload.K, 3e10, 3e10 * 1e-9);
  EXPECT_NEAR(unload.K2D, 3.5e10, 3.5e10 * 1e-9);
  EXPECT_LT(load.K_error, 1.8e10 * 1e-9);
  // The simulator's peak strain carries round-off (0.1000000000000001): the sample at
  // eps = 0.095 still belongs to the window.
  const Samples r = loop_samples(straight_loop(3e10, 1.2e10, 5e10, 2e10, 1e8), 100, 0.1000000000000001);
  EXPECT_EQ(peak_tangent(r, kLoading, 0.05).points, 6u);
}

// add_modulus on a one-cycle run with straight branches: K_peak is the loading slope, the
// curves table holds both branches, and the fit of a constant K has alpha = 0.
TEST(AddModulus, ReportsTheFitAndThePeakModulusOfTheChosenCycle) {
  RunData run;
  Cycle c;
  c.cycle = 1;
  c.samples = loop_samples(straight_loop(3e10, 1.2e10, 5e10, 2e10, 1.5e8), 100);
  run.cycles.push_back(c);
  Report r;
  add_modulus(run, run.cycles.back(), ModulusOptions{}, r);
  const auto& m = r.scalars.at("modulus");
  EXPECT_NEAR(m.at("K_peak").value, 1.8e10, 1.8e10 * 1e-9);
  EXPECT_NEAR(m.at("K_2d_peak").value, 2.1e10, 2.1e10 * 1e-9);
  EXPECT_NEAR(m.at("K_peak_unloading").value, 3e10, 3e10 * 1e-9);
  EXPECT_NEAR(m.at("alpha").value, 0.0, 1e-9);
  EXPECT_NEAR(m.at("sigma_yy_peak").value, 1.5e8 + 3e9, 1e-3);
  // Window 10 % to 100 % of 3.15e9: sigma_yy = 1.5e8 + 3e10 eps >= 3.15e8 from eps = 0.0055
  // on, i.e. the samples eps = 0.006 .. 0.1 in steps of 0.001: 95 points.
  EXPECT_EQ(m.at("fit_points").value, 95.0);
  EXPECT_EQ(r.tables.at("modulus/curves").rows(), 2u * 101u);
}

}  // namespace
}  // namespace gs::analysis
