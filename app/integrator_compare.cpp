// compare-integrators: one state, five integrations, deviations against the reference.
#include "app/integrator_compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

#include "app/config_file.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/json.hpp"
#include "sim/generate.hpp"
#include "sim/make_integrator.hpp"
#include "sim/measure.hpp"
#include "app/packing_file.hpp"
#include "app/packing_input.hpp"
#include "sim/protocol.hpp"
#include "app/snapshot.hpp"
#include "sim/verlet.hpp"
#include "sim/forces.hpp"

namespace gs {

namespace {

// The walls' velocities of the phase that comes after the protocol state p.
void phase_motion(const ProtocolState& p, CompareStart& out) {
  const double w = 0.5 * p.strain_rate * p.height0;
  switch (p.phase) {
    case Phase::Loading:
      out.v_bottom = w, out.v_top = -w, out.motion = "loading";
      break;
    case Phase::Unloading:
      out.v_bottom = -w, out.v_top = w, out.motion = "unloading";
      break;
    case Phase::Compaction:
      out.v_bottom = p.compaction_speed, out.v_top = -p.compaction_speed, out.motion = "compaction";
      break;
    default:
      out.v_bottom = out.v_top = 0.0, out.motion = "at rest";
  }
  // The cycles run with the cycles' friction (a compaction checkpoint still holds mu = 0).
  if (p.phase == Phase::Loading || p.phase == Phase::Unloading) out.system.mu = p.friction;
}

}  // namespace

CompareStart compare_start(const std::string& path) {
  CompareStart out;
  out.source = path;
  if (std::filesystem::path(path).extension() == ".h5") {
    const ckpt::Checkpoint c = ckpt::read(path);
    const std::string config = ckpt::names::hdf5_path(ckpt::names::root::kGroup, ckpt::names::root::config);
    const auto cfg_attr = c.root.find(ckpt::names::root::config);
    if (cfg_attr == c.root.end() || !std::holds_alternative<std::string>(cfg_attr->second))
      throw ckpt::CheckpointError(path, "attribute " + config, "missing: the checkpoint does not carry its configuration");
    Config cfg = parse_config(std::get<std::string>(cfg_attr->second), path + ":" + config);
    cfg.integrator = Config::Integrator{};  // the start state only; integrators are chosen here
    Restored r = restore(c, cfg, path);
    out.system = std::move(r.system);
    phase_motion(r.protocol, out);
    return out;
  }
  // A configuration: make the packing and compact it with Verlet, as `run` does.
  Config cfg = load_config(path);
  cfg.integrator = Config::Integrator{};
  Rng rng(cfg.packing.seed);
  Packing p = cfg.packing.file.empty() ? random_packing(cfg, rng) : read_packing_file(cfg);
  const double r_min = *std::min_element(p.grains.radius.begin(), p.grains.radius.end());
  out.system = make_system(make_model(cfg, r_min), std::move(p.grains), p.walls);
  out.system.mu = cfg.compaction.friction;
  Protocol proto(cfg, out.system);
  proto.advance(out.system, nullptr);  // compaction and relaxation
  phase_motion(proto.state(), out);
  return out;
}

Deviation deviation(const System& a, const System& b) {
  Deviation d;
  const Grains& ga = a.grains;
  const Grains& gb = b.grains;
  const double W = a.walls.width;
  for (std::size_t k = 0; k < ga.size(); ++k) {
    d.position = std::max(d.position, std::hypot(periodic_dx(ga.x[k] - gb.x[k], W), ga.y[k] - gb.y[k]));
    d.velocity = std::max(d.velocity, std::hypot(ga.vx[k] - gb.vx[k], ga.vy[k] - gb.vy[k]));
    d.spin = std::max(d.spin, ga.radius[k] * std::fabs(ga.omega[k] - gb.omega[k]));
    // Wall contacts: normal and tangential force of each grain's two walls.
    d.contact_force = std::max(d.contact_force, std::hypot(a.wall.fn_bottom[k] - b.wall.fn_bottom[k],
                                                           a.wall.ft_bottom[k] - b.wall.ft_bottom[k]));
    d.contact_force = std::max(d.contact_force, std::hypot(a.wall.fn_top[k] - b.wall.fn_top[k],
                                                           a.wall.ft_top[k] - b.wall.ft_top[k]));
  }
  // Grain pairs by (i, j): the force vector on i; a pair missing from one side has no force.
  std::map<std::pair<std::int32_t, std::int32_t>, std::pair<double, double>> fa;
  for (std::size_t p = 0; p < a.pairs.size(); ++p)
    if (a.pairs.overlap[p] > 0.0) fa[{a.pairs.i[p], a.pairs.j[p]}] = {pair_fx(a, p), pair_fy(a, p)};
  for (std::size_t p = 0; p < b.pairs.size(); ++p) {
    if (b.pairs.overlap[p] <= 0.0) continue;
    auto it = fa.find({b.pairs.i[p], b.pairs.j[p]});
    double fx = 0.0, fy = 0.0;
    if (it != fa.end()) {
      std::tie(fx, fy) = it->second;
      fa.erase(it);
    }
    d.contact_force = std::max(d.contact_force, std::hypot(fx - pair_fx(b, p), fy - pair_fy(b, p)));
  }
  for (const auto& [key, f] : fa) d.contact_force = std::max(d.contact_force, std::hypot(f.first, f.second));
  return d;
}

namespace {

// Advance a copy of the start by `steps` steps of dt with the given integrator.
CompareRun integrate(const CompareStart& start, Integrator& integrator, double dt, std::int64_t steps) {
  CompareRun run;
  run.method = integrator.method();
  run.description = integrator.description();
  run.step = dt;
  System s = start.system;
  s.model.dt = dt;
  // Every run starts from the same forces: the law at the state (springs held, true velocities)
  // with the walls already in their prescribed motion.
  s.walls.v_bottom = start.v_bottom;
  s.walls.v_top = start.v_top;
  SpringRates scratch;
  compute_forces_and_spring_rates(s, scratch);
  s.step = 0;
  s.time = 0.0;
  const double yb0 = s.walls.y_bottom, yt0 = s.walls.y_top;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    integrator.step(s, yb0 + start.v_bottom * t, yt0 + start.v_top * t);
  }
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.stats = integrator.take_stats();
  run.final = std::move(s);
  return run;
}

double log2_ratio(double a, double b) { return (a > 0.0 && b > 0.0) ? std::log2(a / b) : NAN; }

}  // namespace

