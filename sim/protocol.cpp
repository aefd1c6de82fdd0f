#include "sim/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sim/make_integrator.hpp"
#include "sim/measure.hpp"
#include "sim/stationarity.hpp"
#include "sim/verlet.hpp"

namespace gs {
namespace {

// A value that does not exist yet (the first cycle's loop distance): NaN in the checkpoint,
// null in the journal.
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::Compaction: return "compaction";
    case Phase::Relaxation: return "relaxation";
    case Phase::Loading: return "loading";
    case Phase::Unloading: return "unloading";
    case Phase::Finished: return "finished";
  }
  return "?";
}

Phase phase_from_name(const std::string& name) {
  for (Phase p : {Phase::Compaction, Phase::Relaxation, Phase::Loading, Phase::Unloading, Phase::Finished})
    if (name == phase_name(p)) return p;
  throw std::invalid_argument("unknown protocol phase '" + name + "'");
}

double strain_rate_for(const Config& c, double pressure) {
  // I = rate d sqrt(rho / P) with d = 2 Rav (GDR MiDi 2004): the rate at which the target
  // inertial number holds at pressure P.
  return c.loading.inertial_number * std::sqrt(pressure / c.packing.density) / (2.0 * c.packing.mean_radius);
}

double strain_rate_for(const Config& c) { return strain_rate_for(c, c.loading.reference_pressure); }

Protocol::Protocol(const Config& c, const System& s) : cfg_(c), integrator_(make_integrator(c.integrator)) {
  st_.phase = Phase::Compaction;
  st_.friction = c.contact.friction;
  st_.compaction_y_bottom = s.walls.y_bottom;
  st_.compaction_y_top = s.walls.y_top;
  st_.compaction_speed = c.compaction.approach_speed;
}

Protocol::Protocol(const Config& c, ProtocolState st)
    : cfg_(c), st_(std::move(st)), integrator_(make_integrator(c.integrator)) {}

void Protocol::step(System& s, double y_bottom_next, double y_top_next) {
  try {
    integrator_->step(s, y_bottom_next, y_top_next);
  } catch (const IntegratorFailure& e) {
    throw NumericalFailure(s.step, e.what());
  }
}

void Protocol::steps(System& s, std::span<const WallTarget> targets) {
  try {
    integrator_->steps(s, targets);
  } catch (const IntegratorFailure& e) {
    throw NumericalFailure(s.step, e.what());
  }
}

void Protocol::add_integrator_stats(BoundaryReport& r, const System& s) {
  if (integrator_->method() == IntegratorMethod::Verlet) return;  // one step per dt: nothing to say
  const IntegratorStats st = integrator_->take_stats();
  ckpt::Event e = make_event("integrator_stats");
  e.with("integrator", std::string(integrator_name(integrator_->method())))
      .with("solver", integrator_->description())
      .with("cycle", st_.cycle)
      .with("step", s.step)
      .with("steps", st.steps)
      .with("rejected_steps", st.rejected)
      .with("rhs_evaluations", st.rhs_evaluations)
      .with("resets", st.resets)
      .with("restarts", st.restarts)
      .with("spring_projections", st.projections)
      .with("smallest_step", st.steps > 0 ? st.smallest_step : 0.0)
      .with("largest_step", st.largest_step)
      .with("dt", s.model.dt);
  r.events.push_back(e);
}

