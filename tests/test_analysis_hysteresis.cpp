// Hysteresis convergence against loops whose area and distance are known on paper.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analyzer/hysteresis.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::analysis {
namespace {

using test::loop_samples;
using test::LoopShape;
using test::straight_loop;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Loading along sigma = a + k eps, unloading along sigma = k eps, eps in [0, 0.1]: a
// parallelogram with two vertical sides of length a at eps = 0 and 0.1, so its area is
// a x 0.1. With a = 2e8 Pa: 2e7 J/m^3. Trapezoids are exact on straight segments and the
// vertical sides (d eps = 0) add nothing, on any grid.
TEST(LoopArea, ParallelogramLoopHasItsExactArea) {
  for (const std::size_t S : {1u, 7u, 100u}) {
    const Samples s = loop_samples(straight_loop(1e11, 0, 1e11, 0, 2e8), S);
    EXPECT_NEAR(loop_area(s), 2e7, 2e7 * 1e-12) << "S = " << S;
  }
}

// Unloading back along the loading path encloses nothing: no energy is dissipated.
TEST(LoopArea, ElasticLoopDissipatesNothing) {
  const LoopShape elastic{[](double e) { return 3e11 * e * e + 1e10 * e; }, [](double) { return 0.0; },
                          [](double e) { return 3e11 * e * e + 1e10 * e; }, [](double) { return 0.0; }};
  EXPECT_NEAR(loop_area(loop_samples(elastic)), 0.0, 1e-6);
}

// A loop traversed the other way round (unloading above loading) has the opposite sign.
TEST(LoopArea, ReversedLoopHasNegativeArea) {
  const Samples s = loop_samples(straight_loop(1e11, 0, 1e11, 0, -2e8));
  EXPECT_NEAR(loop_area(s), -2e7, 2e7 * 1e-12);
}

TEST(LoopDistance, IdenticalLoopsAreAtDistanceZero) {
  const Samples a = loop_samples(straight_loop(2e11, 8e10, 1.5e11, 6e10, 1e9));
  EXPECT_EQ(loop_distance(a, a), 0.0);
}

// sigma_yy = 1 GPa everywhere, then 1.25 GPa everywhere: RMS difference 0.25 GPa over a peak
// of 1.25 GPa, distance 0.2.
TEST(LoopDistance, ScaledConstantLoopHasKnownDistance) {
  const auto one_gpa = [](double) { return 1e9; };
  const Samples a = loop_samples(LoopShape{one_gpa, one_gpa, one_gpa, one_gpa});
  Samples b = a;
  for (double& v : b.sigma_yy) v *= 1.25;
  EXPECT_NEAR(loop_distance(a, b), 0.2, 1e-15);
}

// sigma_later = lambda sigma_earlier: the difference is (lambda - 1) sigma_earlier, so
// d = (lambda - 1) RMS(sigma_earlier) / (lambda max sigma_earlier) = (1 - 1/lambda) RMS / max.
TEST(LoopDistance, ScaledLoopHasKnownDistance) {
  const Samples a = loop_samples(straight_loop(1e11, 0, 1e11, 0, 2e8));
  Samples b = a;
  for (double& v : b.sigma_yy) v *= 2.0;
  double sum = 0, peak = 0;
  for (double v : a.sigma_yy) {
    sum += v * v;
    peak = std::max(peak, v);
  }
  const double rms_over_max = std::sqrt(sum / static_cast<double>(a.size())) / peak;
  EXPECT_NEAR(loop_distance(a, b), 0.5 * rms_over_max, 1e-15);
}

// Grids that differ: the earlier loop's branches are interpolated onto the later strains.
// Straight branches interpolate exactly, so the same loop on another grid is at distance 0;
// shifting the later loop up by 1e8 Pa makes every difference 1e8 Pa, and its largest stress
// is the top of its loading branch, 2e8 + 1e11 x 0.1 + 1e8 Pa.
TEST(LoopDistance, DifferentGridsAreComparedByInterpolation) {
  const LoopShape shape = straight_loop(1e11, 4e10, 8e10, 3e10, 2e8);
  const Samples coarse = loop_samples(shape, 10), fine = loop_samples(shape, 37);
  EXPECT_NEAR(loop_distance(coarse, fine), 0.0, 1e-14);
  Samples shifted = fine;
  for (double& v : shifted.sigma_yy) v += 1e8;
  const double peak = 2e8 + 1e11 * 0.1 + 1e8;  // top of the shifted loading branch
  EXPECT_NEAR(loop_distance(coarse, shifted), 1e8 / peak, 1e-13);
}

TEST(LoopDistance, LoopWithoutStressHasNoDistance) {
  const Samples zero = loop_samples(straight_loop(0, 0, 0, 0, 0));
  EXPECT_TRUE(std::isnan(loop_distance(zero, zero)));
}

// d = -, 0.02, 5e-4, 2e-3, 8e-4, 5e-4 with tolerance 1e-3: cycle 3 dips below but cycle 4
// rises again, so the loops stay below only from cycle 5 on.
TEST(LimitCycle, IsTheFirstCycleFromWhichLoopsStayBelowTheTolerance) {
  const std::vector<std::int64_t> cycles{1, 2, 3, 4, 5, 6};
  EXPECT_EQ(limit_cycle(cycles, {kNaN, 0.02, 5e-4, 2e-3, 8e-4, 5e-4}, 1e-3), 5);
  EXPECT_EQ(limit_cycle(cycles, {kNaN, 0.02, 5e-4, 2e-3, 8e-4, 5e-4}, 3e-3), 3);
  EXPECT_FALSE(limit_cycle(cycles, {kNaN, 0.02, 5e-4, 2e-3, 8e-4, 5e-3}, 1e-3).has_value());
  EXPECT_FALSE(limit_cycle({1}, {kNaN}, 1e-3).has_value());
}

// The synthetic run's loading branch is sigma_yy = 1e9 + a_k eps with a_k = 2e11 (1 + 1/k) in
// cycle k, its unloading branch the same in every cycle, on 21 + 21 samples eps_j = 0.1 j / 20.
// Successive loops differ on loading only, by (a_k - a_k-1) eps = -2e11 eps / (k (k - 1)), so
//   d_k = 2e11 / (k (k-1)) sqrt(sum_j eps_j^2 / 42) / (1e9 + 0.1 a_k),
// sum_j eps_j^2 = 0.01 x 2870 / 400 = 0.07175: d_2..d_6 = 0.133, 0.0498, 0.0265, 0.0165, 0.0113.
// With tolerance 0.02 the limit cycle is 5. The residual porosity is the last sample's,
// 0.15 + 0.01 at eps = 0 on unloading (loop_samples).
TEST(AddHysteresis, TabulatesEveryCycleAndFindsTheLimitCycle) {
  RunData run;
  for (std::int64_t k = 0; k <= 6; ++k) {
    const ckpt::Checkpoint c = test::synthetic_checkpoint(k);
    Cycle cy;
    cy.cycle = k;
    const auto& g = c.groups.at("samples");
    Samples& s = cy.samples;
    s.eps_yy = std::get<std::vector<double>>(g.columns.at("eps_yy"));
    s.sigma_yy = std::get<std::vector<double>>(g.columns.at("sigma_yy"));
    s.sigma_xx = std::get<std::vector<double>>(g.columns.at("sigma_xx"));
    s.porosity = std::get<std::vector<double>>(g.columns.at("porosity"));
    s.phase = std::get<std::vector<std::int64_t>>(g.columns.at("phase"));
    run.cycles.push_back(cy);
  }
  Report r;
  const auto limit = add_hysteresis(run, 0.02, r);
  const Table& t = r.tables.at("hysteresis/cycles");
  ASSERT_EQ(t.rows(), 6u);
  EXPECT_EQ(t.names[0], "cycle");
  EXPECT_EQ(t.columns[0].front(), 1.0);
  EXPECT_EQ(t.names[5], "residual_porosity");
  EXPECT_NEAR(t.columns[5][3], 0.16, 1e-15);
  EXPECT_EQ(t.names[6], "loop_distance");
  EXPECT_TRUE(std::isnan(t.columns[6][0]));  // no loop before the first
  for (std::size_t n = 1; n < 6; ++n) {
    const double k = static_cast<double>(n + 1);
    const double d = 2e11 / (k * (k - 1)) * std::sqrt(0.07175 / 42.0) / (1e9 + 0.1 * 2e11 * (1 + 1 / k));
    EXPECT_NEAR(t.columns[6][n], d, 1e-12) << "cycle " << k;
  }
  EXPECT_EQ(limit, 5);
  EXPECT_EQ(r.scalars.at("hysteresis").at("limit_cycle").value, 5.0);
  EXPECT_EQ(r.tables.at("hysteresis/loops").rows(), 6u * 42u);
  // No finish_reason: the run has not finished, so it is not (yet) stationary.
  EXPECT_EQ(r.scalars.at("hysteresis").at("stationary").value, 0.0);
  EXPECT_TRUE(std::isnan(r.scalars.at("hysteresis").at("stationary_cycle").value));

  // The run's own verdict, whatever the loop distance says: stationary at its last cycle.
  run.finish_reason = "limit_cycle";
  run.parameters.stationarity = "statistical";
  Report s;
  add_hysteresis(run, 0.02, s);
  EXPECT_EQ(s.scalars.at("hysteresis").at("stationary").value, 1.0);
  EXPECT_EQ(s.scalars.at("hysteresis").at("stationary_cycle").value, 6.0);
  EXPECT_EQ(s.texts.at("hysteresis").at("stationarity"), "statistical criterion: stationary at cycle 6");
  run.finish_reason = "max_cycles";
  Report m;
  add_hysteresis(run, 0.02, m);
  EXPECT_EQ(m.scalars.at("hysteresis").at("stationary").value, 0.0);
}

}  // namespace
}  // namespace gs::analysis
