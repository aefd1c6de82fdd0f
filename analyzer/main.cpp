// granular-analyze RUN [--cycle N|last] [--out DIR]: every measure of Secs. III-IV from a run
// directory, offline. granular-analyze --sweep DIR / --sweep-table FILE: the ensemble of a
// sweep from its results table (docs/ANALYSIS.md "Sweeps"). Reads the run through the checkpoint contract only, writes summary.json,
// one CSV per table, results.h5 and the figures into DIR (default RUN/analysis) through a
// staging directory, and prints a short summary. Exit codes: 0 success (also when the figures
// cannot be drawn: the data are written and the reason is printed), 1 failure while writing,
// 2 bad usage or bad input (missing, foreign or damaged checkpoint, wrong format version,
// a cycle that does not exist), in which case nothing is written.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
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

#include "analyzer/analyze.hpp"
#include "analyzer/ensemble.hpp"
#include "analyzer/output.hpp"
#include "analyzer/report.hpp"
#include "analyzer/results_table.hpp"
#include "analyzer/run_data.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/run_directory.hpp"
#include "gs/version.hpp"

namespace fs = std::filesystem;
using namespace gs::analysis;

namespace {

struct Options {
  fs::path run, out, sweep, sweep_table, results;
  double k_stress = std::nan("");
  std::string cycle = "last";
  std::optional<double> tolerance;
  std::vector<double> fit_window{0.1, 1.0};
  double peak_window = 0.05;
  bool figures = true;
};

// The plotting script NAME (plot.py, plot_sweep.py): beside the binary (installed), else in the
// source tree; GS_ANALYZER_PLOT overrides both for plot.py.
std::optional<fs::path> plot_script(const std::string& name) {
  if (const char* env = std::getenv("GS_ANALYZER_PLOT"); env && name == "plot.py") return fs::path(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::exists(exe.parent_path() / name)) return exe.parent_path() / name;
  const fs::path src = fs::path(GS_ANALYZER_SOURCE_DIR) / name;
  if (fs::exists(src)) return src;
  return std::nullopt;
}

// Runs python3 SCRIPT DIR (no shell). Returns an empty string on success, else why not.
std::string draw_figures(const fs::path& dir, const std::string& name = "plot.py") {
  const std::optional<fs::path> script = plot_script(name);
  if (!script) return "analyzer/" + name + " not found beside the binary nor in " GS_ANALYZER_SOURCE_DIR;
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

// "-" for a value that does not exist (NaN), as everywhere on the console.
std::string sci(double v, int digits = 3) {
  if (std::isnan(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string with_error(const Scalar& s, int digits = 3) {
  return s.error >= 0 && std::isfinite(s.error) ? sci(s.value, digits) + " +- " + sci(s.error, 2) : sci(s.value, digits);
}

void print_summary(const Report& r, const RunData& run, const Cycle& chosen, std::ostream& out) {
  const auto get = [&](const char* sec, const char* name) { return *r.find_scalar(sec, name); };
  const RunParameters& p = run.parameters;
  out << "run " << run.dir.string() << "  (run_id " << run.run_id << ", " << p.grains << " grains, delta "
      << sci(p.polydispersity) << ", mu " << sci(p.friction) << ", cycles " << run.cycles.front().cycle << ".."
      << run.cycles.back().cycle << ")\n";
  // The run's own verdict first (by the criterion it ran with), then the loop distance, which
  // the analyzer measures for any run.
  out << "limit cycle:  " << r.texts.at("hysteresis").at("stationarity") << "\n";
  const Scalar lc = get("hysteresis", "limit_cycle");
  out << "loop distance: last " << sci(get("hysteresis", "last_loop_distance").value) << "; ";
  if (std::isnan(lc.value))
    out << "not staying below " << sci(get("hysteresis", "tolerance").value) << "\n";
  else
    out << "below " << sci(get("hysteresis", "tolerance").value) << " from cycle " << static_cast<long long>(lc.value)
        << " on\n";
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
      const Scalar* s = r.find_scalar(h.section, h.name);
      if (!s) continue;
      text += (text.empty() ? "" : "; ") + std::string(h.label) + " " + with_error(*s);
    }
    if (text.empty()) continue;
    if (!header) out << "  Section IV at the same peak:\n";
    header = true;
    out << "    " << text << "\n";
  }
}


// The newest checkpoint of RUN (what --cycle last analyses) and its verified state digest.
std::pair<std::string, std::string> last_checkpoint(const fs::path& run) {
  const auto listed = gs::ckpt::list_checkpoints(run);
  if (listed.empty()) return {};
  const gs::ckpt::Checkpoint c = gs::ckpt::read(listed.back().file);
  const auto d = c.root.find(gs::ckpt::names::root::state_digest);
  return {gs::ckpt::checkpoint_relative(listed.back().cycle),
          d == c.root.end() ? "" : std::get<std::string>(d->second)};
}

bool finished(const fs::path& run) {
  const fs::path j = run / gs::ckpt::kJournalFile;
  if (!fs::exists(j)) return false;
  for (const auto& e : gs::ckpt::read_journal(j).events)
    if (e.type == "run_finished") return true;
  return false;
}

std::string read_file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The run's analysis at the table's options (the last cycle, the defaults): RUN/analysis/results.h5
// when its cache key says it is that analysis of that checkpoint, else computed.
Report table_analysis(const fs::path& dir, const RunData& run) {
  const AnalyzeOptions defaults;
  const auto [checkpoint, digest] = last_checkpoint(dir);
  const fs::path cached = dir / "analysis" / "results.h5";
  if (fs::exists(cached)) {
    try {
      Report r = read_results_h5(cached);
      const auto t = r.texts.find("run");
      if (t != r.texts.end() && t->second.count("cache_key") &&
          t->second.at("cache_key") == analysis_cache_key(checkpoint, digest, defaults))
        return r;
    } catch (const gs::ckpt::CheckpointError&) {
      // a damaged cache is recomputed
    }
  }
  return analyze_run(run, choose_cycle(run, defaults.cycle), defaults);
}

struct Appending {
  std::size_t appended = 0, present = 0, unfinished = 0, skipped = 0;
  std::string listing = "run\tstate\n";
};

// One run directory of the sweep: its row appended when it is finished and not in the table.
// A run that cannot be analysed is listed and skipped; a table that refuses the row (another
// layout, the point recorded with another configuration) throws TableError.
void append_run(const fs::path& dir, const SweepManifest& m, const fs::path& manifest_file, const fs::path& table,
                const ResultsTable& before, Appending& a) {
  const std::string name = dir.filename().string();
  const auto point = m.points.find(name);
  if (point == m.points.end()) {
    ++a.skipped;
    a.listing += name + "\tnot a point of " + manifest_file.string() + " (left out)\n";
    return;
  }
  if (const auto r = before.find(name)) {
    // The point's digest from the manifest, or the text form of the run directory's run.toml.
    const std::string& recorded = before.cell(*r, "config_digest");
    const std::string text_form = text_digest(read_file_text(dir / gs::ckpt::kRunConfigFile));
    if (recorded != point->second.config_digest && recorded != text_form)
      throw TableError(table.string() + ":" + std::to_string(before.lines[*r]) + ": point " + name +
                       " is recorded with config_digest " + recorded + ", " +
                       (point->second.config_digest.empty() ? (dir / gs::ckpt::kRunConfigFile).string() + " has " + text_form
                                                            : manifest_file.string() + " has " + point->second.config_digest) +
                       ": the table holds another run under this name; use another --results FILE");
    ++a.present;
    a.listing += name + "\tin the table\n";
    return;
  }
  try {
    if (!finished(dir)) {
      ++a.unfinished;
      a.listing += name + "\tnot finished (no row)\n";
      return;
    }
    if (!m.layout)
      throw TableError(manifest_file.string() + ": no results_layout (written by an older granular-sweep): run "
                       "granular-sweep SWEEP.toml --out " + manifest_file.parent_path().string() +
                       " once; it records the layout and appends the finished runs itself");
    const RunData run = load_run(dir);
    if (run.run_id != point->second.run_id)
      throw TableError((dir / gs::ckpt::kRunConfigFile).string() + ": run_id " + run.run_id + ", the manifest's point " + name +
                       " has " + point->second.run_id + ": the directory holds another configuration");
    RunFacts f;
    f.point = name;
    f.index = point->second.index;
    f.seed = point->second.seed;
    f.axis_values = point->second.values;
    // A manifest of an earlier granular-sweep has no point digests: the text form stands in,
    // which granular-sweep accepts as long as it can recompute it.
    f.config_digest = point->second.config_digest.empty() ? text_digest(run.config_toml) : point->second.config_digest;
    f.producer = gs::kProducer;
    const Row row = finished_run_row(*m.layout, dir, f, run, table_analysis(dir, run));
    const bool added = append_row(table, *m.layout, row) == Appended::Added;
    (added ? a.appended : a.present) += 1;
    a.listing += name + (added ? "\trow appended\n" : "\tin the table\n");
  } catch (const TableError&) {
    throw;
  } catch (const std::exception& e) {
    ++a.skipped;
    a.listing += name + "\tskipped: " + e.what() + "\n";
    std::cerr << "granular-analyze: skipping " << dir.string() << ": " << e.what() << "\n";
  }
}

// Prints the ensemble's table of (delta, mu) points.
void print_points(const Report& ensemble) {
  const Table& pts = ensemble.tables.at("ensemble/points");
  const auto col = [&](const std::string& n) -> const std::vector<double>& {
    for (std::size_t c = 0; c < pts.names.size(); ++c)
      if (pts.names[c] == n) return pts.columns[c];
    throw std::logic_error("no column " + n);
  };
  // "-" where a value is undefined (a single run has no standard error; a branch that never
  // reaches the stress has no K there), as everywhere on the console.
  const auto cell = [](double v, const char* format) {
    char buf[32];
    if (!std::isfinite(v)) return std::string("-");
    std::snprintf(buf, sizeof buf, format, v);
    return std::string(buf);
  };
  const auto with_sem = [&](double m, double e) {
    return cell(m, "%.4g") + (std::isfinite(e) ? " (+- " + cell(e, "%.2g") + ")" : std::string());
  };
  std::printf("  delta    mu  runs  stat  K_peak[Pa] (+- sem)      K_at_stress[Pa] (+- sem)  Z       porosity  xi_av/Rav\n");
  for (std::size_t k = 0; k < pts.rows(); ++k)
    std::printf("  %5.2f  %4.2f  %4.0f  %4.0f  %-23s  %-24s  %-6s  %-8s  %-8s\n", col("delta")[k], col("mu")[k],
                col("runs")[k], col("runs_stationary")[k], with_sem(col("K_peak_mean")[k], col("K_peak_sem")[k]).c_str(),
                with_sem(col("K_at_stress_mean")[k], col("K_at_stress_sem")[k]).c_str(),
                cell(col("Z_mean")[k], "%.3f").c_str(), cell(col("porosity_mean")[k], "%.4f").c_str(),
                cell(col("xi_av_over_Rav_mean")[k], "%.4f").c_str());
}

// The ensemble of the table's rows into OUT (replaced atomically), with the figures.
int write_ensemble(const ResultsTable& table, const fs::path& out, const Options& o, const std::string& listing,
                   const std::string& what) {
  const std::vector<RunAnalysis> analyses = analyses_from_table(table);
  EnsembleOptions eo;
  eo.k_stress = o.k_stress;
  Report ensemble = aggregate(analyses, eo);
  // Row r of ensemble/runs is the table's row r: its point's name in the texts.
  for (std::size_t r = 0; r < analyses.size(); ++r) ensemble.text("runs", std::to_string(r), analyses[r].name);
  ensemble.text("ensemble", "results_table", fs::absolute(table.file).lexically_normal().string());
  try {
    StagedDirectory staged(out);
    write_report(ensemble, staged.path());
    {
      std::ofstream f(staged.path() / "runs.tsv");
      f << listing;
    }
    std::string figures_problem;
    if (o.figures) figures_problem = draw_figures(staged.path(), "plot_sweep.py");
    staged.commit();
    const Scalar& ks = ensemble.scalars["ensemble"]["k_stress"];
    std::cout << what << "; " << static_cast<long long>(ensemble.scalars["ensemble"]["points"].value)
              << " (delta, mu) points; K_at_stress at sigma_yy = " << sci(ks.value) << " Pa\n";
    print_points(ensemble);
    std::cout << "written: " << staged.final_path().string() << " (summary.json, results.h5, runs.tsv, "
              << ensemble.tables.size() << " CSV tables" << (o.figures && figures_problem.empty() ? ", figures/*.png" : "")
              << ")\n";
    if (o.figures && !figures_problem.empty())
      std::cerr << "granular-analyze: figures not drawn: " << figures_problem << "; the data are written\n";
  } catch (const std::exception& e) {
    std::cerr << "granular-analyze: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

int bad_input(const std::string& what) {
  std::cerr << "granular-analyze: bad input: " << what << "\n";
  return 2;
}

// granular-analyze --sweep DIR: the finished runs of DIR/runs that the results table lacks are
// analysed and appended, then the ensemble is computed from the table alone into DIR/analysis.
int analyze_sweep(const Options& o) {
  const fs::path manifest_file = o.sweep / "sweep.json";
  const fs::path table_file = o.results.empty() ? o.sweep / "results.csv" : o.results;
  if (!fs::is_regular_file(manifest_file))
    return bad_input("--sweep " + o.sweep.string() + ": no " + manifest_file.string() + " (not a granular-sweep directory)");
  Appending a;
  try {
    const SweepManifest m = read_manifest(manifest_file);
    const ResultsTable before = read_table(table_file);
    if (m.layout) check_layout(before, *m.layout);
    std::vector<fs::path> dirs;
    if (fs::is_directory(o.sweep / "runs"))
      for (const auto& e : fs::directory_iterator(o.sweep / "runs"))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) append_run(dir, m, manifest_file, table_file, before, a);
    const ResultsTable table = read_table(table_file);
    if (table.rows.empty())
      return bad_input("--sweep " + o.sweep.string() + ": no finished run in " + (o.sweep / "runs").string() +
                       " and no row in " + table_file.string());
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const std::string& name = table.rows[r][0];
      if (!fs::is_directory(o.sweep / "runs" / name)) a.listing += name + "\tin the table (no run directory)\n";
    }
    const std::string what = "sweep " + o.sweep.string() + ": " + std::to_string(table.rows.size()) + " runs in " +
                             table_file.string() + " (" + std::to_string(a.appended) + " rows appended now), " +
                             std::to_string(a.unfinished) + " not finished, " + std::to_string(a.skipped) + " skipped";
    return write_ensemble(table, o.out.empty() ? o.sweep / "analysis" : o.out, o, a.listing, what);
  } catch (const TableError& e) {
    return bad_input(e.what());
  }
}

// granular-analyze --sweep-table FILE: the ensemble of a results table, no sweep directory
// needed (a committed table, a copy of a cluster's). OUT defaults to FILE's stem + -analysis
// beside it.
int analyze_table(const Options& o) {
  try {
    if (!fs::is_regular_file(o.sweep_table)) return bad_input("--sweep-table " + o.sweep_table.string() + ": no such file");
    const ResultsTable table = read_table(o.sweep_table);
    if (table.rows.empty()) return bad_input(o.sweep_table.string() + ": no row");
    std::string listing = "run\tstate\n";
    for (const Row& row : table.rows) listing += row[0] + "\tin the table\n";
    const fs::path out =
        o.out.empty() ? o.sweep_table.parent_path() / (o.sweep_table.stem().string() + "-analysis") : o.out;
    return write_ensemble(table, out, o, listing,
                          "table " + o.sweep_table.string() + ": " + std::to_string(table.rows.size()) + " runs");
  } catch (const TableError& e) {
    return bad_input(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"granular-analyze: the measures of Petit & Medina (Secs. III-IV) from a granular-sim run directory.\n"
               "Writes summary.json, one CSV per table, results.h5 and PNG figures into --out (docs/ANALYSIS.md)."};
  app.add_option("run", o.run, "Run directory (RUN/checkpoints/cycle-NNNN.h5)");
  app.add_option("--sweep", o.sweep,
                 "A granular-sweep directory instead of RUN: append the rows of its finished runs that the results "
                 "table lacks, then write the ensemble of the table (means, standard deviations, standard errors per "
                 "(delta, mu)) and the paper's figures into --out (default DIR/analysis)");
  app.add_option("--sweep-table", o.sweep_table,
                 "A results table instead of RUN (no sweep directory needed): write its ensemble and figures into --out "
                 "(default: beside it, FILE's stem + -analysis)");
  app.add_option("--results", o.results, "With --sweep: the results table (default DIR/results.csv)");
  app.add_option("--k-stress", o.k_stress,
                 "With --sweep or --sweep-table: sigma_yy [Pa] at which K_at_stress is read on each run's loading "
                 "branch (default: half the smallest peak sigma_yy of the ensemble)")
      ->check(CLI::PositiveNumber);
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
  AnalyzeOptions ao;
  ao.cycle = o.cycle;
  ao.tolerance = o.tolerance;
  ao.modulus.fit_lo = o.fit_window[0];
  ao.modulus.fit_hi = o.fit_window[1];
  ao.modulus.peak_strain_fraction = o.peak_window;
  if (!o.run.empty() + !o.sweep.empty() + !o.sweep_table.empty() != 1) {
    std::cerr << "granular-analyze: give one of RUN, --sweep DIR, --sweep-table FILE\n" << app.help();
    return 2;
  }
  if (!o.results.empty() && o.sweep.empty()) return bad_input("--results FILE goes with --sweep DIR");
  if (o.run.empty()) {
    // The table holds each run's analysis at the last cycle with the default options: another
    // cycle or fit is an analysis of single runs (granular-analyze RUN), not of the table.
    for (const auto* name : {"--cycle", "--tolerance", "--fit-window", "--peak-window"})
      if (app.count(name))
        return bad_input(std::string(name) + " with --sweep or --sweep-table: the ensemble is computed from the "
                         "results table, whose rows hold each run's analysis at its last cycle with the default "
                         "options; analyse single runs with granular-analyze RUN " + name + " ...");
    return o.sweep.empty() ? analyze_table(o) : analyze_sweep(o);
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
  try {
    report = analyze_run(run, *chosen, ao);
  } catch (const gs::ckpt::CheckpointError& e) {
    std::cerr << "granular-analyze: bad input: " << e.what() << "\n";
    return 2;
  }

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
