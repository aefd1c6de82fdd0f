// granular-sim: run, resume and check simulations of 2D granular solids under cyclic
// uniaxial load (Petit & Medina). Exit codes: 0 success, 1 run failure, 2 bad usage or input.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "checkpoints/checkpoint.hpp"
#include "gs/version.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "sim/runner.hpp"

namespace {

int fail_input(const std::string& what) {
  std::cerr << "granular-sim: " << what << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granular-sim: 2D polydisperse granular solids under cyclic uniaxial compression.\n"
               "Compacts a packing, cycles it to the limit cycle and writes one HDF5 checkpoint per cycle."};
  app.set_version_flag("--version", std::string(gs::kProducer));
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
    if (*run) {
      const gs::Config cfg = config_path.empty() ? gs::Config{} : gs::load_config(config_path);
      return gs::run_new(cfg, out_dir, opt);
    }
    if (*resume) return gs::resume_run(run_dir, opt);
    if (*check) {
      if (defaults) {
        std::cout << (markdown ? gs::parameter_table_markdown() : gs::parameter_table_text());
        return 0;
      }
      if (config_path.empty()) return fail_input("check: give CONFIG or --defaults");
      const gs::Config cfg = gs::load_config(config_path);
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
