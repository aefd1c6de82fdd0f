#include "analyzer/hysteresis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool in_loop(std::int64_t phase) { return phase == 1 || phase == 2; }

struct Branch {
  std::vector<double> eps, sigma;  // sorted by eps, for interpolation
};

Branch branch(const Samples& s, std::int64_t phase) {
  std::vector<std::pair<double, double>> pts;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.phase[k] == phase) pts.emplace_back(s.eps_yy[k], s.sigma_yy[k]);
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Branch b;
  for (const auto& [e, sg] : pts) {
    b.eps.push_back(e);
    b.sigma.push_back(sg);
  }
  return b;
}

// Linear interpolation on a sorted grid; NaN outside it.
double interpolate(const Branch& b, double eps) {
  if (b.eps.empty() || eps < b.eps.front() || eps > b.eps.back()) return kNaN;
  const auto hi = std::lower_bound(b.eps.begin(), b.eps.end(), eps);
  const std::size_t k = static_cast<std::size_t>(hi - b.eps.begin());
  if (b.eps[k] == eps || k == 0) return b.sigma[k];
  const double t = (eps - b.eps[k - 1]) / (b.eps[k] - b.eps[k - 1]);
  return b.sigma[k - 1] + t * (b.sigma[k] - b.sigma[k - 1]);
}

// Both loops sample the same strains in the same order and phases: the simulator's grid.
bool same_grid(const Samples& a, const Samples& b) {
  if (a.size() != b.size()) return false;
  double scale = 0;
  for (double e : b.eps_yy) scale = std::max(scale, std::fabs(e));
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a.phase[k] != b.phase[k] || std::fabs(a.eps_yy[k] - b.eps_yy[k]) > 1e-9 * scale) return false;
  return true;
}

}  // namespace

double loop_area(const Samples& s) {
  std::vector<std::size_t> loop;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (in_loop(s.phase[k])) loop.push_back(k);
  double area = 0;
  // Trapezoids around the closed polygon: sum 1/2 (sigma_a + sigma_b)(eps_b - eps_a), the
  // last segment closing the loop back to the first sample.
  for (std::size_t n = 0; n < loop.size(); ++n) {
    const std::size_t a = loop[n], b = loop[(n + 1) % loop.size()];
    area += 0.5 * (s.sigma_yy[a] + s.sigma_yy[b]) * (s.eps_yy[b] - s.eps_yy[a]);
  }
  return area;
}

double loop_peak_stress(const Samples& s) {
  double peak = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.size(); ++k)
    if (in_loop(s.phase[k])) peak = std::max(peak, s.sigma_yy[k]);
  return std::isfinite(peak) ? peak : kNaN;
}

double residual_porosity(const Samples& s) { return s.size() ? s.porosity.back() : kNaN; }

double loop_distance(const Samples& earlier, const Samples& later) {
  double peak = 0;
  for (std::size_t k = 0; k < later.size(); ++k)
    if (in_loop(later.phase[k])) peak = std::max(peak, std::fabs(later.sigma_yy[k]));
  if (!(peak > 0)) return kNaN;
  double sum = 0;
  std::size_t n = 0;
  if (same_grid(earlier, later)) {
    for (std::size_t k = 0; k < later.size(); ++k) {
      if (!in_loop(later.phase[k])) continue;
      const double d = later.sigma_yy[k] - earlier.sigma_yy[k];
      sum += d * d;
      ++n;
    }
  } else {
    const Branch branches[2] = {branch(earlier, 1), branch(earlier, 2)};
    for (std::size_t k = 0; k < later.size(); ++k) {
      if (!in_loop(later.phase[k])) continue;
      const double before = interpolate(branches[later.phase[k] - 1], later.eps_yy[k]);
      if (std::isnan(before)) continue;
      const double d = later.sigma_yy[k] - before;
      sum += d * d;
      ++n;
    }
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) / peak : kNaN;
}

std::optional<std::int64_t> limit_cycle(const std::vector<std::int64_t>& cycles, const std::vector<double>& distance,
                                        double tolerance) {
  std::optional<std::int64_t> from;
  for (std::size_t n = 0; n < cycles.size() && n < distance.size(); ++n) {
    if (std::isnan(distance[n])) continue;
    if (distance[n] < tolerance) {
      if (!from) from = cycles[n];
    } else {
      from.reset();
    }
  }
  return from;
}

