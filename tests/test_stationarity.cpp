// The statistical limit-cycle test (sim/stationarity.hpp, docs/MODEL.md "Limit cycle") on
// synthetic series with known answers: stationary noise, a slow drift, a step; its critical
// values against fresh Monte Carlo draws; and a run that records the test in its journal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "checkpoints/journal.hpp"
#include "sim/stationarity.hpp"
#include "tests/run_fixtures.hpp"

namespace gs {
namespace {

std::vector<double> noise(std::size_t n, double mean, double sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(mean, sd);
  std::vector<double> y(n);
  for (double& v : y) v = g(rng);
  return y;
}

// The 0.99 quantile of a statistic over `draws` windows of w independent N(0, 1) values.
double null_quantile(std::size_t w, bool step, int draws, unsigned seed) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(draws));
  for (int k = 0; k < draws; ++k) {
    const std::vector<double> y = noise(w, 0.0, 1.0, seed + static_cast<unsigned>(k));
    const SeriesTest r = test_series(y, 0.0);
    t.push_back(step ? r.step_t : r.trend_t);
  }
  std::sort(t.begin(), t.end());
  return t[static_cast<std::size_t>(0.99 * draws)];
}

TEST(Stationarity, CriticalValuesAreTheNullQuantilesAtOnePercent) {
  // 40 000 draws: the 0.99 quantile's Monte Carlo error is about 1.5 % at w = 6 (step) and 8.
  for (const std::size_t w : {6u, 8u}) {
    EXPECT_NEAR(null_quantile(w, false, 40000, 11) / trend_critical_value(w), 1.0, 0.05) << "trend, w = " << w;
    EXPECT_NEAR(null_quantile(w, true, 40000, 99991) / step_critical_value(w), 1.0, 0.05) << "step, w = " << w;
  }
  EXPECT_THROW(trend_critical_value(3), std::invalid_argument);
  EXPECT_THROW(step_critical_value(13), std::invalid_argument);
}

TEST(Stationarity, SlopeAndStepOfAKnownWindow) {
  // y = 2 + 0.5 k exactly: drift across 6 cycles = 0.5 x 5 = 2.5, no residual.
  const std::vector<double> line = {2.0, 2.5, 3.0, 3.5, 4.0, 4.5};
  const SeriesTest r = test_series(line, 1e-3);
  EXPECT_NEAR(r.drift, 2.5, 1e-12);
  EXPECT_NEAR(r.mean, 3.25, 1e-12);
  EXPECT_TRUE(std::isinf(r.trend_t));
  EXPECT_FALSE(r.drift_ok);
  // 0, 0, 0, 0, 0, 1: the step sits before the last entry (split 5), its size 1; about the two
  // segments' means nothing scatters, so it is infinitely significant. The slope test alone
  // sees only t = |b| / se(b) with b = 5/35, residuals of the line: not significant.
  const std::vector<double> last = {0, 0, 0, 0, 0, 1};
  const SeriesTest s = test_series(last, 1e-3);
  EXPECT_EQ(s.step_at, 5u);
  EXPECT_DOUBLE_EQ(s.step, 1.0);
  EXPECT_FALSE(s.step_ok);
  // b = 1/7 (Sxy = 2.5, Sxx = 17.5), residual sum of squares 10/21 on 4 degrees of freedom:
  // t = (1/7) / sqrt(10/21 / 4 / 17.5) = sqrt(3), below the critical 4.60 of w = 6.
  EXPECT_TRUE(s.drift_ok);
  EXPECT_NEAR(s.trend_t, std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(s.stationary());
}

TEST(Stationarity, StationaryNoiseIsStationaryAtTheDesignedRate) {
  // Independent scatter: each of the two tests refuses 1 % of windows, so a series is declared
  // stationary in about 98 % of them (tolerance 0: scatter alone decides). 3000 windows.
  int stationary = 0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const std::vector<double> y = noise(6, 1e10, 1e7, 1000u + static_cast<unsigned>(k));
    stationary += test_series(y, 0.0).stationary();
  }
  EXPECT_GT(stationary, n * 96 / 100);
  EXPECT_LT(stationary, n * 995 / 1000);  // the tests do refuse some: they are live
}

