// granular-sweep SWEEP.toml --out DIR: every point of a sweep design (a base configuration,
// lists of values for configuration keys, a number of packings) as one run directory
// DIR/runs/NAME, resumable: a rerun skips finished runs and resumes partial ones from their
// journals and checkpoints. Modes: one process running the points in turn; one point per
// Slurm array task (--task-index I or SLURM_ARRAY_TASK_ID); MPI (mpirun -n K), rank 0 handing
// out points to the other ranks as they finish. docs/SWEEP.md.
// Exit codes: 0 every point finished, 1 a run failed (the others still ran), 2 bad usage or
// a bad sweep file (nothing written).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "gs/version.hpp"
#include "sim/generate.hpp"
#include "sim/runner.hpp"
#include "sweep/execute.hpp"
#include "sweep/progress.hpp"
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

int run_plain(const Design& d, const fs::path& dir, const ExecOptions& opt, const std::vector<std::int64_t>& which) {
  SweepProgress progress(d, dir, 1, which);
  int worst = 0;
  for (const std::int64_t i : which) {
    const Point& p = d.points[static_cast<std::size_t>(i)];
    progress.started(p);
    const PointResult r = run_point(d, p, dir, opt);
    progress.finished(p, r);
    if (r.code == 2) worst = 2;
    else if (r.code != 0 && worst == 0) worst = 1;
  }
  progress.summary();
  return worst;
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
  app.add_flag("--status", status, "Print each point's index, name and state (absent, partial, finished, failed) and exit");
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

  if (status) {
    try {
      for (const Point& p : design.points) {
        const PointStatus s = point_status(point_dir(dir, p), p);
        std::printf("%6lld  %-40s %-9s %3lld cycles %s\n", static_cast<long long>(p.index), p.name.c_str(),
                    state_name(s.state), static_cast<long long>(s.cycles), s.finish_reason.c_str());
      }
    } catch (const std::exception& e) {
      return fail_input(e.what());
    }
    return 0;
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
    write_or_check_manifest(design, dir);
  } catch (const SweepError& e) {
    return fail_input(e.what());
  } catch (const std::exception& e) {
    std::cerr << "granular-sweep: " << e.what() << "\n";
    return 1;
  }
  return run_plain(design, dir, opt, which);
}