std::optional<std::int64_t> add_hysteresis(const RunData& run, double tolerance, Report& report) {
  std::vector<double> cycle, area, peak, sxx_peak, residual, distance, peak_porosity;
  std::vector<std::int64_t> cycles;
  std::vector<double> l_cycle, l_eps, l_sxx, l_syy, l_por, l_phase;
  const Samples* previous = nullptr;
  for (const Cycle& c : run.cycles) {
    if (c.cycle < 1) continue;  // cycle 0 is the compaction, not a loop
    const Samples& s = c.samples;
    cycles.push_back(c.cycle);
    cycle.push_back(static_cast<double>(c.cycle));
    area.push_back(loop_area(s));
    peak.push_back(loop_peak_stress(s));
    residual.push_back(residual_porosity(s));
    distance.push_back(previous ? loop_distance(*previous, s) : kNaN);
    // The sample at maximum compression (largest strain of the loading branch).
    std::size_t at = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s.phase[k] == 1 && s.eps_yy[k] >= s.eps_yy[at]) at = k;
    sxx_peak.push_back(s.size() ? s.sigma_xx[at] : kNaN);
    peak_porosity.push_back(s.size() ? s.porosity[at] : kNaN);
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (!in_loop(s.phase[k])) continue;
      l_cycle.push_back(static_cast<double>(c.cycle));
      l_eps.push_back(s.eps_yy[k]);
      l_sxx.push_back(s.sigma_xx[k]);
      l_syy.push_back(s.sigma_yy[k]);
      l_por.push_back(s.porosity[k]);
      l_phase.push_back(static_cast<double>(s.phase[k]));
    }
    previous = &s;
  }
  const std::optional<std::int64_t> limit = limit_cycle(cycles, distance, tolerance);

  Table t;
  t.description = "per loading cycle: loop area, peak stress, porosities and the distance to the previous loop";
  t.add("cycle", "1", cycle);
  t.add("loop_area", "J/m^3", area);
  t.add("sigma_yy_peak", "Pa", peak);
  t.add("sigma_xx_at_peak", "Pa", sxx_peak);
  t.add("porosity_at_peak", "1", peak_porosity);
  t.add("residual_porosity", "1", residual);
  t.add("loop_distance", "1", distance);
  report.tables["hysteresis/cycles"] = std::move(t);

  Table loops;
  loops.description = "every loop's stress-strain samples (phase 1 loading, 2 unloading)";
  loops.add("cycle", "1", l_cycle);
  loops.add("phase", "1", l_phase);
  loops.add("eps_yy", "1", l_eps);
  loops.add("sigma_xx", "Pa", l_sxx);
  loops.add("sigma_yy", "Pa", l_syy);
  loops.add("porosity", "1", l_por);
  report.tables["hysteresis/loops"] = std::move(loops);

  const std::string sec = "hysteresis";
  report.scalar(sec, "cycles", static_cast<double>(cycles.size()), "1", "loading cycles in the run");
  report.scalar(sec, "tolerance", tolerance, "1", "limit-cycle tolerance on the loop distance");
  report.scalar(sec, "limit_cycle", limit ? static_cast<double>(*limit) : kNaN, "1",
                "first cycle from which every loop distance is below the tolerance (NaN: not reached)");
  if (!cycles.empty()) {
    report.scalar(sec, "last_loop_distance", distance.back(), "1",
                  "RMS sigma_yy difference of the last two loops / peak |sigma_yy| of the last");
    report.scalar(sec, "last_loop_area", area.back(), "J/m^3",
                  "energy dissipated per unit volume in the last cycle (closed integral of sigma_yy d eps_yy)");
    report.scalar(sec, "last_sigma_yy_peak", peak.back(), "Pa", "largest sigma_yy of the last loop");
    report.scalar(sec, "last_residual_porosity", residual.back(), "1", "porosity at the end of the last unloading");
  }
  report.text(sec, "limit_cycle",
              limit ? "reached at cycle " + std::to_string(*limit)
                    : "not reached: the loop distance does not stay below the tolerance");
  // The run's own verdict, by the criterion it ran with (loading.stationarity): a run stops at
  // its first stationary cycle, so that is its last.
  const bool stationary = run.finish_reason == "limit_cycle";
  report.scalar(sec, "stationary", stationary ? 1.0 : 0.0, "1",
                "1 when the run ended on a stationary loop by its own criterion (loading.stationarity), else 0");
  report.scalar(sec, "stationary_cycle", stationary && !cycles.empty() ? static_cast<double>(cycles.back()) : kNaN, "1",
                "the cycle at which the run's criterion found the loop stationary (NaN: not reached)");
  report.text(sec, "stationarity",
              run.parameters.stationarity + " criterion: " +
                  (stationary ? "stationary at cycle " + std::to_string(cycles.back())
                              : run.finish_reason.empty() ? "the run has not finished"
                                                           : "not stationary (" + run.finish_reason + ")"));
  return limit;
}

}  // namespace gs::analysis
