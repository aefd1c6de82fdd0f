// granular-sweep SWEEP.toml --out DIR: every point of a sweep design (a base configuration,
// lists of values for configuration keys, a number of packings) as one run directory
// DIR/runs/NAME, resumable: a rerun skips finished runs and resumes partial ones from their
// journals and checkpoints. Modes: one process running the points in turn; one point per
// Slurm array task (--task-index I or SLURM_ARRAY_TASK_ID); MPI (mpirun -n K), rank 0 handing
// out points to the other ranks as they finish. docs/SWEEP.md.
// Every finished run is analysed by the process that ran it and appended as one row to the
// results table (DIR/results.csv, or --results FILE), the sweep's durable product.
// Exit codes: 0 every point finished, 1 a run failed (the others still ran), 2 bad usage,
// a bad sweep file or a results table of another design (nothing written).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "gs/version.hpp"
#include "sim/generate.hpp"
#include "app/runner.hpp"
#include "sweep/execute.hpp"
#include "sweep/manifest.hpp"
#include "sweep/plain_mode.hpp"
#include "sweep/results.hpp"
#ifdef GS_HAVE_MPI
#include "sweep/mpi_mode.hpp"
#endif

namespace fs = std::filesystem;
using namespace gs::sweep;

namespace {

int fail_input(const std::string& what) {
  std::cerr << "granular-sweep: " << what << "\n";
  return 2;
}

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// The points of `which` that the results table does not hold yet.
std::vector<std::int64_t> unrecorded(const std::vector<std::int64_t>& which,
                                     const std::map<std::int64_t, RecordedRun>& recorded) {
  std::vector<std::int64_t> left;
  for (const std::int64_t i : which)
    if (!recorded.count(i)) left.push_back(i);
  return left;
}

int print_status(const Design& design, const fs::path& dir, const fs::path& results) {
  const auto recorded = recorded_points(design, dir, results);
  for (const Point& p : design.points) {
    PointStatus s;
    if (const auto it = recorded.find(p.index); it != recorded.end()) {
      s.state = PointState::Recorded;
      s.cycles = it->second.cycles;
      s.finish_reason = it->second.finish_reason;
    } else {
      s = point_status(point_dir(dir, p), p);
    }
    std::printf("%6lld  %-40s %-16s %3lld cycles %s\n", static_cast<long long>(p.index), p.name.c_str(),
                state_name(s.state), static_cast<long long>(s.cycles), s.finish_reason.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granular-sweep: run every point of a sweep design (base configuration x parameter lists x packings),\n"
               "one run directory per point under --out, resumable (finished runs are skipped, partial ones resumed).\n"
               "Plain: points in turn. Slurm array: --task-index I (or SLURM_ARRAY_TASK_ID), --list for the count.\n"
               "MPI: mpirun -n K granular-sweep ...: rank 0 hands out points to K-1 workers. See docs/SWEEP.md."};
  app.set_version_flag("--version", std::string(gs::kProducer));
  std::string sweep_file, out;
  int threads = 1;
  std::optional<std::int64_t> task_index;
  bool list = false, status = false, verbose = false;
  app.add_option("sweep", sweep_file, "Sweep file (TOML): [sweep] table plus the base configuration")->required();
  app.add_option("--out", out, "Sweep directory (DIR/sweep.json, DIR/runs/NAME); required unless --list");
  app.add_option("--threads", threads, "Threads per run (results are identical for any count)")->check(CLI::Range(1, 1024));
  app.add_option("--task-index", task_index, "Run only point I (0-based; Slurm: --array=0-(N-1))")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 40));
  std::string points_text;
  app.add_option("--points", points_text,
                 "Run only these points, in this order: indices and ranges, e.g. 25,1,13-15 (plain and MPI modes; a "
                 "later run with more points extends the same sweep directory)");
  app.add_flag("--list", list, "Print the number of points N and exit (sbatch --array=0-$((N-1)))");
  std::string results;
  app.add_option("--results", results,
                 "The results table: one CSV row per finished run, appended as runs finish (default DIR/results.csv; "
                 "its units in FILE-columns.csv). A point whose row is in it is finished, even without its run directory");
  app.add_flag("--status", status,
               "Print each point's index, name and state (absent, partial, finished, failed, finished (table)) and exit");
  app.add_flag("--verbose", verbose, "Also print each run's own per-cycle lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  const bool mpi = launched_by_mpirun() && !list && !status && !task_index;
  if (mpi && task_index) return fail_input("--task-index runs one point: start it without mpirun");
#ifndef GS_HAVE_MPI
  if (mpi && !std::getenv("GS_SWEEP_IGNORE_MPI"))
    return fail_input("launched by mpirun, but this build has no MPI (GS_WITH_MPI=OFF or MPI not found): every rank "
                      "would run every point; rebuild with libopenmpi-dev, or run without mpirun");
#endif
  Design design;
  try {
    design = load_design(sweep_file);
  } catch (const SweepError& e) {
#ifdef GS_HAVE_MPI
    if (mpi) return mpi_fail_input(e.what());
#endif
    return fail_input(e.what());
  } catch (const gs::ConfigError& e) {
#ifdef GS_HAVE_MPI
    if (mpi) return mpi_fail_input(e.what());
#endif
    return fail_input(e.what());
  }
  const std::int64_t n = static_cast<std::int64_t>(design.points.size());
  if (list) {
    std::cout << n << "\n";
    return 0;
  }
  if (out.empty()) return fail_input("--out DIR is required (the sweep directory)");
  const fs::path dir = out;
  ExecOptions opt;
  opt.threads = threads;
  opt.verbose = verbose;
  opt.results = results_file(dir, results);

  if (status) {
    try {
      return print_status(design, dir, opt.results);
    } catch (const std::exception& e) {
      return fail_input(e.what());
    }
  }

#ifdef GS_HAVE_MPI
  if (mpi) {
    std::vector<std::int64_t> order;
    if (!points_text.empty()) {
      try {
        order = parse_point_list(points_text, n);
      } catch (const SweepError& e) {
        return mpi_fail_input(e.what());
      }
    }
    return run_mpi(design, dir, opt, order);
  }
#endif

  if (!task_index) {
    if (const char* env = std::getenv("SLURM_ARRAY_TASK_ID")) {
      char* end = nullptr;
      const long long v = std::strtoll(env, &end, 10);
      if (end == env || *end || v < 0) return fail_input(std::string("SLURM_ARRAY_TASK_ID=") + env + ": expected a non-negative integer");
      task_index = v;
      std::printf("granular-sweep: Slurm array task %lld (SLURM_ARRAY_TASK_ID)\n", v);
    }
  }
  std::vector<std::int64_t> which;
  if (!points_text.empty() && task_index) return fail_input("--points and --task-index exclude each other");
  if (!points_text.empty()) {
    try {
      which = parse_point_list(points_text, n);
    } catch (const SweepError& e) {
      return fail_input(e.what());
    }
  } else if (task_index) {
    if (*task_index >= n)
      return fail_input("--task-index " + std::to_string(*task_index) + ": the design " + sweep_file + " has " +
                        std::to_string(n) + " points (0.." + std::to_string(n - 1) + ")");
    which.push_back(*task_index);
  } else {
    for (std::int64_t i = 0; i < n; ++i) which.push_back(i);
  }
  try {
    // The table before anything is written: one of another design is refused here, and a
    // sweep whose points are all in it has nothing to do, run directories or not.
    if (unrecorded(which, recorded_points(design, dir, opt.results)).empty()) {
      std::printf("sweep %s: all %zu points are in %s: nothing left to do\n", design.name.c_str(), which.size(),
                  opt.results.string().c_str());
      return 0;
    }
    write_or_check_manifest(design, dir);
  } catch (const SweepError& e) {
    return fail_input(e.what());
  } catch (const std::exception& e) {
    std::cerr << "granular-sweep: " << e.what() << "\n";
    return 1;
  }
  return run_in_turn(design, dir, opt, which);
}
