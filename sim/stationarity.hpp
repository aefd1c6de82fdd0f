#pragma once
// Is the hysteresis loop stationary? A test on the statistics of the last cycles
// (docs/MODEL.md, "Limit cycle"): for each per-cycle series (loop area, peak sigma_yy,
// residual porosity) over a window of the last w cycles, neither a linear drift nor a step
// stands out of the cycle-to-cycle scatter, or what stands out is below a relative tolerance.
// Pure functions of the series: the protocol keeps the series, this decides.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace gs {

// Window lengths for which the critical values below are tabulated.
inline constexpr std::size_t kStationarityMinWindow = 4;
inline constexpr std::size_t kStationarityMaxWindow = 12;

// Two-sided critical values at significance 1 % under independent Gaussian scatter, for a
// window of w cycles: the slope's t statistic (Student t, w - 2 degrees of freedom) and the
// largest of the w - 1 two-segment t statistics (Monte Carlo, see stationarity.cpp).
double trend_critical_value(std::size_t w);
double step_critical_value(std::size_t w);

// One series over the window.
struct SeriesTest {
  double mean = 0;          // over the window
  double drift = 0;         // fitted change across the window, slope x (w - 1)
  double trend_t = 0;       // |slope| / its standard error (residuals of the line)
  double step = 0;          // the largest two-segment mean difference (at step_at)
  double step_t = 0;        // its t statistic (residuals about the two segments' means)
  std::size_t step_at = 0;  // the step lies between window entries step_at - 1 and step_at
  bool drift_ok = false;    // trend_t <= critical, or |drift| <= tolerance x |mean|
  bool step_ok = false;     // step_t <= critical, or |step| <= tolerance x |mean|
  bool stationary() const { return drift_ok && step_ok; }
};

// Tests the window y (w = y.size() in [kStationarityMinWindow, kStationarityMaxWindow]);
// `tolerance` is the relative change below which a drift or a step is negligible whatever
// the scatter (it also settles series without scatter: identical loops).
SeriesTest test_series(std::span<const double> y, double tolerance);

struct StationarityVerdict {
  bool stationary = false;
  std::vector<SeriesTest> series;  // one per input series, in order
};

// Every series over its last `window` entries (the caller passes only cycles that may count:
// the first cycle, which starts from the compacted state, is not one). Not stationary while a
// series has fewer than `window` entries.
StationarityVerdict test_stationarity(const std::vector<std::span<const double>>& series, std::size_t window,
                                      double tolerance);

}  // namespace gs
