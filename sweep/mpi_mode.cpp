#include "sweep/mpi_mode.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <deque>
#include <iostream>
#include <map>
#include <thread>

#include "checkpoints/run_directory.hpp"
#include "sweep/manifest.hpp"
#include "sweep/plain_mode.hpp"
#include "sweep/progress.hpp"
#include "sweep/results.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {
namespace {

constexpr int kTagReport = 1;  // worker -> coordinator: {point, code, computed, state, seconds, before, row}
constexpr int kReport = 7;
constexpr int kTagWork = 2;    // coordinator -> worker: point index, or -1: stop

struct Mpi {
  Mpi() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~Mpi() { MPI_Finalize(); }
  int rank = 0, size = 1;
};

// Every candidate without a row in the table goes to a worker: one finished on disk is only
// analysed and appended there, so that the coordinator stays free to hand out work.
int coordinator(const Design& d, const fs::path& dir, const ExecOptions& opt, int workers,
                const std::vector<std::int64_t>& order, const std::map<std::int64_t, RecordedRun>& recorded) {
  SweepProgress progress(d, dir, opt.results, workers, order);
  std::deque<std::int64_t> pending;
  std::vector<std::int64_t> candidates = order;
  if (candidates.empty())
    for (const Point& p : d.points) candidates.push_back(p.index);
  for (const std::int64_t i : candidates)
    if (!recorded.count(i)) pending.push_back(i);
  // Longest first within each packing (seed) block: the step count per unit of simulated time
  // grows as 1 / dt ~ 1 / (1 - delta) (dt follows the smallest grain) and the work per step with
  // N, so handing out the costly points first evens out the workers' last runs, while the
  // seed-major order still completes the (delta, mu) grid packing by packing.
  const auto cost = [&](std::int64_t i) {
    const gs::Config& c = d.points[static_cast<std::size_t>(i)].config;
    return static_cast<double>(c.packing.grains) / std::max(1e-3, 1.0 - c.packing.polydispersity);
  };
  const auto block = [&](std::int64_t i) {
    const auto seed = d.points[static_cast<std::size_t>(i)].seed;
    return std::find(d.seeds.begin(), d.seeds.end(), seed) - d.seeds.begin();
  };
  if (order.empty()) std::stable_sort(pending.begin(), pending.end(), [&](std::int64_t a, std::int64_t b) {
    if (block(a) != block(b)) return block(a) < block(b);
    return cost(a) > cost(b);
  });
  if (pending.empty())
    std::printf("sweep %s: all %zu points are in %s: nothing left to do\n", d.name.c_str(), candidates.size(),
                opt.results.string().c_str());
  std::printf("MPI: %d workers (rank 0 coordinates), %zu points to run\n", workers, pending.size());
  std::fflush(stdout);
  int active = workers, worst = 0;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    double msg[kReport];
    MPI_Recv(msg, kReport, MPI_DOUBLE, st.MPI_SOURCE, kTagReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const auto point = static_cast<std::int64_t>(msg[0]);
    if (point >= 0) {
      PointResult r;
      r.code = static_cast<int>(msg[1]);
      r.computed = msg[2] != 0;
      r.after.state = static_cast<PointState>(static_cast<int>(msg[3]));
      r.seconds = msg[4];
      r.before = static_cast<PointState>(static_cast<int>(msg[5]));
      r.row = static_cast<RowOutcome>(static_cast<int>(msg[6]));
      const Point& p = d.points[static_cast<std::size_t>(point)];
      try {
        if (r.after.state != PointState::Recorded) r.after = point_status(point_dir(dir, p), p);
      } catch (const std::exception& e) {
        r.message = e.what();
      }
      if (r.code != 0) r.message = "see the worker's message above and " + (point_dir(dir, p) / ckpt::kJournalFile).string();
      progress.finished(p, r, st.MPI_SOURCE);
      worst = worse_exit_code(worst, r.code);
    }
    long long next = -1;
    if (!pending.empty()) {
      next = pending.front();
      pending.pop_front();
    } else {
      --active;
    }
    MPI_Send(&next, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
  }
  progress.summary();
  return worst;
}

void worker(const Design& d, const fs::path& dir, const ExecOptions& opt) {
  double msg[kReport] = {-1, 0, 0, 0, 0, 0, 0};
  for (;;) {
    MPI_Send(msg, kReport, MPI_DOUBLE, 0, kTagReport, MPI_COMM_WORLD);
    long long next = -1;
    MPI_Recv(&next, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (next < 0) return;
    const Point& p = d.points[static_cast<std::size_t>(next)];
    const PointResult r = run_point(d, p, dir, opt);
    if (r.code != 0 && !r.message.empty()) std::cerr << "granular-sweep: point " << p.index << " " << p.name << ": " << r.message << "\n";
    msg[0] = static_cast<double>(next);
    msg[1] = r.code;
    msg[2] = r.computed ? 1 : 0;
    msg[3] = static_cast<double>(static_cast<int>(r.after.state));
    msg[4] = r.seconds;
    msg[5] = static_cast<double>(static_cast<int>(r.before));
    msg[6] = static_cast<double>(static_cast<int>(r.row));
  }
}

}  // namespace

int mpi_fail_input(const std::string& what) {
  Mpi mpi;
  if (mpi.rank == 0) std::cerr << "granular-sweep: " << what << "\n";
  return 2;
}

int run_mpi(const Design& d, const fs::path& dir, const ExecOptions& opt, const std::vector<std::int64_t>& order) {
  Mpi mpi;
  int ok = 1;
  std::string problem;
  std::map<std::int64_t, RecordedRun> recorded;
  if (mpi.rank == 0) {
    try {
      recorded = recorded_points(d, dir, opt.results);  // a table of another design is refused here
      // With every point in the table nothing is written: the coordinator says so and stops.
      bool left = false;
      for (const Point& p : d.points)
        if (!recorded.count(p.index) && (order.empty() || std::count(order.begin(), order.end(), p.index))) left = true;
      if (left) write_or_check_manifest(d, dir);
    } catch (const std::exception& e) {
      ok = 0;
      problem = e.what();
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) {
    if (mpi.rank == 0) std::cerr << "granular-sweep: " << problem << "\n";
    return 2;
  }
  if (mpi.size < 2) {
    // One rank: nothing to coordinate; run the points in turn.
    std::vector<std::int64_t> which = order;
    if (which.empty())
      for (const Point& p : d.points) which.push_back(p.index);
    return run_in_turn(d, dir, opt, which);
  }
  int code = 0;
  if (mpi.rank == 0) code = coordinator(d, dir, opt, mpi.size - 1, order, recorded);
  else worker(d, dir, opt);
  // Every rank exits with the coordinator's verdict.
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

}  // namespace gs::sweep
