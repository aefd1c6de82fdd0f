// granular-analyze --sweep's aggregation (analyzer/ensemble.hpp) against hand-made run
// analyses whose means, standard deviations and standard errors are known on paper, and the
// round trip of a run's analysis through results.h5 (the per-run cache).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "analyzer/ensemble.hpp"
#include "analyzer/output.hpp"

namespace fs = std::filesystem;
using namespace gs::analysis;

namespace {

// A run analysis with the scalars the ensemble reads; the rest NaN.
RunAnalysis run(double delta, double mu, double K, double Z) {
  RunAnalysis r;
  r.name = "delta" + std::to_string(delta) + "_mu" + std::to_string(mu);
  r.report.scalar("run", "polydispersity", delta, "1", "");
  r.report.scalar("run", "friction", mu, "1", "");
  r.report.scalar("modulus", "K_peak", K, "Pa", "");
  r.report.scalar("modulus", "sigma_yy_peak", 10.0, "Pa", "");
  r.report.scalar("modulus", "cycle", 2, "1", "");
  r.report.scalar("packing", "Z", Z, "1", "");
  // Loading branch of cycle 2: sigma 0, 4, 8 with K 1, 3, 5 (and a cycle-1 row to be ignored).
  Table c;
  c.add("cycle", "1", {1, 2, 2, 2, 2});
  c.add("branch", "1", {1, 1, 1, 1, 2});
  c.add("sigma_yy", "Pa", {5, 0, 4, 8, 5});
  c.add("K", "Pa", {100, 1, 3, 5 + K * 0, 100});
  r.report.tables["modulus/curves"] = c;
  Table f;  // Fig. 3 bins of this run
  f.add("mean_l_over_2rav", "1", {0.91, 1.04});
  f.add("fn_over_mean", "1", {2.0 * Z, 0.5});
  f.add("count", "1", {10, 30});
  r.report.tables["network/fn_by_length"] = f;
  return r;
}

const std::vector<double>& col(const Report& r, const std::string& table, const std::string& name) {
  const Table& t = r.tables.at(table);
  for (std::size_t k = 0; k < t.names.size(); ++k)
    if (t.names[k] == name) return t.columns[k];
  throw std::runtime_error("no column " + name);
}

}  // namespace

TEST(Ensemble, StatsOfKnownValues) {
  // 1, 2, 3: mean 2, sample variance ((1)^2 + 0 + 1^2) / 2 = 1, std 1, sem 1/sqrt(3).
  const Stats s = stats({1, 2, 3, std::nan("")});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std, 1.0);
  EXPECT_DOUBLE_EQ(s.sem, 1.0 / std::sqrt(3.0));
  const Stats one = stats({5});
  EXPECT_DOUBLE_EQ(one.mean, 5.0);
  EXPECT_TRUE(std::isnan(one.std));
}

TEST(Ensemble, MeansPerDeltaMuFromHandMadeRuns) {
  // (0.3, 0.1): K = 1e11, 2e11, 3e11 -> mean 2e11, std 1e11, sem 1e11/sqrt 3; Z = 4, 4, 5.
  // (0.5, 0.1): a single run, no error.
  const std::vector<RunAnalysis> runs = {run(0.3, 0.1, 1e11, 4), run(0.5, 0.1, 5e10, 3.5), run(0.3, 0.1, 3e11, 4),
                                         run(0.3, 0.1, 2e11, 5)};
  const Report e = aggregate(runs);
  const auto& delta = col(e, "ensemble/points", "delta");
  ASSERT_EQ(delta.size(), 2u);
  EXPECT_DOUBLE_EQ(delta[0], 0.3);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/points", "runs")[0], 3);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/points", "K_peak_mean")[0], 2e11);
  EXPECT_NEAR(col(e, "ensemble/points", "K_peak_std")[0], 1e11, 1e-4);
  EXPECT_NEAR(col(e, "ensemble/points", "K_peak_sem")[0], 1e11 / std::sqrt(3.0), 1e-4);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/points", "Z_mean")[0], 13.0 / 3.0);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/points", "K_peak_mean")[1], 5e10);
  EXPECT_TRUE(std::isnan(col(e, "ensemble/points", "K_peak_sem")[1]));
  // K at the fixed stress: default half the smallest peak (10 Pa) = 5 Pa, between the samples
  // (4, 3) and (8, 5): K = 3 + 2 (5 - 4) / 4 = 3.5 in every run.
  EXPECT_DOUBLE_EQ(e.scalars.at("ensemble").at("k_stress").value, 5.0);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/points", "K_at_stress_mean")[0], 3.5);
  EXPECT_TRUE(std::isnan(k_at_stress(runs[0].report, 9.0)));  // beyond the branch
  // The trend of K against delta at mu = 0.1 over the four runs: (0.3: 1, 3, 2; 0.5: 0.5) e11,
  // least squares through the mean 2e11 at 0.3 and 0.5e11 at 0.5: slope -7.5e11.
  EXPECT_NEAR(col(e, "ensemble/trend_delta/K_peak", "slope")[0], -7.5e11, 1e-1);
}