Comparison compare_integrators(const CompareStart& start, const CompareOptions& opt) {
  if (!sundials_available())
    throw std::runtime_error("SUNDIALS is unavailable in this build (GS_WITH_SUNDIALS=OFF or not found)");
  Comparison c;
  c.source = start.source;
  c.motion = start.motion;
  c.grains = start.system.grains.size();
  c.contacts = static_cast<std::size_t>(contacts_in_force(start.system));
  c.dt = start.system.model.dt;
  c.contact_time = contact_time_of(start.system);
  const double T = opt.time > 0.0 ? opt.time : opt.periods * c.contact_time;
  c.steps = std::max<std::int64_t>(1, std::llround(T / c.dt));
  c.time = static_cast<double>(c.steps) * c.dt;
  c.v_bottom = start.v_bottom;
  c.v_top = start.v_top;
  c.tolerance = opt.tolerance;

  for (int refine : {1, 2, 4}) {
    VerletIntegrator verlet;
    CompareRun r = integrate(start, verlet, c.dt / refine, c.steps * refine);
    r.name = refine == 1 ? "verlet dt" : "verlet dt/" + std::to_string(refine);
    c.runs.push_back(std::move(r));
  }
  for (IntegratorMethod m : {IntegratorMethod::Arkode, IntegratorMethod::Cvode}) {
    Config::Integrator settings;
    settings.method = m;
    settings.relative_tolerance = opt.reference_tolerance;
    settings.absolute_tolerance = opt.reference_tolerance / 100.0;
    std::unique_ptr<Integrator> integrator = make_integrator(settings);
    CompareRun r = integrate(start, *integrator, c.dt, c.steps);
    r.name = integrator_name(m);
    c.runs.push_back(std::move(r));
  }

  // The reference: ARKODE's Dormand-Prince at the tight tolerance (a one-step method restarts
  // cleanly after each kink of the right-hand side); CVODE at the same tolerance tells how well
  // the reference is resolved.
  c.reference = "arkode";
  const System& ref = c.runs[3].final;
  for (CompareRun& r : c.runs) {
    const Deviation d = deviation(r.final, ref);
    r.position = d.position;
    r.velocity = d.velocity;
    r.spin = d.spin;
    r.contact_force = d.contact_force;
    r.stress_yy = std::fabs(contact_stress(r.final).yy - contact_stress(ref).yy);
  }

  // Scales of the reference state.
  double overlap_sum = 0.0;
  std::int64_t in_contact = 0;
  for (std::size_t p = 0; p < ref.pairs.size(); ++p)
    if (ref.pairs.overlap[p] > 0.0) {
      overlap_sum += ref.pairs.overlap[p];
      ++in_contact;
      c.max_contact_force = std::max(c.max_contact_force, std::hypot(pair_fx(ref, p), pair_fy(ref, p)));
    }
  for (std::size_t k = 0; k < ref.grains.size(); ++k) {
    c.max_speed = std::max(c.max_speed, std::hypot(ref.grains.vx[k], ref.grains.vy[k]));
    c.max_contact_force = std::max({c.max_contact_force, std::hypot(ref.wall.fn_bottom[k], ref.wall.ft_bottom[k]),
                                    std::hypot(ref.wall.fn_top[k], ref.wall.ft_top[k])});
  }
  c.mean_overlap = in_contact ? overlap_sum / static_cast<double>(in_contact) : 0.0;
  c.sigma_yy = contact_stress(ref).yy;

  // Observed orders of Verlet.
  const CompareRun &v1 = c.runs[0], &v2 = c.runs[1], &v4 = c.runs[2];
  const Deviation d12 = deviation(v1.final, v2.final), d24 = deviation(v2.final, v4.final);
  c.order_position[0] = log2_ratio(v1.position, v2.position);
  c.order_position[1] = log2_ratio(v2.position, v4.position);
  c.order_position[2] = log2_ratio(d12.position, d24.position);
  c.order_velocity[0] = log2_ratio(v1.velocity, v2.velocity);
  c.order_velocity[1] = log2_ratio(v2.velocity, v4.velocity);
  c.order_velocity[2] = log2_ratio(d12.velocity, d24.velocity);
  c.order_force[0] = log2_ratio(v1.contact_force, v2.contact_force);
  c.order_force[1] = log2_ratio(v2.contact_force, v4.contact_force);
  c.order_force[2] = log2_ratio(d12.contact_force, d24.contact_force);

  c.within_tolerance = c.max_contact_force > 0.0 ? v1.contact_force <= opt.tolerance * c.max_contact_force
                                                  : v1.contact_force == 0.0;
  const CompareRun& cv = c.runs[4];
  c.reference_resolved = cv.position <= 0.1 * v4.position && cv.velocity <= 0.1 * v4.velocity &&
                         cv.contact_force <= 0.1 * v4.contact_force;
  return c;
}

