#include "sim/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/verlet.hpp"

namespace gs {

void IntegratorStats::add_step(double h) {
  ++steps;
  smallest_step = std::min(smallest_step, h);
  largest_step = std::max(largest_step, h);
}

IntegratorStats Integrator::take_stats() {
  IntegratorStats s = stats_;
  stats_ = IntegratorStats{};
  return s;
}

void VerletIntegrator::step(System& s, double y_bottom_next, double y_top_next) {
  advance(s, y_bottom_next, y_top_next);
  // One force evaluation per step, of fixed length: the statistics are bookkeeping only.
  stats_.add_step(s.model.dt);
  ++stats_.rhs_evaluations;
}

void VerletIntegrator::steps(System& s, std::span<const WallTarget> targets) {
  advance_steps(s, targets);
  for (std::size_t k = 0; k < targets.size(); ++k) stats_.add_step(s.model.dt);
  stats_.rhs_evaluations += static_cast<std::int64_t>(targets.size());
}

double contact_time_of(const System& s) {
  const auto& m = s.grains.mass;
  const double m_min = m.empty() ? 0.0 : *std::min_element(m.begin(), m.end());
  return std::numbers::pi * std::sqrt(0.5 * m_min / s.model.kn);
}

}  // namespace gs
