// granular-sim: run, resume and check simulations of 2D granular solids under cyclic
// uniaxial load (Petit & Medina). Exit codes: 0 success, 1 run failure, 2 bad usage or input.
#include <CLI/CLI.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/config_file.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/run_directory.hpp"
#include "checkpoints/vtk.hpp"
#include "gs/version.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "app/integrator_compare.hpp"
#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "app/lammps.hpp"
#include "app/packing_file.hpp"
#include "app/packing_input.hpp"
#include "app/runner.hpp"
#include "app/tile.hpp"

namespace fs = std::filesystem;

namespace {

int fail_input(const std::string& what) {
  std::cerr << "granular-sim: " << what << "\n";
  return 2;
}

// --time: seconds, or contact durations with the suffix "tc" ("1tc", "0.5 tc").
bool parse_duration(const std::string& text, gs::CompareOptions& opt) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(x) || x <= 0.0) return false;
  std::string rest(end);
  std::erase(rest, ' ');
  if (rest.empty() || rest == "s") {
    opt.time = x;
    return true;
  }
  if (rest == "tc") {
    opt.time = 0.0;
    opt.periods = x;
    return true;
  }
  return false;
}

int compare_integrators(const std::string& input, const std::string& time, const std::string& out,
                        const gs::CompareOptions& base) {
  if (!gs::sundials_available())
    return fail_input("compare-integrators: SUNDIALS is unavailable in this build (configured with "
                      "GS_WITH_SUNDIALS=OFF or SUNDIALS not found), and the comparison needs its ARKODE "
                      "and CVODE steppers as the reference; install libsundials-dev and rebuild");
  gs::CompareOptions opt = base;
  if (!parse_duration(time, opt))
    return fail_input("compare-integrators: --time " + time + ": expected a positive duration in seconds "
                      "(e.g. 4.6e-6) or in contact durations t_c with the suffix tc (e.g. 1tc)");
  const gs::CompareStart start = gs::compare_start(input);
  const gs::Comparison c = gs::compare_integrators(start, opt);
  std::cout << gs::comparison_text(c);
  if (!out.empty()) {
    std::ofstream f(out, std::ios::binary | std::ios::trunc);
    f << gs::comparison_json(c);
    f.flush();
    if (!f) return fail_input("compare-integrators: " + out + ": cannot write");
    std::cout << "  written: " << out << "\n";
  }
  return 0;
}

// The analyzer as the user would call it from here: beside this binary when installed (by its
// name if that directory is on PATH), else the build tree's analyzer/granular-analyze.
std::string analyzer_command() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "granular-analyze";
  const fs::path dir = self.parent_path();
  for (const fs::path& candidate : {dir / "granular-analyze", dir.parent_path() / "analyzer" / "granular-analyze"}) {
    if (!fs::exists(candidate, ec)) continue;
    if (const char* path = std::getenv("PATH"); path && candidate.parent_path() == dir) {
      std::stringstream dirs(path);
      for (std::string d; std::getline(dirs, d, ':');)
        if (fs::equivalent(d, dir, ec)) return "granular-analyze";
    }
    const std::string absolute = candidate.lexically_normal().string();
    const std::string relative = fs::relative(candidate, fs::current_path(ec), ec).string();
    return ec || relative.empty() || relative.size() >= absolute.size() ? absolute : relative;
  }
  return "granular-analyze";
}

// Ctrl-C or SIGTERM (a batch system's stop): the run ends at its next sample, journals where it
// stopped and exits 130, resumable. A second signal ends the process at once.
std::atomic<bool> g_stop{false};
extern "C" void request_stop(int sig) {
  g_stop.store(true);
  std::signal(sig, SIG_DFL);
}
void stop_cleanly_on_signals(gs::RunOptions& opt) {
  opt.stop_requested = &g_stop;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
}

