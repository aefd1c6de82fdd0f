#pragma once
// Ensembles of runs (granular-analyze --sweep): the runs' own analyses (analyze.hpp) grouped
// by (delta, mu) into means, standard deviations and standard errors of the mean, and the
// tables behind the paper's figures with error bars (Figs. 1, 2, 3, 5, 7, 8, 9 and the
// convergence of the loops). docs/ANALYSIS.md, section "Sweeps".
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analyzer/report.hpp"

namespace gs::analysis {

struct RunAnalysis {
  RunAnalysis() = default;
  RunAnalysis(std::string run_name, Report analysis, std::optional<bool> finished_stationary = std::nullopt)
      : name(std::move(run_name)), report(std::move(analysis)), stationary(finished_stationary) {}

  std::string name;                   // the run directory's name (DIR/runs/NAME)
  Report report;                      // its analysis (analyze_run, or read back from results.h5)
  std::optional<bool> stationary;     // finished at the limit cycle (the journal's finish_reason);
                                      // unknown when not given
};

struct EnsembleOptions {
  // The fixed stress level of K_at_stress [Pa]; NaN: half the smallest peak sigma_yy of the
  // ensemble, so that every run's loading branch reaches it.
  double k_stress = std::numeric_limits<double>::quiet_NaN();
  double length_bin = 0.05;           // bin width of l / 2Rav in the ensemble Fig. 3
};

// Mean, sample standard deviation (n - 1) and standard error of the mean (std / sqrt n) of the
// finite values; NaN where undefined (std and sem need n >= 2).
struct Stats {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  double sem = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};
Stats stats(const std::vector<double>& values);

// K (Eq. 1) on the loading branch of the analysed cycle at sigma_yy = stress, linearly
// interpolated in sigma_yy between the samples of table modulus/curves around the first
// crossing; NaN when the branch does not reach it.
double k_at_stress(const Report& run, double stress);

// The quantities averaged per (delta, mu): output name, section, scalar name.
struct Quantity {
  const char* name;
  const char* section;
  const char* scalar;
};
const std::vector<Quantity>& ensemble_quantities();

// Tables: ensemble/points (one row per (delta, mu): runs, runs_stationary (NaN when no run's
// flag is known) and QUANTITY_mean, _std, _sem), ensemble/runs (one row per run: its (delta,
// mu), stationary 1/0/NaN, the quantities), ensemble/fn_by_length (Fig. 3),
// ensemble/orientation (Figs. 7-8), ensemble/convergence (loop distance per cycle),
// ensemble/trend_delta/QUANTITY (slope of the quantity against delta per mu, over the runs)
// and ensemble/trend_mu/QUANTITY (against mu per delta); section "ensemble" (runs, points,
// k_stress).
Report aggregate(const std::vector<RunAnalysis>& runs, const EnsembleOptions& options = {});

}  // namespace gs::analysis
