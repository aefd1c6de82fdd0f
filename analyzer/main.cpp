// granular-analyze RUN [--cycle N|last] [--out DIR]: every measure of Secs. III-IV from a run
// directory, offline. Reads the run through the checkpoint contract only, writes summary.json,
// one CSV per table, results.h5 and the figures into DIR (default RUN/analysis) through a
// staging directory, and prints a short summary. Exit codes: 0 success (also when the figures
// cannot be drawn: the data are written and the reason is printed), 1 failure while writing,
// 2 bad usage or bad input (missing, foreign or damaged checkpoint, wrong format version,
// a cycle that does not exist), in which case nothing is written.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "analyzer/clusters.hpp"
#include "analyzer/fabric.hpp"
#include "analyzer/hysteresis.hpp"
#include "analyzer/modulus.hpp"
#include "analyzer/network.hpp"
#include "analyzer/orientation.hpp"
#include "analyzer/output.hpp"
#include "analyzer/packing.hpp"
#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"
#include "checkpoints/checkpoint.hpp"
#include "gs/version.hpp"

namespace fs = std::filesystem;
using namespace gs::analysis;

namespace {

struct Options {
  fs::path run, out;
  std::string cycle = "last";
  std::optional<double> tolerance;
  std::vector<double> fit_window{0.1, 1.0};
  double peak_window = 0.05;
  bool figures = true;
};

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
  char name[32];
  std::snprintf(name, sizeof name, "cycle-%04lld.h5", static_cast<long long>(n));
  const std::string file = (run.dir / "checkpoints" / name).string();
  if (n == 0) throw BadInput("--cycle 0: " + file + " is the compaction, it has no loading cycle and no group /peak");
  for (const Cycle& c : run.cycles)
    if (c.cycle == n) return c;
  throw BadInput("--cycle " + which + ": no checkpoint " + file + " (the run has cycles " +
                 std::to_string(std::max<std::int64_t>(1, run.cycles.front().cycle)) + ".." +
                 std::to_string(last.cycle) + ")");
}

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

// The plotting script: beside the binary (installed), else in the source tree; GS_ANALYZER_PLOT
// overrides both.
std::optional<fs::path> plot_script() {
  if (const char* env = std::getenv("GS_ANALYZER_PLOT")) return fs::path(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::exists(exe.parent_path() / "plot.py")) return exe.parent_path() / "plot.py";
  const fs::path src = fs::path(GS_ANALYZER_SOURCE_DIR) / "plot.py";
  if (fs::exists(src)) return src;
  return std::nullopt;
}