void Protocol::sample(System& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const Stress sig = contact_stress(s);
  const WallLoad w = wall_load(s);
  Sample m;
  m.step = s.step;
  m.time = s.time;
  m.eps_yy = st_.height0 > 0 ? (st_.height0 - s.walls.gap()) / st_.height0 : 0.0;
  m.sigma_xx = sig.xx;
  m.sigma_yy = sig.yy;
  m.sigma_xy = sig.xy;
  m.wall_force_bottom = w.bottom;
  m.wall_force_top = w.top;
  m.porosity = void_fraction(s);
  m.coordination = coordination(s);
  m.kinetic_energy = kinetic_energy(s);
  m.phase = st_.phase == Phase::Loading ? 1 : st_.phase == Phase::Unloading ? 2 : 0;
  m.strain_rate = m.phase != 0 ? st_.strain_rate : 0.0;
  record_.samples.push_back(m);
  sampling_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Protocol::steer_interval(double dt) {
  // "inertial": the target I at the pressure of the last sample, P = (sigma_xx + sigma_yy) / 2
  // (the 2D mean stress), floored at P_ref: at the peak (P ~ 16 P_ref in the paper's packing)
  // the walls move 4x faster than at P_ref, while near the end of unloading, where the packing
  // loses its load, they keep the gentle rate of P_ref. The rate changes only at samples, and
  // each interval is a whole number of steps, so the samples stay on the strain grid.
  const Sample& m = record_.samples.back();
  const double P = 0.5 * (m.sigma_xx + m.sigma_yy);
  const double Pref = cfg_.loading.reference_pressure;
  const double rate = cfg_.loading.rate_control == "constant" ? strain_rate_for(cfg_)
                                                              : strain_rate_for(cfg_, std::max(P, Pref));
  const double strain = cfg_.loading.max_strain / static_cast<double>(cfg_.loading.samples_per_branch);
  st_.interval_steps = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(strain / (rate * dt))));
  st_.strain_rate = strain / (static_cast<double>(st_.interval_steps) * dt);
}

std::int64_t Protocol::frame_at(std::int64_t m, bool loading) const {
  // Frame k = 1..N of a branch at the sample that ends interval ceil(k S / N): the first
  // interval end m at which floor(m N / S) reaches k. N <= S (config), so each k has its own
  // sample, the branch's last (m = S) is frame N, and N dividing S gives strains k emax / N.
  const std::int64_t N = cfg_.output.frames_per_branch, S = cfg_.loading.samples_per_branch;
  if (N <= 0 || (m * N) / S == ((m - 1) * N) / S) return -1;
  return (m * N) / S - 1 + (loading ? 0 : N);
}

void Protocol::check_health(const System& s) const {
  const double ke = kinetic_energy(s);
  if (!std::isfinite(ke)) throw NumericalFailure(s.step, "non-finite kinetic energy (NaN or overflow)");
  const double ov = max_relative_overlap(s);
  if (ov > cfg_.safety.max_overlap) {
    std::ostringstream os;
    os << "overlap of " << ov << " x the smaller radius exceeds safety.max_overlap = " << cfg_.safety.max_overlap
       << " (time step too large or loading too fast?)";
    throw NumericalFailure(s.step, os.str());
  }
  const Grains& g = s.grains;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (!(g.y[k] > s.walls.y_bottom && g.y[k] < s.walls.y_top))
      throw NumericalFailure(s.step, "grain " + std::to_string(g.id[k]) + " escaped through a wall");
}

BoundaryReport Protocol::advance(System& s, const std::function<void(const Progress&)>& progress) {
  if (st_.phase == Phase::Compaction || st_.phase == Phase::Relaxation) return compact(s, progress);
  if (st_.phase == Phase::Finished) throw std::logic_error("protocol already finished");
  return branch(s, progress);
}

Protocol::CompactionGaps Protocol::compaction_gaps(const System& s) const {
  // Porosity depends on the wall gap alone, so the length of compaction is known up front:
  // the walls stop at the first step with gap < H* = A_grains / ((1 - psi) W). They close fast
  // through the dilute approach, while the gap exceeds H_a (porosity approach_porosity), then
  // at compaction.wall_speed through the final compaction near jamming.
  const double solid = (1.0 - porosity(s)) * s.walls.width * s.walls.gap();
  const double target = solid / ((1.0 - cfg_.compaction.target_porosity) * s.walls.width);
  const double approach = std::max(target, solid / ((1.0 - cfg_.compaction.approach_porosity) * s.walls.width));
  return {target, approach};
}

double Protocol::compaction_steps_left(const CompactionGaps& gaps, double gap, double dt) const {
  double t = 0.0;
  if (!st_.approach_done) t += std::max(0.0, gap - gaps.approach) / (2.0 * st_.compaction_speed);
  t += std::max(0.0, std::min(gap, gaps.approach) - gaps.target) / (2.0 * cfg_.compaction.wall_speed);
  return t / dt;
}

