#include "analyzer/analyze.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analyzer/clusters.hpp"
#include "analyzer/fabric.hpp"
#include "analyzer/hysteresis.hpp"
#include "analyzer/network.hpp"
#include "analyzer/orientation.hpp"
#include "analyzer/packing.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/run_directory.hpp"
#include "gs/version.hpp"

namespace fs = std::filesystem;

namespace gs::analysis {
namespace {

// The porosity the simulator sampled at the cycle's maximum compression.
double sample_porosity_at_peak(const Samples& s) {
  std::optional<std::size_t> at;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.phase[k] == kLoading && (!at || s.eps_yy[k] >= s.eps_yy[*at])) at = k;
  return at ? s.porosity[*at] : std::nan("");
}

void add_run(const RunData& run, const Cycle& chosen, Report& r) {
  const RunParameters& p = run.parameters;
  r.scalar("run", "grains", static_cast<double>(p.grains), "1", "grains N");
  r.scalar("run", "polydispersity", p.polydispersity, "1", "polydispersity delta: radii uniform in Rav [1-delta, 1+delta]");
  r.scalar("run", "friction", p.friction, "1", "micro friction mu during cycling");
  r.scalar("run", "mean_radius", p.mean_radius, "m", "mean grain radius Rav");
  r.scalar("run", "max_strain", p.max_strain, "1", "eps_yy at the peak of each cycle");
  r.scalar("run", "normal_stiffness", p.normal_stiffness, "Pa", "k_n (N/m per m of thickness)");
  r.scalar("run", "tangential_stiffness", p.tangential_stiffness, "Pa", "k_s (N/m per m of thickness)");
  r.scalar("run", "loop_tolerance", p.loop_tolerance, "1", "the run's own limit-cycle tolerance (loading.loop_tolerance)");
  r.scalar("run", "first_cycle", static_cast<double>(run.cycles.front().cycle), "1", "first checkpoint's cycle");
  r.scalar("run", "last_cycle", static_cast<double>(run.cycles.back().cycle), "1", "last checkpoint's cycle");
  r.scalar("run", "analysed_cycle", static_cast<double>(chosen.cycle), "1",
           "the cycle whose peak and loading branch are analysed (modulus fit, packing, Sec. IV)");
  r.text("run", "run_dir", fs::absolute(run.dir).lexically_normal().string());
  r.text("run", "run_id", run.run_id);
  r.text("run", "analysed_checkpoint", chosen.file.string());
  r.text("run", "producer", gs::kProducer);
}

}  // namespace

const Cycle& choose_cycle(const RunData& run, const std::string& which) {
  const Cycle& last = run.cycles.back();
  if (last.cycle < 1)
    throw BadInput("run " + run.dir.string() + ": no loading cycle yet (only " + last.file.filename().string() +
                   ", the compaction)");
  if (which == "last") return last;
  std::int64_t n = -1;
  try {
    std::size_t used = 0;
    n = std::stoll(which, &used);
    if (used != which.size()) n = -1;
  } catch (const std::exception&) {
    n = -1;
  }
  if (n < 0) throw BadInput("--cycle " + which + ": expected a cycle number or 'last'");
  const std::string file = ckpt::checkpoint_path(run.dir, n).string();
  if (n == 0) throw BadInput("--cycle 0: " + file + " is the compaction, it has no loading cycle and no group /peak");
  for (const Cycle& c : run.cycles)
    if (c.cycle == n) return c;
  throw BadInput("--cycle " + which + ": no checkpoint " + file + " (the run has cycles " +
                 std::to_string(std::max<std::int64_t>(1, run.cycles.front().cycle)) + ".." +
                 std::to_string(last.cycle) + ")");
}

std::string analysis_cache_key(const std::string& checkpoint_name, const std::string& checkpoint_digest,
                               const AnalyzeOptions& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf, " | cycle %s, tolerance %s, fit %.17g-%.17g, peak window %.17g | ", o.cycle.c_str(),
                o.tolerance ? std::to_string(*o.tolerance).c_str() : "run", o.modulus.fit_lo, o.modulus.fit_hi,
                o.modulus.peak_strain_fraction);
  return checkpoint_name + " " + checkpoint_digest + buf + gs::kProducer;
}

Report analyze_run(const RunData& run, const Cycle& chosen, const AnalyzeOptions& o) {
  Report report;
  add_run(run, chosen, report);
  const double tolerance = o.tolerance ? *o.tolerance : run.parameters.loop_tolerance;
  add_hysteresis(run, tolerance, report);
  add_modulus(run, chosen, o.modulus, report);
  add_packing(*chosen.peak, sample_porosity_at_peak(chosen.samples), report);
  // Section IV at the same peak: force network by branch vector (IV.A), orientations and the
  // fits of Eqs. (2)-(3) (IV.B), and beyond the paper the fabric and the sub-network clusters.
  add_network(*chosen.peak, report);
  add_orientation(*chosen.peak, report);
  add_fabric(*chosen.peak, report);
  add_clusters(*chosen.peak, report);
  // The input's identity: the analysed checkpoint by its name and verified digest.
  const ckpt::Checkpoint c = ckpt::read(chosen.file);
  const auto d = c.root.find(ckpt::names::root::state_digest);
  const std::string digest = d != c.root.end() && std::holds_alternative<std::string>(d->second)
                                 ? std::get<std::string>(d->second) : "";
  report.text("run", "cache_key", analysis_cache_key(ckpt::checkpoint_relative(chosen.file.filename().string()), digest, o));
  return report;
}

}  // namespace gs::analysis