namespace {

std::string num(double x, const char* fmt = "%.3e") {
  if (!std::isfinite(x)) return "-";  // a value that does not exist, as everywhere on the console
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

double ratio(double a, double b) { return b > 0.0 ? a / b : NAN; }

}  // namespace

std::string comparison_text(const Comparison& c) {
  std::ostringstream o;
  const double tc = c.contact_time;
  o << "compare-integrators: " << c.grains << " grains, " << c.contacts << " contacts in force, from " << c.source << "\n";
  o << "  walls: " << c.motion << " (v_bottom " << num(c.v_bottom, "%.4g") << " m/s, v_top " << num(c.v_top, "%.4g")
    << " m/s)\n";
  o << "  T = " << num(c.time) << " s = " << num(c.time / tc, "%.3f") << " t_c (t_c = " << num(tc)
    << " s, smallest pair); configured dt = " << num(c.dt) << " s = " << num(c.dt / tc, "%.4f") << " t_c, "
    << c.steps << " steps\n";
  o << "  reference: " << c.reference << " (" << c.runs[3].description << ")\n\n";
  char line[400];
  std::snprintf(line, sizeof line, "%-12s %8s %7s %8s %8s %8s %10s %10s %8s   %10s %10s %10s %10s %10s\n", "integrator",
                "dt[t_c]", "steps", "rejected", "restarts", "rhs", "h_min[t_c]", "h_max[t_c]", "wall[s]", "dx/overlap",
                "dv[m/s]", "r dw[m/s]", "df/f_max", "dsyy/syy");
  o << line;
  for (const CompareRun& r : c.runs) {
    std::snprintf(line, sizeof line, "%-12s %8.5f %7lld %8lld %8lld %8lld %10.3e %10.3e %8.3f   %10.3e %10.3e %10.3e %10.3e %10.3e\n",
                  r.name.c_str(), r.step / tc, static_cast<long long>(r.stats.steps),
                  static_cast<long long>(r.stats.rejected), static_cast<long long>(r.stats.resets + r.stats.restarts),
                  static_cast<long long>(r.stats.rhs_evaluations),
                  r.stats.smallest_step / tc, r.stats.largest_step / tc, r.wall_seconds, ratio(r.position, c.mean_overlap),
                  r.velocity, r.spin, ratio(r.contact_force, c.max_contact_force), ratio(r.stress_yy, std::fabs(c.sigma_yy)));
    o << line;
  }
  o << "\n  scales at T (reference): mean overlap " << num(c.mean_overlap) << " m, largest speed " << num(c.max_speed)
    << " m/s, largest contact force " << num(c.max_contact_force) << " N/m, sigma_yy " << num(c.sigma_yy) << " Pa\n";
  o << "  observed order of Verlet, log2 e(h)/e(h/2) against the reference for h = dt, dt/2 (and reference-free "
       "Richardson):\n";
  const auto orders = [&](const char* what, const double* p) {
    o << "    " << what << num(p[0], "%.2f") << "  " << num(p[1], "%.2f") << "  (Richardson " << num(p[2], "%.2f") << ")\n";
  };
  orders("positions:      ", c.order_position);
  orders("velocities:     ", c.order_velocity);
  orders("contact forces: ", c.order_force);
  if (!c.reference_resolved)
    o << "  note: ARKODE and CVODE differ by more than a tenth of Verlet's error at dt/4, so the reference limits "
         "the orders above; tighten --rtol\n";
  o << "  verdict: at the configured dt = " << num(c.dt / tc, "%.4f") << " t_c the contact forces deviate from the reference by "
    << num(ratio(c.runs[0].contact_force, c.max_contact_force), "%.2e") << " of the largest contact force: "
    << (c.within_tolerance ? "within" : "NOT within") << " the tolerance " << num(c.tolerance, "%.2g") << "\n";
  return o.str();
}

std::string comparison_json(const Comparison& c) {
  json::rj::StringBuffer out;
  json::PrettyWriter w(out);
  w.SetIndent(' ', 2);
  const auto orders = [&](const char* name, const double* p) {
    json::key(w, name);
    w.StartObject();
    json::number_field(w, "dt", p[0]);
    json::number_field(w, "dt/2", p[1]);
    json::number_field(w, "richardson", p[2]);
    w.EndObject();
  };
  w.StartObject();
  json::field(w, "source", c.source);
  json::field(w, "motion", c.motion);
  json::field(w, "grains", static_cast<std::int64_t>(c.grains));
  json::field(w, "contacts", static_cast<std::int64_t>(c.contacts));
  json::number_field(w, "contact_time", c.contact_time);
  json::number_field(w, "dt", c.dt);
  json::number_field(w, "dt_over_contact_time", c.dt / c.contact_time);
  json::number_field(w, "time", c.time);
  json::field(w, "steps", static_cast<std::int64_t>(c.steps));
  json::number_field(w, "v_bottom", c.v_bottom);
  json::number_field(w, "v_top", c.v_top);
  json::field(w, "reference", c.reference);
  json::key(w, "scales");
  w.StartObject();
  json::number_field(w, "mean_overlap", c.mean_overlap);
  json::number_field(w, "max_speed", c.max_speed);
  json::number_field(w, "max_contact_force", c.max_contact_force);
  json::number_field(w, "sigma_yy", c.sigma_yy);
  w.EndObject();
  json::key(w, "runs");
  w.StartArray();
  for (const CompareRun& r : c.runs) {
    w.StartObject();
    json::field(w, "name", r.name);
    json::field(w, "integrator", integrator_name(r.method));
    json::field(w, "description", r.description);
    json::number_field(w, "step", r.step);
    json::number_field(w, "wall_seconds", r.wall_seconds);
    json::field(w, "steps", r.stats.steps);
    json::field(w, "rejected_steps", r.stats.rejected);
    json::field(w, "rhs_evaluations", r.stats.rhs_evaluations);
    json::field(w, "resets", r.stats.resets);
    json::field(w, "restarts", r.stats.restarts);
    json::field(w, "spring_projections", r.stats.projections);
    json::number_field(w, "smallest_step", r.stats.steps ? r.stats.smallest_step : NAN);
    json::number_field(w, "largest_step", r.stats.largest_step);
    json::key(w, "deviation");
    w.StartObject();
    json::number_field(w, "position", r.position);
    json::number_field(w, "velocity", r.velocity);
    json::number_field(w, "spin_times_radius", r.spin);
    json::number_field(w, "contact_force", r.contact_force);
    json::number_field(w, "sigma_yy", r.stress_yy);
    json::number_field(w, "position_over_mean_overlap", ratio(r.position, c.mean_overlap));
    json::number_field(w, "contact_force_over_max", ratio(r.contact_force, c.max_contact_force));
    json::number_field(w, "sigma_yy_relative", ratio(r.stress_yy, std::fabs(c.sigma_yy)));
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  json::key(w, "verlet_order");
  w.StartObject();
  orders("position", c.order_position);
  orders("velocity", c.order_velocity);
  orders("contact_force", c.order_force);
  w.EndObject();
  json::key(w, "reference_resolved");
  w.Bool(c.reference_resolved);
  json::number_field(w, "tolerance", c.tolerance);
  json::key(w, "dt_within_tolerance");
  w.Bool(c.within_tolerance);
  w.EndObject();
  return std::string(out.GetString(), out.GetSize()) + "\n";
}

}  // namespace gs