void Protocol::close_walls(System& s, const CompactionGaps& gaps, const std::function<void(const Progress&)>& progress) {
  const double dt = s.model.dt;
  const std::int64_t check = cfg_.safety.check_interval;
  const double planned = std::max(1.0, compaction_steps_left(gaps, s.walls.gap(), dt));
  const std::int64_t every = std::max<std::int64_t>(1, static_cast<std::int64_t>(planned) / 200);
  s.mu = cfg_.compaction.friction;
  if (st_.phase_step == 0 && !st_.approach_done) sample(s);
  // porosity < psi  <=>  gap < H*: compare the gap, not a fresh O(N) porosity, every step.
  std::int64_t taken = 0;
  std::vector<WallTarget> batch;
  while (s.walls.gap() >= gaps.target) {
    if (!st_.approach_done && s.walls.gap() < gaps.approach) {
      // The approach ends: the final stage starts from where the walls are now.
      st_.approach_done = true;
      st_.approach_step = s.step;
      st_.compaction_y_bottom = s.walls.y_bottom;
      st_.compaction_y_top = s.walls.y_top;
      st_.compaction_speed = cfg_.compaction.wall_speed;
      st_.phase_step = 0;
    }
    // The walls' path is prescribed, so the steps up to the next sample, health check, end of
    // the approach or end of compaction are known before they are taken: one batch. Step by
    // step this is the loop "while gap >= H*: [switch at H_a], step, sample every `every`,
    // check every `check`", with the gap after each step that of its target.
    batch.clear();
    for (std::int64_t ps = st_.phase_step;;) {
      const double shift = st_.compaction_speed * dt * static_cast<double>(++ps);
      const WallTarget w{st_.compaction_y_bottom + shift, st_.compaction_y_top - shift};
      batch.push_back(w);
      const auto m = static_cast<std::int64_t>(batch.size());
      const double gap = w.y_top - w.y_bottom;  // Walls::gap() once the step ends there
      if ((taken + m) % every == 0 || (s.step + m) % check == 0 || gap < gaps.target ||
          (!st_.approach_done && gap < gaps.approach))
        break;
    }
    steps(s, batch);
    st_.phase_step += static_cast<std::int64_t>(batch.size());
    taken += static_cast<std::int64_t>(batch.size());
    if (taken % every == 0) {
      sample(s);
      report_compaction(s, progress, 1.0 - compaction_steps_left(gaps, s.walls.gap(), dt) / planned);
    }
    if (s.step % check == 0) check_health(s);
  }
  sample(s);
  st_.phase = Phase::Relaxation;
  st_.phase_step = 0;
  st_.relax_kinetic0 = kinetic_energy(s);
}

void Protocol::relax(System& s, const std::function<void(const Progress&)>& progress) {
  // Walls at rest until the kinetic energy has dropped by the configured factor.
  const double dt = s.model.dt;
  const std::int64_t check = cfg_.safety.check_interval;
  const double yb = s.walls.y_bottom, yt = s.walls.y_top;
  const std::int64_t max_steps = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(cfg_.compaction.relax_max_time / dt)));
  const std::int64_t relax_every = std::max<std::int64_t>(1, max_steps / 100);
  const double ke_stop = cfg_.compaction.relax_energy_fraction * st_.relax_kinetic0;
  std::vector<WallTarget> still;
  while (st_.phase_step < max_steps) {
    // To the next sample, health check or the time limit in one batch.
    const std::int64_t m = std::min({relax_every - st_.phase_step % relax_every, check - s.step % check,
                                     max_steps - st_.phase_step});
    still.assign(static_cast<std::size_t>(m), WallTarget{yb, yt});
    steps(s, still);
    st_.phase_step += m;
    if (s.step % check == 0) check_health(s);
    if (st_.phase_step % relax_every == 0) {
      sample(s);
      report_compaction(s, progress, static_cast<double>(st_.phase_step) / static_cast<double>(max_steps));
      if (record_.samples.back().kinetic_energy <= ke_stop) break;
    }
  }
  check_health(s);
  sample(s);
}

void Protocol::report_compaction(const System& s, const std::function<void(const Progress&)>& progress,
                                 double fraction) const {
  if (progress) progress({st_.phase, 0, s.step, 0.0, record_.samples.empty() ? 0.0 : record_.samples.back().sigma_yy, fraction});
}

