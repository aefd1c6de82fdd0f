#include "sim/stationarity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Indexed by w - kStationarityMinWindow (w = 4 .. 12).
// Trend: the 0.995 quantile of Student's t with w - 2 degrees of freedom (exact values).
constexpr double kTrendCritical[] = {9.9248, 5.8409, 4.6041, 4.0321, 3.7074, 3.4995, 3.3554, 3.2498, 3.1693};
// Step: the 0.99 quantile of max over the split points m = 1 .. w-1 of the two-segment t
// statistic below, for w independent N(0, 1) values; 4e5 draws per w (the quantile's
// Monte Carlo error is about 0.3 %); tests/test_stationarity.cpp re-draws it.
constexpr double kStepCritical[] = {17.562, 9.377, 7.184, 6.161, 5.555, 5.217, 4.906, 4.716, 4.597};

std::size_t table_index(std::size_t w) {
  if (w < kStationarityMinWindow || w > kStationarityMaxWindow)
    throw std::invalid_argument("stationarity window " + std::to_string(w) + " outside [" +
                                std::to_string(kStationarityMinWindow) + ", " +
                                std::to_string(kStationarityMaxWindow) + "]");
  return w - kStationarityMinWindow;
}

double mean_of(std::span<const double> y) {
  double s = 0;
  for (const double v : y) s += v;
  return s / static_cast<double>(y.size());
}

double squares_about(std::span<const double> y, double m) {
  double s = 0;
  for (const double v : y) s += (v - m) * (v - m);
  return s;
}

// |effect| / standard error, where a zero scatter makes any non-zero effect infinitely
// significant (a noiseless series: the tolerance then decides alone).
double t_ratio(double effect, double standard_error) {
  if (standard_error > 0) return std::fabs(effect) / standard_error;
  return effect == 0 ? 0.0 : kInf;
}

}  // namespace

double trend_critical_value(std::size_t w) { return kTrendCritical[table_index(w)]; }
double step_critical_value(std::size_t w) { return kStepCritical[table_index(w)]; }

SeriesTest test_series(std::span<const double> y, double tolerance) {
  const std::size_t w = y.size();
  const std::size_t idx = table_index(w);
  const double n = static_cast<double>(w);
  SeriesTest r;
  r.mean = mean_of(y);
  const double negligible = tolerance * std::fabs(r.mean);

  // Drift: least-squares line y_k = a + b (k - kbar), k = 0 .. w-1. Under independent scatter
  // of variance s^2, b has variance s^2 / Sxx with Sxx = w (w^2 - 1) / 12, and s^2 is
  // estimated by the line's residuals with w - 2 degrees of freedom, so b / se(b) follows
  // Student's t with w - 2 degrees of freedom.
  const double kbar = 0.5 * (n - 1.0);
  const double sxx = n * (n * n - 1.0) / 12.0;
  double sxy = 0;
  for (std::size_t k = 0; k < w; ++k) sxy += (static_cast<double>(k) - kbar) * (y[k] - r.mean);
  const double b = sxy / sxx;
  double ssr_line = 0;
  for (std::size_t k = 0; k < w; ++k) {
    const double e = y[k] - r.mean - b * (static_cast<double>(k) - kbar);
    ssr_line += e * e;
  }
  r.drift = b * (n - 1.0);
  r.trend_t = t_ratio(b, std::sqrt(ssr_line / (n - 2.0) / sxx));
  r.drift_ok = r.trend_t <= kTrendCritical[idx] || std::fabs(r.drift) <= negligible;

  // Step: for each split m, the two segments' means; the scatter is estimated about them
  // (w - 2 degrees of freedom), so a step does not inflate its own yardstick as it would the
  // line's residuals (a step in the last cycle is invisible to the slope test: t = 1.7 for
  // 0, 0, 0, 0, 1). The largest t over the splits is compared with its own null quantile.
  for (std::size_t m = 1; m < w; ++m) {
    const std::span<const double> a = y.first(m), c = y.subspan(m);
    const double ma = mean_of(a), mc = mean_of(c);
    const double s2 = (squares_about(a, ma) + squares_about(c, mc)) / (n - 2.0);
    const double se = std::sqrt(s2 * (1.0 / static_cast<double>(m) + 1.0 / static_cast<double>(w - m)));
    const double t = t_ratio(mc - ma, se);
    if (m == 1 || t > r.step_t) r.step_t = t, r.step = mc - ma, r.step_at = m;
  }
  r.step_ok = r.step_t <= kStepCritical[idx] || std::fabs(r.step) <= negligible;
  return r;
}

StationarityVerdict test_stationarity(const std::vector<std::span<const double>>& series, std::size_t window,
                                      double tolerance) {
  StationarityVerdict v;
  v.stationary = !series.empty();
  for (const std::span<const double> s : series) {
    if (s.size() < window) {
      v.stationary = false;
      v.series.push_back({});
      continue;
    }
    v.series.push_back(test_series(s.last(window), tolerance));
    v.stationary = v.stationary && v.series.back().stationary();
  }
  return v;
}

}  // namespace gs
