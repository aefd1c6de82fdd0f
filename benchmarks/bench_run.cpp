// Whole-run throughput and end state of a short compression from a checkpoint: the counterpart
// of the LAMMPS script that `granular-sim export --lammps` writes (same packing, same walls,
// same number of steps), so that scripts/bench can run both side by side.
//
//   build/benchmarks/bench_run CHECKPOINT [--steps N] [--threads T] [--wall-speed V]
//                              [--friction MU] [--tile K] [--json]
//
// Both walls close at V [m/s] (default 0.05, as in bench_step and the peer benchmarks) with
// friction MU (default: the checkpoint's contact.friction). --tile K replicates the packing K
// times along x in memory (LAMMPS: replicate K 1 1); the copies start without contact history,
// like LAMMPS after read_data. Only the step loop is timed (LAMMPS's "Loop time" likewise).
// Prints the grain-steps per second and, in this project's conventions (compression
// positive), the wall loads and the stress with and without the walls' part.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "checkpoints/checkpoint.hpp"
#include "sim/config.hpp"
#include "sim/measure.hpp"
#include "sim/snapshot.hpp"
#include "sim/system.hpp"

namespace {

constexpr const char* kUsage =
    "bench_run CHECKPOINT [--steps N] [--threads T] [--wall-speed V] [--friction MU] [--tile K] [--json]\n"
    "Times N velocity-Verlet steps of a checkpoint's state with both walls closing at V m/s (default\n"
    "0.05) and prints grain-steps/s, the wall loads [N/m] and the stress [Pa] at the end. --tile K\n"
    "replicates the packing K times along x (as LAMMPS's replicate K 1 1). --json: one JSON line.\n";

// K copies of the packing side by side along x; velocities and spins copied, history zero.
gs::System tiled(const gs::System& s, int k) {
  const gs::Grains& g = s.grains;
  const std::size_t n = g.size();
  gs::Grains t;
  t.resize(n * static_cast<std::size_t>(k));
  for (int c = 0; c < k; ++c)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = static_cast<std::size_t>(c) * n + i;
      t.id[j] = static_cast<std::int64_t>(j);
      t.x[j] = g.x[i] + static_cast<double>(c) * s.walls.width;
      t.y[j] = g.y[i];
      t.vx[j] = g.vx[i];
      t.vy[j] = g.vy[i];
      t.omega[j] = g.omega[i];
      t.radius[j] = g.radius[i];
    }
  gs::Walls w = s.walls;
  w.width *= k;
  gs::System out = gs::make_system(s.model, std::move(t), w);
  out.mu = s.mu;
  return out;
}