void Protocol::start_cycles(const System& s, ckpt::Event& done) {
  // Strain is measured from this height (Sec. II).
  st_.height0 = s.walls.gap();
  st_.center = 0.5 * (s.walls.y_bottom + s.walls.y_top);
  // The constant rate of P_ref, a whole number of steps per sample (the rate of the first
  // interval of every branch is set from its first sample: steer_interval).
  st_.strain_rate = strain_rate_for(cfg_);
  const std::int64_t S = cfg_.loading.samples_per_branch;
  const double steps_needed = cfg_.loading.max_strain / (st_.strain_rate * s.model.dt);
  st_.branch_steps = S * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(steps_needed / static_cast<double>(S))));
  st_.phase = Phase::Loading;
  st_.phase_step = 0;
  st_.cycle = 0;
  done.with("strain_rate", st_.strain_rate)
      .with("wall_speed", wall_speed())
      .with("branch_steps", st_.branch_steps)
      .with("rate_control", cfg_.loading.rate_control)
      .with("dt", s.model.dt);
}

BoundaryReport Protocol::compact(System& s, const std::function<void(const Progress&)>& progress) {
  const CompactionGaps gaps = compaction_gaps(s);
  if (st_.phase == Phase::Compaction) close_walls(s, gaps, progress);
  ckpt::Event approach = make_event("compaction_approach_done");
  approach.with("step", st_.approach_step)
      .with("approach_speed", cfg_.compaction.approach_speed)
      .with("approach_porosity", cfg_.compaction.approach_porosity)
      .with("wall_speed", cfg_.compaction.wall_speed);
  ckpt::Event walls_stopped = make_event("compaction_walls_stopped");
  walls_stopped.with("step", s.step).with("porosity", porosity(s)).with("kinetic_energy", st_.relax_kinetic0);

  relax(s, progress);

  ckpt::Event done = make_event("compaction_done");
  done.with("step", s.step)
      .with("time", s.time)
      .with("relaxation_steps", st_.phase_step)
      .with("porosity", porosity(s))
      .with("void_fraction", void_fraction(s))
      .with("coordination", coordination(s))
      .with("kinetic_energy", kinetic_energy(s))
      .with("sigma_yy", record_.samples.back().sigma_yy)
      .with("height0", s.walls.gap());
  start_cycles(s, done);
  BoundaryReport r{Boundary::CompactionDone, {}, false};
  if (st_.approach_step >= 0) r.events.push_back(approach);
  r.events.push_back(walls_stopped);
  r.events.push_back(done);
  add_integrator_stats(r, s);
  return r;
}

BoundaryReport Protocol::branch(System& s, const std::function<void(const Progress&)>& progress) {
  const bool loading = st_.phase == Phase::Loading;
  const std::int64_t S = cfg_.loading.samples_per_branch;
  const double emax = cfg_.loading.max_strain;
  const double dt = s.model.dt;
  const std::int64_t check = cfg_.safety.check_interval;
  s.mu = st_.friction;
  if (st_.phase_step == 0) {
    if (loading) {
      ++st_.cycle;
      record_ = CycleRecord{};
    }
    sample(s);
    st_.interval = 0;
    st_.interval_start = 0;
    steer_interval(dt);
  }
  // Interval j of the branch covers the strain fraction [j, j + 1] / S in interval_steps
  // steps; the walls' positions follow from (j, k) alone, so no error accumulates.
  std::vector<WallTarget> batch;
  while (st_.interval < S) {
    // Steps k0 .. k1 of the interval's n in one batch: to its end (a sample) or to the next
    // health check, whichever comes first.
    const std::int64_t n = st_.interval_steps;
    const std::int64_t k0 = st_.phase_step - st_.interval_start + 1;  // 1 .. n
    const std::int64_t k1 = std::min(n, k0 + (check - s.step % check) - 1);
    batch.clear();
    for (std::int64_t k = k0; k <= k1; ++k) {
      const double u = (static_cast<double>(st_.interval) + static_cast<double>(k) / static_cast<double>(n)) /
                       static_cast<double>(S);
      const double eps = emax * (loading ? u : 1.0 - u);
      const double H = st_.height0 * (1.0 - eps);
      batch.push_back({st_.center - 0.5 * H, st_.center + 0.5 * H});
    }
    steps(s, batch);
    st_.phase_step += k1 - k0 + 1;
    if (s.step % check == 0) check_health(s);
    if (k1 == n) {
      ++st_.interval;
      st_.interval_start = st_.phase_step;
      sample(s);
      if (st_.interval < S) steer_interval(dt);
      if (progress) {
        const double f = (static_cast<double>(st_.interval) / static_cast<double>(S) + (loading ? 0.0 : 1.0)) / 2.0;
        progress({st_.phase, st_.cycle, s.step, record_.samples.back().eps_yy, record_.samples.back().sigma_yy, f,
                  frame_at(st_.interval, loading)});
      }
    }
  }
  check_health(s);
  st_.phase_step = 0;
  if (loading) {
    capture_peak(s);
    const Sample& p = record_.samples.back();
    ckpt::Event e = make_event("cycle_peak");
    e.with("cycle", st_.cycle).with("step", s.step).with("eps_yy", p.eps_yy).with("sigma_yy", p.sigma_yy)
        .with("sigma_xx", p.sigma_xx).with("coordination", p.coordination).with("porosity", p.porosity);
    st_.phase = Phase::Unloading;
    return {Boundary::CyclePeak, {e}, false};
  }

  BoundaryReport r{Boundary::CycleCompleted, {cycle_completed_event(s)}, false};
  const bool stationary = limit_cycle_reached(r.events.front());
  add_integrator_stats(r, s);
  if (stationary || st_.cycle >= cfg_.loading.max_cycles) {
    st_.phase = Phase::Finished;
    st_.finish_reason = stationary ? "limit_cycle" : "max_cycles";
    if (stationary) {
      ckpt::Event lc = make_event("limit_cycle_reached");
      lc.with("cycle", st_.cycle).with("criterion", cfg_.loading.stationarity)
          .with("loop_distance", st_.last_loop_distance);
      if (cfg_.loading.stationarity == "loop_distance") lc.with("tolerance", cfg_.loading.loop_tolerance);
      else
        lc.with("window", cfg_.loading.stationarity_window).with("tolerance", cfg_.loading.stationarity_tolerance);
      r.events.push_back(lc);
    }
    r.finished = true;
  } else {
    st_.phase = Phase::Loading;
  }
  return r;
}

