// The protocol's rate control: the two-stage compaction and the inertial-number steering of
// the cycles' strain rate. Small systems through the runner; the assertions are the laws the
// protocol promises, derived below, not its arithmetic repeated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "run_fixtures.hpp"
#include "sim/protocol.hpp"
#include "app/runner.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

using test::quiet;

Config steered_config() {
  Config c = test::small_run_config();
  c.loading.max_cycles = 1;
  c.loading.min_cycles = 1;
  c.loading.inertial_number = 1e-2;
  // P_ref well below the peak pressure of these packings (~1e10 Pa at eps = 0.1), so that
  // the steering has a range to act over.
  c.loading.reference_pressure = 5e8;
  return c;
}

struct Samples {
  std::vector<double> eps, sxx, syy, rate;
  std::vector<std::int64_t> phase, step;
};

Samples cycle_samples(const fs::path& run, int cycle) {
  char name[32];
  std::snprintf(name, sizeof name, "cycle-%04d.h5", cycle);
  const ckpt::Checkpoint c = ckpt::read(run / "checkpoints" / name);
  const ckpt::Group& g = c.group("samples");
  return {g.doubles("eps_yy", "/samples"),      g.doubles("sigma_xx", "/samples"),
          g.doubles("sigma_yy", "/samples"),    g.doubles("strain_rate", "/samples"),
          g.integers("phase", "/samples"),      g.integers("step", "/samples")};
}

// A numeric field of an event, whether the journal stored it as an integer or a real.
double num(const ckpt::Event& e, const char* key) {
  const ckpt::EventValue* v = e.find(key);
  if (!v) return std::nan("");
  if (const auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(v)) return *d;
  return std::nan("");
}

double dt_of(const fs::path& run) {
  for (const auto& e : ckpt::read_journal(run / "journal.jsonl").events)
    if (e.type == "packing_generated") return num(e, "dt");
  return 0.0;
}

}  // namespace

// Inertial steering. Between samples j-1 and j the walls move at the rate that holds the
// target inertial number I at the pressure of sample j-1, P = (sigma_xx + sigma_yy) / 2,
// floored at P_ref:  rate* = I sqrt(max(P, P_ref) / rho) / (2 Rav).  The interval (strain
// emax / S) is a whole number n = ceil(x) of steps, x = emax / (S rate* dt), so the achieved
// rate emax / (S n dt) = rate* x / n with n - 1 < x <= n lies in (rate* (n - 1) / n, rate*]:
// the achieved I sits less than 1/n below the target. Samples land exactly on the strain grid
// emax j / S.
TEST(RateControl, InertialRateHoldsTheTargetAtEachSamplesPressureAndSamplesStayOnTheGrid) {
  const Config c = steered_config();
  const fs::path run = test::fresh_dir("steered");
  ASSERT_EQ(run_new(c, run, quiet()), 0);
  const Samples m = cycle_samples(run, 1);
  const double dt = dt_of(run);
  ASSERT_GT(dt, 0.0);
  const std::int64_t S = c.loading.samples_per_branch;
  ASSERT_EQ(m.eps.size(), static_cast<std::size_t>(2 * (S + 1)));
  const double emax = c.loading.max_strain, rho = c.packing.density, d = 2.0 * c.packing.mean_radius;
  double fastest = 0.0, slowest = 1e300;
  for (std::size_t k = 0; k < m.eps.size(); ++k) {
    const bool loading = m.phase[k] == 1;
    const std::size_t j = loading ? k : k - static_cast<std::size_t>(S + 1);  // index in branch
    const double grid = emax * (loading ? static_cast<double>(j) : static_cast<double>(S - static_cast<std::int64_t>(j))) /
                        static_cast<double>(S);
    EXPECT_NEAR(m.eps[k], grid, 1e-12) << "sample " << k;
    if (j == 0) continue;  // a branch's first sample ends no interval of that branch
    const double P = std::max(0.5 * (m.sxx[k - 1] + m.syy[k - 1]), c.loading.reference_pressure);
    const double target = c.loading.inertial_number * std::sqrt(P / rho) / d;
    const double n = static_cast<double>(m.step[k] - m.step[k - 1]);
    EXPECT_DOUBLE_EQ(m.rate[k] * n * dt, emax / static_cast<double>(S)) << "sample " << k;
    EXPECT_LE(m.rate[k], target * (1 + 1e-12)) << "sample " << k;
    EXPECT_GT(m.rate[k], target * (n - 1) / n) << "sample " << k;
    fastest = std::max(fastest, m.rate[k]);
    slowest = std::min(slowest, m.rate[k]);
  }
  // The peak pressure is many times P_ref: the walls there are faster than at P_ref by about
  // sqrt(P_peak / P_ref) (> 2 here), and never slower than the rate of P_ref.
  const double at_ref = c.loading.inertial_number * std::sqrt(c.loading.reference_pressure / rho) / d;
  EXPECT_GT(fastest, 2.0 * at_ref);
  EXPECT_GT(slowest, 0.9 * at_ref);
  fs::remove_all(run);
}