TEST(Stationarity, SlowDriftIsRefusedUntilItFallsBelowTheTolerance) {
  // Peak stress 1e10 Pa creeping by 0.1 % per cycle with 0.01 % scatter: drift 0.5 % across a
  // window of 6, 50 times the scatter: refused at tolerance 1e-3.
  std::vector<double> y = noise(30, 0.0, 1e6, 7);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 1e10 * (1.0 + 1e-3 * static_cast<double>(k));
  for (std::size_t end = 6; end <= y.size(); ++end) {
    const SeriesTest r = test_series(std::span<const double>(y).subspan(end - 6, 6), 1e-3);
    EXPECT_FALSE(r.drift_ok) << "window ending at " << end;
    EXPECT_NEAR(r.drift / 5e7, 1.0, 0.15);  // the fit's standard error: 2.4 % of the drift
  }
  // The same creep at 1e-5 per cycle (5e-5 across the window) is below the tolerance of 1e-3:
  // negligible, however clearly it stands out of a scatter of 1e-7.
  std::vector<double> slow = noise(30, 0.0, 1e3, 8);
  for (std::size_t k = 0; k < slow.size(); ++k) slow[k] += 1e10 * (1.0 + 1e-5 * static_cast<double>(k));
  const SeriesTest r = test_series(std::span<const double>(slow).last(6), 1e-3);
  EXPECT_GT(r.trend_t, trend_critical_value(6));
  EXPECT_TRUE(r.drift_ok);
  EXPECT_TRUE(r.stationary());
}

TEST(Stationarity, AStepKeepsTheSeriesNonStationaryUntilItLeavesTheWindow) {
  // Porosity 0.080 up to cycle 12, 0.082 from cycle 13 on (a rearrangement), scatter 1e-5.
  std::vector<double> y = noise(24, 0.0, 1e-5, 3);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += k < 12 ? 0.080 : 0.082;
  const std::size_t w = 6;
  for (std::size_t end = w; end <= y.size(); ++end) {  // window = entries end-w .. end-1
    const bool holds_step = end - w < 12 && end > 12;
    const StationarityVerdict v = test_stationarity({std::span<const double>(y).first(end)}, w, 1e-3);
    EXPECT_EQ(v.stationary, !holds_step) << "window ending at entry " << end - 1;
  }
}

TEST(Stationarity, EverySeriesMustPassAndEachNeedsAFullWindow) {
  const std::vector<double> flat(8, 3.0);
  std::vector<double> stepped(8, 3.0);
  stepped[7] = 3.3;
  EXPECT_TRUE(test_stationarity({flat, flat, flat}, 6, 1e-3).stationary);
  const StationarityVerdict v = test_stationarity({flat, stepped, flat}, 6, 1e-3);
  EXPECT_FALSE(v.stationary);
  EXPECT_TRUE(v.series[0].stationary());
  EXPECT_FALSE(v.series[1].stationary());
  EXPECT_FALSE(test_stationarity({flat, std::span<const double>(flat).first(5)}, 6, 1e-3).stationary);
  // Identical loops (no scatter at all) are stationary; a change of 0.05 % is below the
  // tolerance of 1e-3 and so negligible.
  std::vector<double> tiny(8, 3.0);
  tiny[7] = 3.0015;
  EXPECT_TRUE(test_stationarity({tiny}, 6, 1e-3).stationary);
}

TEST(Stationarity, ARunRecordsTheTestAndStopsAtTheFirstStationaryWindow) {
  Config c = test::small_run_config(60);
  c.loading.max_cycles = 14;
  c.loading.min_cycles = 1;
  c.loading.stationarity_window = 4;
  c.loading.stationarity_tolerance = 0.02;  // loose: the point is the bookkeeping, not physics
  const auto dir = test::fresh_dir("stationarity-run");
  ASSERT_EQ(run_new(c, dir, test::quiet()), 0);
  std::vector<bool> stationary;
  std::int64_t reached = -1;
  std::string criterion;
  for (const ckpt::Event& e : ckpt::read_journal(dir / "journal.jsonl").events) {
    if (e.type == "cycle_completed") stationary.push_back(std::get<bool>(*e.find("stationary")));
    if (e.type == "limit_cycle_reached") {
      reached = std::get<std::int64_t>(*e.find("cycle"));
      criterion = std::get<std::string>(*e.find("criterion"));
    }
  }
  ASSERT_FALSE(stationary.empty());
  // Cycles 1 .. 4 cannot fill a window of 4 cycles from cycle 2 on.
  for (std::size_t k = 0; k < std::min<std::size_t>(4, stationary.size()); ++k) EXPECT_FALSE(stationary[k]);
  if (reached > 0) {
    EXPECT_EQ(criterion, "statistical");
    EXPECT_EQ(static_cast<std::size_t>(reached), stationary.size());  // the run stopped there
    EXPECT_TRUE(stationary.back());
    for (std::size_t k = 0; k + 1 < stationary.size(); ++k) EXPECT_FALSE(stationary[k]);
  } else {
    EXPECT_EQ(stationary.size(), 14u);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gs