ckpt::Event Protocol::cycle_completed_event(const System& s) {
  const std::vector<Sample>& smp = record_.samples;
  std::vector<double> loop;
  loop.reserve(smp.size());
  double peak = 0.0, area = 0.0;
  for (std::size_t k = 0; k < smp.size(); ++k) {
    loop.push_back(smp[k].sigma_yy);
    peak = std::max(peak, std::fabs(smp[k].sigma_yy));
    // Loop area: integral of sigma_yy d eps_yy around the loop (trapezoids), i.e. the energy
    // dissipated per unit volume and cycle [J/m^3]; the branch change carries d eps = 0.
    if (k > 0 && smp[k].phase == smp[k - 1].phase)
      area += 0.5 * (smp[k].sigma_yy + smp[k - 1].sigma_yy) * (smp[k].eps_yy - smp[k - 1].eps_yy);
  }
  // Distance between successive loops sampled on the same strain grid: RMS difference of
  // sigma_yy relative to this loop's peak |sigma_yy|.
  if (st_.previous_loop.size() == loop.size() && peak > 0.0) {
    double sum = 0.0;
    for (std::size_t k = 0; k < loop.size(); ++k) sum += (loop[k] - st_.previous_loop[k]) * (loop[k] - st_.previous_loop[k]);
    st_.last_loop_distance = std::sqrt(sum / static_cast<double>(loop.size())) / peak;
  } else {
    st_.last_loop_distance = kNoValue;  // no earlier loop on this grid: null in the journal
  }
  st_.previous_loop = loop;
  const std::size_t S = static_cast<std::size_t>(cfg_.loading.samples_per_branch);
  const double sigma_peak = smp.size() > S ? smp[S].sigma_yy : 0.0;
  st_.cycle_loop_area.push_back(area);
  st_.cycle_sigma_yy_peak.push_back(sigma_peak);
  st_.cycle_residual_porosity.push_back(smp.back().porosity);

  // Achieved inertial number I = rate 2Rav sqrt(rho / P), P = (sigma_xx + sigma_yy) / 2,
  // at the peak and at half the maximum strain of the loading branch.
  const auto inertial = [&](const Sample& m) {
    const double P = 0.5 * (m.sigma_xx + m.sigma_yy);
    return P > 0 ? m.strain_rate * 2.0 * cfg_.packing.mean_radius * std::sqrt(cfg_.packing.density / P) : kNoValue;
  };
  ckpt::Event e = make_event("cycle_completed");
  e.with("cycle", st_.cycle)
      .with("step", s.step)
      .with("steps", s.step - smp.front().step)
      .with("sigma_yy_peak", sigma_peak)
      .with("loop_area", area)
      .with("loop_distance", st_.last_loop_distance)
      .with("residual_porosity", smp.back().porosity)
      .with("inertial_number_peak", smp.size() > S ? inertial(smp[S]) : kNoValue)
      .with("inertial_number_mid", smp.size() > S / 2 ? inertial(smp[S / 2]) : kNoValue);
  return e;
}