// The grain-grain part of the contact stress (measure.hpp's sum without the wall contacts),
// which LAMMPS's compute stress/atom ... pair gives.
gs::Stress pair_stress(const gs::System& s) {
  const gs::PairList& pl = s.pairs;
  gs::Stress out;
  for (std::size_t p = 0; p < pl.size(); ++p) {
    if (pl.overlap[p] <= 0.0) continue;
    const gs::PairNormal n = gs::pair_normal(s, p);
    const double fx = gs::pair_fx(pl.fn[p], pl.ft[p], n), fy = gs::pair_fy(pl.fn[p], pl.ft[p], n);
    out.xx += fx * n.d * n.nx;
    out.yy += fy * n.d * n.ny;
    out.xy += fx * n.d * n.ny;
    out.yx += fy * n.d * n.nx;
  }
  const double area = s.walls.width * s.walls.gap();
  out.xx /= area, out.yy /= area, out.xy /= area, out.yx /= area;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string checkpoint;
  long long steps = 1000;
  int threads = 1, tile = 1;
  double wall_speed = 0.05, friction = -1.0;
  bool json = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto value = [&]() -> const char* {
      if (a + 1 >= argc) {
        std::cerr << "bench_run: " << arg << " needs a value\n" << kUsage;
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--steps") steps = std::atoll(value());
    else if (arg == "--threads") threads = std::atoi(value());
    else if (arg == "--tile") tile = std::atoi(value());
    else if (arg == "--wall-speed") wall_speed = std::atof(value());
    else if (arg == "--friction") friction = std::atof(value());
    else if (arg == "--json") json = true;
    else if (!arg.empty() && arg[0] != '-' && checkpoint.empty()) checkpoint = arg;
    else {
      std::cerr << "bench_run: unknown argument " << arg << "\n" << kUsage;
      return 2;
    }
  }
  if (checkpoint.empty() || steps < 0 || threads < 1 || tile < 1) {
    std::cerr << kUsage;
    return 2;
  }
  gs::System s;
  try {
    gs::ckpt::Checkpoint c = gs::ckpt::read(checkpoint);
    const gs::Config cfg = gs::parse_config(std::get<std::string>(c.root.at("config")), checkpoint + ":/config");
    s = gs::restore(std::move(c), cfg, checkpoint).system;
    s.mu = friction >= 0.0 ? friction : cfg.contact.friction;
    if (tile > 1) s = tiled(s, tile);
  } catch (const std::exception& e) {
    std::cerr << "bench_run: " << e.what() << "\n";
    return 2;
  }
  gs::set_threads(threads);

  const double yb0 = s.walls.y_bottom, yt0 = s.walls.y_top, dt = s.model.dt;
  const std::int64_t rebuilds0 = s.rebuilds;
  // CPU time of the process beside the wall-clock time: on a shared machine the CPU seconds
  // are the cost of the work, the wall seconds also the time spent waiting for a core.
  const auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double cpu0 = cpu_now();
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 1; k <= steps; ++k) {
    // Prescribed walls, y(t) = y0 -+ V t with t = k dt (the LAMMPS script's region motion).
    const double shift = wall_speed * (static_cast<double>(k) * dt);
    gs::advance(s, yb0 + shift, yt0 - shift);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_seconds = cpu_now() - cpu0;

  const double n = static_cast<double>(s.grains.size());
  const gs::WallLoad load = gs::wall_load(s);
  const gs::Stress full = gs::contact_stress(s), pairs = pair_stress(s);
  const double rate = steps > 0 ? n * static_cast<double>(steps) / seconds : 0.0;
  if (json) {
    std::printf("{\"code\": \"granular-sim\", \"grains\": %.0f, \"steps\": %lld, \"threads\": %d, \"seconds\": %.6g, "
                "\"cpu_seconds\": %.6g, \"grain_steps_per_s\": %.6g, \"wall_bottom\": %.10g, \"wall_top\": %.10g, \"sigma_yy\": %.10g, "
                "\"sigma_xx\": %.10g, \"sigma_yy_pairs\": %.10g, \"sigma_xx_pairs\": %.10g, \"coordination\": %.6g, "
                "\"rebuilds\": %lld, \"pairs_per_grain\": %.4g}\n",
                n, steps, threads, seconds, cpu_seconds, rate, load.bottom, load.top, full.yy, full.xx, pairs.yy, pairs.xx,
                gs::coordination(s), static_cast<long long>(s.rebuilds - rebuilds0),
                static_cast<double>(s.pairs.size()) / n);
  } else {
    std::printf("%.0f grains, %lld steps, %d thread(s): %.4g s (CPU %.4g s), %.4g grain-steps/s\n", n, steps, threads,
                seconds, cpu_seconds, rate);
    std::printf("wall loads [N/m]: bottom %.10g, top %.10g\n", load.bottom, load.top);
    std::printf("sigma_yy [Pa]: %.10g (grain-grain part %.10g); sigma_xx: %.10g (%.10g)\n", full.yy, pairs.yy,
                full.xx, pairs.xx);
    std::printf("Z = %.4g, neighbour rebuilds %lld, listed pairs per grain %.4g\n", gs::coordination(s),
                static_cast<long long>(s.rebuilds - rebuilds0), static_cast<double>(s.pairs.size()) / n);
  }
  return 0;
}