// The constant rate: every interval the same whole number of steps, n = ceil(emax / (S r dt))
// with r the rate of P_ref; the branch takes S n steps.
TEST(RateControl, ConstantRateIsTheRateOfTheReferencePressure) {
  Config c = steered_config();
  c.loading.rate_control = "constant";
  const fs::path run = test::fresh_dir("constant");
  ASSERT_EQ(run_new(c, run, quiet()), 0);
  const Samples m = cycle_samples(run, 1);
  const double dt = dt_of(run);
  const double r = c.loading.inertial_number * std::sqrt(c.loading.reference_pressure / c.packing.density) /
                   (2.0 * c.packing.mean_radius);
  const double strain = c.loading.max_strain / static_cast<double>(c.loading.samples_per_branch);
  const double n = std::ceil(strain / (r * dt));
  for (std::size_t k = 1; k < m.rate.size(); ++k) {
    if (m.phase[k] != m.phase[k - 1]) continue;
    EXPECT_EQ(static_cast<double>(m.step[k] - m.step[k - 1]), n) << "sample " << k;
    EXPECT_DOUBLE_EQ(m.rate[k], strain / (n * dt));
  }
  fs::remove_all(run);
}

// Two-stage compaction. Both walls close at approach_speed while the gap exceeds
// H_a = A_s / ((1 - psi_a) W) (A_s the grains' area), then at wall_speed down to
// H* = A_s / ((1 - psi) W). Each stage's length in steps follows from the gaps alone:
// stage 1 ends at the first step with gap < H_a, i.e. after ceil((H0 - H_a) / (2 v_a dt))
// steps (within one step: the crossing step is where the comparison flips), stage 2 likewise.
TEST(Compaction, ApproachThenFinalCompactionTakeTheStepsTheirGapsAndSpeedsGive) {
  Config c = test::small_run_config();
  c.loading.max_cycles = 1;
  c.loading.min_cycles = 1;
  c.compaction.approach_speed = 30.0;
  c.compaction.wall_speed = 10.0;
  c.compaction.approach_porosity = 0.3;
  const fs::path run = test::fresh_dir("approach");
  RunOptions o = quiet();
  o.stop_after_cycle = 0;
  ASSERT_EQ(run_new(c, run, o), 0);
  const auto events = ckpt::read_journal(run / "journal.jsonl").events;
  std::int64_t approach = -1, stopped = -1;
  double porosity0 = -1, dt = 0;
  for (const auto& e : events) {
    if (e.type == "packing_generated") {
      porosity0 = num(e, "porosity");
      dt = num(e, "dt");
    }
    if (e.type == "compaction_approach_done") approach = static_cast<std::int64_t>(num(e, "step"));
    if (e.type == "compaction_walls_stopped") stopped = static_cast<std::int64_t>(num(e, "step"));
  }
  ASSERT_GT(approach, 0);
  ASSERT_GT(stopped, approach);
  const double W = c.packing.width * c.packing.mean_radius;
  const double H0 = c.packing.height * c.packing.mean_radius;
  const double solid = (1.0 - porosity0) * W * H0;
  const double Ha = solid / ((1.0 - c.compaction.approach_porosity) * W);
  const double Hs = solid / ((1.0 - c.compaction.target_porosity) * W);
  const double n1 = std::ceil((H0 - Ha) / (2.0 * c.compaction.approach_speed * dt));
  EXPECT_NEAR(static_cast<double>(approach), n1, 1.0);
  // Stage 2 starts from the gap G at the switch, below H_a by less than one approach step
  // (2 v_a dt), and takes ceil((G - H*) / (2 v dt)) steps: between n2 - v_a / v and n2 + 1 for
  // n2 = (H_a - H*) / (2 v dt).
  const double n2 = (Ha - Hs) / (2.0 * c.compaction.wall_speed * dt);
  const double taken = static_cast<double>(stopped - approach);
  EXPECT_GE(taken, n2 - c.compaction.approach_speed / c.compaction.wall_speed - 1.0);
  EXPECT_LE(taken, n2 + 1.0);
  fs::remove_all(run);
}