bool Protocol::limit_cycle_reached(ckpt::Event& e) const {
  const Config::Loading& L = cfg_.loading;
  if (L.stationarity == "loop_distance")
    return st_.cycle >= L.min_cycles && st_.last_loop_distance >= 0 && st_.last_loop_distance < L.loop_tolerance;
  // Cycle 1 starts from the compacted state, not from the end of an unloading: its loop is a
  // transient by construction and never enters the window. (A run resumed from a checkpoint
  // that predates the series holds only the cycles since the resume, cycle 1 not among them.)
  const auto from_cycle_2 = [&](const std::vector<double>& v) {
    const std::size_t later = static_cast<std::size_t>(std::max<std::int64_t>(st_.cycle - 1, 0));
    return std::span<const double>(v).last(std::min(v.size(), later));
  };
  const std::size_t w = static_cast<std::size_t>(L.stationarity_window);
  const StationarityVerdict v = test_stationarity(
      {from_cycle_2(st_.cycle_loop_area), from_cycle_2(st_.cycle_sigma_yy_peak),
       from_cycle_2(st_.cycle_residual_porosity)},
      w, L.stationarity_tolerance);
  // The largest significance over the series (statistic / its critical value; <= 1 passes
  // unless the tolerance settles it), for the journal's record of the approach to the limit.
  // A noiseless series makes it infinite; the journal's JSON has no infinity, so it is capped.
  if (from_cycle_2(st_.cycle_loop_area).size() >= w) {
    double worst = 0;
    for (const SeriesTest& t : v.series)
      worst = std::max({worst, t.trend_t / trend_critical_value(w), t.step_t / step_critical_value(w)});
    e.with("stationarity_statistic", std::min(worst, 1e9));
  }
  e.with("stationary", v.stationary);
  return v.stationary && st_.cycle >= L.min_cycles;
}

void Protocol::capture_peak(const System& s) {
  const Grains& g = s.grains;
  const PairList& pl = s.pairs;
  PeakState& peak = record_.peak.emplace();
  peak.cycle = st_.cycle;
  peak.step = s.step;
  peak.time = s.time;
  peak.sample = record_.samples.back();
  peak.walls = s.walls;
  peak.id = to_vector(g.id);
  peak.x = to_vector(g.x);
  peak.y = to_vector(g.y);
  peak.radius = to_vector(g.radius);
  PeakState::Contacts& c = peak.contacts;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.overlap[q] <= 0.0) continue;
    const PairNormal n = pair_normal(s, q);
    c.i.push_back(pl.i[q]);
    c.j.push_back(pl.j[q]);
    c.normal_force.push_back(pl.fn[q]);
    c.tangential_force.push_back(pl.ft[q]);
    c.overlap.push_back(pl.overlap[q]);
    c.branch_x.push_back(n.d * n.nx);
    c.branch_y.push_back(n.d * n.ny);
    c.normal_x.push_back(n.nx);
    c.normal_y.push_back(n.ny);
  }
  PeakState::WallContacts& w = peak.wall_contacts;
  const auto touch = [&](std::size_t k, std::int64_t wall, double fn, double ft, double overlap) {
    if (overlap <= 0.0) return;
    w.grain.push_back(static_cast<std::int64_t>(k));
    w.wall.push_back(wall);
    w.normal_force.push_back(fn);
    w.tangential_force.push_back(ft);
    w.overlap.push_back(overlap);
  };
  for (std::size_t k = 0; k < g.size(); ++k) {
    touch(k, 0, s.wall.fn_bottom[k], s.wall.ft_bottom[k], s.wall.overlap_bottom[k]);
    touch(k, 1, s.wall.fn_top[k], s.wall.ft_top[k], s.wall.overlap_top[k]);
  }
}

}  // namespace gs