// Runs python3 plot.py DIR (no shell). Returns an empty string on success, else why not.
std::string draw_figures(const fs::path& dir) {
  const std::optional<fs::path> script = plot_script();
  if (!script) return "analyzer/plot.py not found beside the binary nor in " GS_ANALYZER_SOURCE_DIR;
  const char* env = std::getenv("GS_PYTHON");
  const std::string python = env && *env ? env : GS_PYTHON;
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) return "cannot start " + python;
  if (pid == 0) {
    const std::string s = script->string(), d = dir.string();
    ::execlp(python.c_str(), python.c_str(), s.c_str(), d.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return python + " not found (set GS_PYTHON)";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
    return python + " lacks matplotlib or h5py (Debian: apt-get install python3-matplotlib python3-h5py)";
  return script->string() + " failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
}

std::string sci(double v, int digits = 3) {
  if (std::isnan(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string with_error(const Scalar& s, int digits = 3) {
  return s.error >= 0 && std::isfinite(s.error) ? sci(s.value, digits) + " +- " + sci(s.error, 2) : sci(s.value, digits);
}

const Scalar* find(const Report& r, const std::string& sec, const std::string& name) {
  const auto a = r.scalars.find(sec);
  if (a == r.scalars.end()) return nullptr;
  const auto b = a->second.find(name);
  return b == a->second.end() ? nullptr : &b->second;
}

void print_summary(const Report& r, const RunData& run, const Cycle& chosen, std::ostream& out) {
  const auto get = [&](const char* sec, const char* name) { return *find(r, sec, name); };
  const RunParameters& p = run.parameters;
  out << "run " << run.dir.string() << "  (run_id " << run.run_id << ", " << p.grains << " grains, delta "
      << sci(p.polydispersity) << ", mu " << sci(p.friction) << ", cycles " << run.cycles.front().cycle << ".."
      << run.cycles.back().cycle << ")\n";
  const Scalar lc = get("hysteresis", "limit_cycle");
  out << "limit cycle:  ";
  if (std::isnan(lc.value))
    out << "not reached";
  else
    out << "reached at cycle " << static_cast<long long>(lc.value);
  out << " (loop distance < " << sci(get("hysteresis", "tolerance").value) << "; last loop distance "
      << sci(get("hysteresis", "last_loop_distance").value) << ")\n";
  out << "analysed cycle " << chosen.cycle << " (peak sigma_yy " << sci(get("modulus", "sigma_yy_peak").value) << " Pa):\n";
  out << "  K at the peak, Eq. (1), loading tangent:  " << with_error(get("modulus", "K_peak")) << " Pa"
      << "   (unloading " << sci(get("modulus", "K_peak_unloading").value) << " Pa)\n";
  out << "  true 2D bulk modulus at the peak:        " << with_error(get("modulus", "K_2d_peak")) << " Pa\n";
  out << "  K = K0 sigma_yy^alpha:  alpha = " << with_error(get("modulus", "alpha")) << ", K0 = "
      << with_error(get("modulus", "K0")) << " Pa^(1-alpha) over sigma_yy in ["
      << sci(get("modulus", "fit_sigma_min").value) << ", " << sci(get("modulus", "fit_sigma_max").value) << "] Pa ("
      << static_cast<long long>(get("modulus", "fit_points").value) << " points)\n";
  out << "  Z = " << sci(get("packing", "Z").value, 4) << " (without rattlers "
      << sci(get("packing", "Z_without_rattlers").value, 4) << ", rattlers "
      << sci(100 * get("packing", "rattler_fraction").value) << " %)\n";
  out << "  porosity = " << sci(get("packing", "porosity").value, 4) << " (simulator's sample "
      << sci(get("packing", "porosity_sample").value, 4) << ")\n";
  out << "  xi_av = " << sci(get("packing", "xi_av").value) << " m = " << sci(get("packing", "xi_av_over_Rav").value)
      << " Rav\n";
  // Section IV headlines, from the scalars the network units put in the report (when present).
  struct Headline {
    const char* section;
    const char* name;
    const char* label;
  };
  static const Headline kHeadlines[][6] = {
      {{"network", "long_fraction", "long contacts (l > 2Rav)"},
       {"network", "long_load_fraction", "their share of the load"},
       {"network", "long_among_strong", "long among strong"},
       {"network", "mean_fn_long", "<Fn>_long/<Fn>"},
       {"network", "mean_fn_short", "<Fn>_short/<Fn>"},
       {nullptr, nullptr, nullptr}},
      {{"orientation", "long_a_n", "a_n long"},
       {"orientation", "short_a_n", "a_n short"},
       {"orientation", "long_a_t", "a_t long"},
       {"orientation", "short_a_t", "a_t short"},
       {"fabric", "all_a_c", "fabric a_c"},
       {nullptr, nullptr, nullptr}},
      {{"clusters", "long_largest_fraction_network", "largest long cluster / long network"},
       {"clusters", "long_spans_y", "spans y"},
       {"clusters", "short_largest_fraction_network", "largest short cluster / short network"},
       {"clusters", "short_spans_y", "spans y"},
       {"clusters", "short_clusters", "short clusters"},
       {nullptr, nullptr, nullptr}},
  };
  bool header = false;
  for (const auto& line : kHeadlines) {
    std::string text;
    for (const Headline& h : line) {
      if (!h.section) break;
      const Scalar* s = find(r, h.section, h.name);
      if (!s) continue;
      text += (text.empty() ? "" : "; ") + std::string(h.label) + " " + with_error(*s);
    }
    if (text.empty()) continue;
    if (!header) out << "  Section IV at the same peak:\n";
    header = true;
    out << "    " << text << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"granular-analyze: the measures of Petit & Medina (Secs. III-IV) from a granular-sim run directory.\n"
               "Writes summary.json, one CSV per table, results.h5 and PNG figures into --out (docs/ANALYSIS.md)."};
  app.add_option("run", o.run, "Run directory (RUN/checkpoints/cycle-NNNN.h5)")->required();
  app.add_option("--cycle", o.cycle, "Cycle whose peak and loading branch are analysed: a number or 'last'")
      ->capture_default_str();
  app.add_option("--out", o.out, "Output directory (default RUN/analysis); replaced atomically");
  app.add_option("--tolerance", o.tolerance,
                 "Limit-cycle tolerance on the loop distance (default: the run's loading.loop_tolerance)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fit-window", o.fit_window,
                 "Power-law fit window LO HI of sigma_yy, in units of the analysed loop's peak sigma_yy")
      ->expected(2)
      ->capture_default_str();
  app.add_option("--peak-window", o.peak_window,
                 "Strain window of the tangent K at the peak, as a fraction of the maximum strain")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  bool no_figures = false;
  app.add_flag("--no-figures", no_figures, "Write the data only");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  o.figures = !no_figures;
  if (!(o.fit_window[0] >= 0 && o.fit_window[1] > o.fit_window[0])) {
    std::cerr << "granular-analyze: --fit-window " << o.fit_window[0] << " " << o.fit_window[1]
              << ": expected 0 <= LO < HI\n";
    return 2;
  }
  if (o.out.empty()) o.out = o.run / "analysis";

  // Read and check everything before writing anything.
  RunData run;
  const Cycle* chosen = nullptr;
  try {
    run = load_run(o.run);
    chosen = &choose_cycle(run, o.cycle);
  } catch (const gs::ckpt::CheckpointError& e) {
    std::cerr << "granular-analyze: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "granular-analyze: bad input: " << e.what() << "\n";
    return 2;
  } catch (const BadInput& e) {
    std::cerr << "granular-analyze: bad input: " << e.what() << "\n";
    return 2;
  }

  Report report;
  add_run(run, *chosen, report);
  const double tolerance = o.tolerance ? *o.tolerance : run.parameters.loop_tolerance;
  add_hysteresis(run, tolerance, report);
  ModulusOptions mo;
  mo.fit_lo = o.fit_window[0];
  mo.fit_hi = o.fit_window[1];
  mo.peak_strain_fraction = o.peak_window;
  add_modulus(run, *chosen, mo, report);
  add_packing(*chosen->peak, sample_porosity_at_peak(chosen->samples), report);
  // Section IV at the same peak: force network by branch vector (IV.A), orientations and the
  // fits of Eqs. (2)-(3) (IV.B), and beyond the paper the fabric and the sub-network clusters.
  add_network(*chosen->peak, report);
  add_orientation(*chosen->peak, report);
  add_fabric(*chosen->peak, report);
  add_clusters(*chosen->peak, report);

  try {
    StagedDirectory staged(o.out);
    write_report(report, staged.path());
    std::string figures_problem;
    if (o.figures) figures_problem = draw_figures(staged.path());
    staged.commit();
    print_summary(report, run, *chosen, std::cout);
    std::cout << "written: " << staged.final_path().string() << " (summary.json, results.h5, " << report.tables.size()
              << " CSV tables";
    if (o.figures && figures_problem.empty()) std::cout << ", figures/*.png";
    std::cout << ")\n";
    if (o.figures && !figures_problem.empty())
      std::cerr << "granular-analyze: figures not drawn: " << figures_problem << "; the data are written\n";
  } catch (const std::exception& e) {
    std::cerr << "granular-analyze: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