TEST(Ensemble, FnByLengthIsPooledByCountOnCommonBins) {
  // Two runs at one (delta, mu): bin (0.90, 0.95] holds Fn/<Fn> = 8 (Z = 4) and 10 (Z = 5),
  // 10 contacts each -> pooled 9, runs' sem |10 - 8| / 2 = 1.
  const Report e = aggregate({run(0.3, 0.1, 1e11, 4), run(0.3, 0.1, 1e11, 5)});
  const auto& l = col(e, "ensemble/fn_by_length", "l_over_2rav");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_NEAR(l[0], 0.925, 1e-12);
  EXPECT_NEAR(l[1], 1.025, 1e-12);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/fn_by_length", "fn_over_mean")[0], 9.0);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/fn_by_length", "fn_over_mean_sem")[0], 1.0);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/fn_by_length", "contacts")[0], 20.0);
  EXPECT_DOUBLE_EQ(col(e, "ensemble/fn_by_length", "fn_over_mean")[1], 0.5);
}

TEST(Ensemble, RunAnalysisRoundTripsThroughResultsH5) {
  const RunAnalysis a = run(0.3, 0.1, 1e11, 4);
  Report r = a.report;
  r.scalars["modulus"]["K_peak"].error = 2.5;
  r.text("run", "cache_key", "checkpoints/cycle-0002.h5 abc");
  const fs::path file = fs::temp_directory_path() / ("gs-ensemble-rt-" + std::to_string(getpid()) + ".h5");
  write_results_h5(r, file);
  const Report back = read_results_h5(file);
  fs::remove(file);
  EXPECT_DOUBLE_EQ(back.scalars.at("modulus").at("K_peak").value, 1e11);
  EXPECT_DOUBLE_EQ(back.scalars.at("modulus").at("K_peak").error, 2.5);
  EXPECT_EQ(back.scalars.at("modulus").at("K_peak").unit, "Pa");
  EXPECT_LT(back.scalars.at("packing").at("Z").error, 0);  // not applicable stays so
  EXPECT_EQ(back.texts.at("run").at("cache_key"), "checkpoints/cycle-0002.h5 abc");
  EXPECT_EQ(back.tables.at("modulus/curves").columns, r.tables.at("modulus/curves").columns);
  EXPECT_EQ(back.tables.at("network/fn_by_length").names, r.tables.at("network/fn_by_length").names);
  // The ensemble of the read-back analysis equals that of the original.
  const auto a1 = aggregate({RunAnalysis{"x", back}}).tables.at("ensemble/points").columns;
  const auto a2 = aggregate({RunAnalysis{"x", r}}).tables.at("ensemble/points").columns;
  ASSERT_EQ(a1.size(), a2.size());
  for (std::size_t c = 0; c < a1.size(); ++c) {
    ASSERT_EQ(a1[c].size(), a2[c].size());
    for (std::size_t k = 0; k < a1[c].size(); ++k)
      EXPECT_TRUE(a1[c][k] == a2[c][k] || (std::isnan(a1[c][k]) && std::isnan(a2[c][k]))) << c << " " << k;
  }
}