// After a run that finished, the command that analyses it.
int suggest_analysis(int code, const fs::path& run_dir, const gs::RunOptions& opt) {
  if (code != 0 || !opt.progress) return code;
  const fs::path journal = run_dir / gs::ckpt::kJournalFile;
  const auto events = gs::ckpt::read_journal(journal).events;
  if (!events.empty() && events.back().type == "run_finished")
    std::cout << "next: " << analyzer_command() << " " << run_dir.string()
              << "   (the paper's measures and figures into " << (run_dir / "analysis").string()
              << "; docs/ANALYSIS.md)\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granular-sim: 2D polydisperse granular solids under cyclic uniaxial compression.\n"
               "Compacts a packing, cycles it to the limit cycle and writes one HDF5 checkpoint per cycle."};
  app.set_version_flag("--version", std::string(gs::kProducer) + "\n" + gs::kernel_report());
  app.require_subcommand(1);

  std::string config_path, out_dir, run_dir;
  int threads = 1;
  std::int64_t max_cycles = -1;
  bool quiet = false;

  CLI::App* run = app.add_subcommand("run", "Start a new run. Without CONFIG: the paper's packing (delta = 0.5, mu = 0.3) "
                                            "from built-in defaults.");
  run->add_option("config", config_path, "Configuration file (TOML); see docs/CONFIG.md")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Run directory to create (must not exist or be empty)")->required();
  run->add_option("--threads", threads, "Threads for the step loop (results are identical for any count)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--max-cycles", max_cycles, "Stop after this cycle as if interrupted; 'resume' continues")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 40));
  run->add_flag("--quiet", quiet, "No progress output");

  CLI::App* resume = app.add_subcommand("resume", "Continue a run from its newest valid checkpoint to the end its run.toml sets.");
  resume->add_option("run", run_dir, "Run directory")->required()->check(CLI::ExistingDirectory);
  resume->add_option("--threads", threads, "Threads for the step loop")->check(CLI::Range(1, 1024));
  resume->add_option("--max-cycles", max_cycles, "Stop after this cycle as if interrupted")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 40));
  resume->add_flag("--quiet", quiet, "No progress output");

  bool defaults = false, markdown = false, json = false;
  CLI::App* check = app.add_subcommand("check", "Validate a configuration and print it resolved (every default filled in).");
  check->add_option("config", config_path, "Configuration file (TOML)");
  check->add_flag("--defaults", defaults, "Print the parameter table (name, unit, default, range, meaning)");
  check->add_flag("--markdown", markdown, "With --defaults: as Markdown (docs/CONFIG.md)");
  check->add_flag("--json", json, "Print the resolved configuration as JSON instead of TOML");

  std::string compare_input, compare_time = "1tc", compare_out;
  gs::CompareOptions compare_opt;
  CLI::App* compare = app.add_subcommand(
      "compare-integrators",
      "Advance one state by T with velocity Verlet at dt, dt/2, dt/4 and with the SUNDIALS steppers "
      "(ARKODE, CVODE) at a tight tolerance; print the deviations, Verlet's observed order and whether dt "
      "is within tolerance (docs/INTEGRATORS.md). Needs a build with SUNDIALS.");
  compare->add_option("input", compare_input, "A checkpoint (*.h5: its /state, continued by the next protocol phase's "
                                              "wall motion) or a configuration (made and compacted first)")
      ->required()->check(CLI::ExistingFile);
  compare->add_option("--time", compare_time, "Duration T: seconds, or contact durations with suffix tc (default 1tc)");
  compare->add_option("--out", compare_out, "Also write the results as JSON to this file");
  compare->add_option("--rtol", compare_opt.reference_tolerance, "Relative tolerance of the SUNDIALS references (atol = rtol/100)")
      ->check(CLI::Range(1e-14, 1e-3));
  compare->add_option("--tolerance", compare_opt.tolerance,
                      "Verdict: largest contact-force deviation at dt / largest contact force must not exceed this")
      ->check(CLI::Range(0.0, 1.0));
  compare->add_option("--threads", threads, "Threads for the force loops")->check(CLI::Range(1, 1024));

  std::string export_checkpoint, export_vtk, export_dir;
  gs::LammpsOptions export_opt;
  double export_wall_speed = NAN, export_friction = NAN;
  CLI::App* exporter = app.add_subcommand(
      "export", "Write a checkpoint's state for another code: --lammps gives a LAMMPS data file (atom_style "
                "sphere, 2D) and an input script with this project's model (docs/LAMMPS.md); --vtk the "
                "checkpoint's VTK sidecar for ParaView (cycle-NNNN.pvd and cycle-NNNN-*.vtu, as runs write "
                "unless output.checkpoint_vtk = false; docs/CHECKPOINT.md).");
  CLI::Option* lammps_opt = exporter->add_option("--lammps", export_checkpoint, "The checkpoint (*.h5) to export")
      ->check(CLI::ExistingFile);
  exporter->add_option("--vtk", export_vtk, "The checkpoint (*.h5) whose VTK sidecar to write (beside it, or into --out)")
      ->check(CLI::ExistingFile)->excludes(lammps_opt);
  exporter->add_option("--out", export_dir,
                       "Directory to write into (created): granular.data and in.granular (--lammps, required), "
                       "the VTK files (--vtk; default: beside the checkpoint)");
  exporter->add_option("--steps", export_opt.steps, "Steps of the script's run (default 1000; -var steps N)")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 40));
  exporter->add_option("--wall-speed", export_wall_speed,
                       "Each wall's speed towards the centre [m/s] (default: the walls' velocities in the checkpoint)")
      ->check(CLI::Range(-1e6, 1e6));
  exporter->add_option("--friction", export_friction, "Coulomb coefficient mu (default: contact.friction)")
      ->check(CLI::Range(0.0, 1e4));

  std::string tile_in, tile_out;
  std::int64_t tile_copies = 1;
  CLI::App* tile = app.add_subcommand(
      "tile", "Write a checkpoint whose packing is K copies of CHECKPOINT's side by side along x (periodic width "
              "K W, ids relabelled, contact history copied); for benchmarks at 1e4..1e6 grains.");
  tile->add_option("checkpoint", tile_in, "Source checkpoint (*.h5)")->required()->check(CLI::ExistingFile);
  tile->add_option("copies", tile_copies, "K, the number of copies along x")->required()
      ->check(CLI::Range(static_cast<std::int64_t>(1), static_cast<std::int64_t>(1) << 20));
  tile->add_option("out", tile_out, "The checkpoint to write (*.h5)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    gs::RunOptions opt;
    opt.threads = threads;
    opt.stop_after_cycle = max_cycles;
    opt.progress = !quiet;
    if (*run || *resume) stop_cleanly_on_signals(opt);
    if (*run) {
      const gs::Config cfg = config_path.empty() ? gs::Config{} : gs::load_config(config_path);
      return suggest_analysis(gs::run_new(cfg, out_dir, opt), out_dir, opt);
    }
    if (*resume) return suggest_analysis(gs::resume_run(run_dir, opt), run_dir, opt);
    if (*compare) {
      gs::set_threads(threads);
      return compare_integrators(compare_input, compare_time, compare_out, compare_opt);
    }
    if (*exporter) {
      if (!export_vtk.empty()) {
        const std::filesystem::path pvd = gs::ckpt::write_checkpoint_vtk(export_vtk, export_dir);
        std::cout << "written: " << pvd.string() << "\n";  // only once every file is in place
        return 0;
      }
      if (export_checkpoint.empty()) return fail_input("export: give --lammps CHECKPOINT --out DIR or --vtk CHECKPOINT");
      if (export_dir.empty()) return fail_input("export --lammps: --out DIR is required");
      if (std::isfinite(export_wall_speed)) export_opt.wall_speed = export_wall_speed;
      if (std::isfinite(export_friction)) export_opt.friction = export_friction;
      const std::string written = gs::export_lammps(export_checkpoint, export_dir, export_opt);
      std::cout << "written: " << written << "\n";  // only once both files are in place
      return 0;
    }
    if (*tile) {
      const gs::ckpt::Checkpoint src = gs::ckpt::read(tile_in);
      gs::ckpt::write_atomic(gs::tile_checkpoint(src, tile_copies, tile_in), tile_out);
      return 0;
    }
    if (*check) {
      if (defaults) {
        std::cout << (markdown ? gs::parameter_table_markdown() : gs::parameter_table_text());
        return 0;
      }
      if (config_path.empty()) return fail_input("check: give CONFIG or --defaults");
      const gs::Config cfg = gs::load_config(config_path);
      // The packing too, read and checked as a run would (exit 2 naming the file and line).
      if (!cfg.packing.file.empty()) gs::read_packing_file(cfg);
      std::cout << (json ? gs::to_json(cfg) + "\n" : gs::to_toml(cfg));
      return 0;
    }
  } catch (const gs::ConfigError& e) {
    return fail_input(e.what());
  } catch (const gs::PackingError& e) {
    return fail_input(e.what());
  } catch (const gs::UsageError& e) {
    return fail_input(e.what());
  } catch (const gs::ckpt::CheckpointError& e) {
    return fail_input(e.what());
  } catch (const std::exception& e) {
    std::cerr << "granular-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
