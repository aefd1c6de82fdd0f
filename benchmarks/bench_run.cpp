// Whole-run throughput and end state of a short compression from a checkpoint: the counterpart
// of the LAMMPS script that `granular-sim export --lammps` writes (same packing, same walls,
// same number of steps), so that scripts/bench can run both side by side.
//
//   build/benchmarks/bench_run CHECKPOINT [--steps N] [--threads T] [--wall-speed V]
//                              [--friction MU] [--skin S] [--tile K] [--order random|z] [--batch B]
//                              [--json]
//
// Both walls close at V [m/s] (default 0.05, as in bench_step and the peer benchmarks) with
// friction MU (default: the checkpoint's contact.friction). --skin S sets the Verlet skin to S
// Rav (default: the checkpoint's neighbors.skin); a listed pair apart adds nothing, so the skin
// changes the speed, not the bits (Skin.ChangesTheListButNoBitOfTheState). --tile K replicates the packing K
// times along x in memory (LAMMPS: replicate K 1 1); the copies start without contact history,
// like LAMMPS after read_data. --order renumbers the grains first (history kept): random (a
// fixed shuffle: what an unsorted large packing gives) or z (sim/generate.hpp's Z order, as a
// new run sorts its packing). --batch B advances B steps per call (gs::advance_steps, as the
// protocol does between samples; default 500); --batch 1 is one step per call. Only
// the step loop is timed (LAMMPS's "Loop time" likewise).
// Prints the grain-steps per second and, in this project's conventions (compression
// positive), the wall loads and the stress with and without the walls' part.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <numeric>
#include <random>
#include <string>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "sim/kernel.hpp"
#include "sim/measure.hpp"
#include "app/snapshot.hpp"
#include "sim/system.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"

namespace {

constexpr const char* kUsage =
    "bench_run CHECKPOINT [--steps N] [--threads T] [--wall-speed V] [--friction MU] [--skin S]\n"
    "          [--tile K] [--order random|z] [--batch B] [--json]\n"
    "Times N velocity-Verlet steps of a checkpoint's state with both walls closing at V m/s (default\n"
    "0.05) and prints grain-steps/s, the wall loads [N/m] and the stress [Pa] at the end. --skin S: the\n"
    "Verlet skin in Rav (default: the checkpoint's). --tile K\n"
    "replicates the packing K times along x (as LAMMPS's replicate K 1 1). --order renumbers the grains\n"
    "first: random (a fixed shuffle) or z (Z order, as a new run sorts its packing). --batch B: steps per\n"
    "call of the step loop (default 500, as between a run's samples; 1: one call per step, the same bits).\n"
    "--json: one JSON line.\n";

// The same state with row r holding old row order[r]; the contact history follows its grains
// (a pair that turns round, i > j, keeps fn, ft and the spring: n and t both flip).
gs::System reordered(const gs::System& s, const std::vector<std::size_t>& order) {
  const std::size_t n = s.grains.size();
  gs::System out;
  out.model = s.model;
  out.walls = s.walls;
  out.mu = s.mu;
  out.step = s.step;
  out.time = s.time;
  gs::Grains& g = out.grains;
  g.resize(n);
  gs::WallContacts& w = out.wall;
  for (auto* v : {&w.fn_bottom, &w.ft_bottom, &w.overlap_bottom, &w.fn_top, &w.ft_top, &w.overlap_top}) v->resize(n);
  std::vector<std::int32_t> new_of(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t k = order[r];
    new_of[k] = static_cast<std::int32_t>(r);
    g.id[r] = s.grains.id[k];
    for (auto [dst, src] : {std::pair{&g.x, &s.grains.x}, {&g.y, &s.grains.y}, {&g.vx, &s.grains.vx},
                            {&g.vy, &s.grains.vy}, {&g.omega, &s.grains.omega}, {&g.radius, &s.grains.radius},
                            {&g.mass, &s.grains.mass}, {&g.inertia, &s.grains.inertia}, {&g.fx, &s.grains.fx},
                            {&g.fy, &s.grains.fy}, {&g.torque, &s.grains.torque},
                            {&g.wall_spring_bottom, &s.grains.wall_spring_bottom},
                            {&g.wall_spring_top, &s.grains.wall_spring_top}, {&w.fn_bottom, &s.wall.fn_bottom},
                            {&w.ft_bottom, &s.wall.ft_bottom}, {&w.overlap_bottom, &s.wall.overlap_bottom},
                            {&w.fn_top, &s.wall.fn_top}, {&w.ft_top, &s.wall.ft_top}, {&w.overlap_top, &s.wall.overlap_top}})
      (*dst)[r] = (*src)[k];
  }
  const gs::ContactHistory h = gs::contact_history(s);
  std::vector<std::size_t> idx(h.i.size());
  std::vector<std::pair<std::int32_t, std::int32_t>> ij(h.i.size());
  for (std::size_t e = 0; e < h.i.size(); ++e) {
    ij[e] = {new_of[static_cast<std::size_t>(h.i[e])], new_of[static_cast<std::size_t>(h.j[e])]};
    if (ij[e].first > ij[e].second) std::swap(ij[e].first, ij[e].second);
    idx[e] = e;
  }
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return ij[a] < ij[b]; });
  gs::ContactHistory t;
  for (std::size_t e : idx) {
    t.i.push_back(ij[e].first);
    t.j.push_back(ij[e].second);
    t.spring.push_back(h.spring[e]);
    t.fn.push_back(h.fn[e]);
    t.ft.push_back(h.ft[e]);
    t.overlap.push_back(h.overlap[e]);
  }
  gs::build_neighbors(out);
  gs::set_history(out, t);
  return out;
}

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
  std::string checkpoint, order;
  long long steps = 1000;
  int threads = 1, tile = 1;
  long long batch = 500;
  double wall_speed = 0.05, friction = -1.0, skin = -1.0;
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
    else if (arg == "--skin") skin = std::atof(value());
    else if (arg == "--order") order = value();
    else if (arg == "--batch") batch = std::atoll(value());
    else if (arg == "--json") json = true;
    else if (!arg.empty() && arg[0] != '-' && checkpoint.empty()) checkpoint = arg;
    else {
      std::cerr << "bench_run: unknown argument " << arg << "\n" << kUsage;
      return 2;
    }
  }
  if (checkpoint.empty() || steps < 0 || threads < 1 || tile < 1 || batch < 1) {
    std::cerr << kUsage;
    return 2;
  }
  gs::System s;
  try {
    gs::ckpt::Checkpoint c = gs::ckpt::read(checkpoint);
    const char* config = gs::ckpt::names::root::config;
    const gs::Config cfg = gs::parse_config(std::get<std::string>(c.root.at(config)), checkpoint + ":/" + config);
    s = gs::restore(std::move(c), cfg, checkpoint).system;
    s.mu = friction >= 0.0 ? friction : cfg.contact.friction;
    if (skin > 0.0) {
      s.model.skin *= skin / cfg.neighbors.skin;
      gs::build_neighbors(s);
    }
    if (tile > 1) s = tiled(s, tile);
    if (order == "random" || order == "z") {
      std::vector<std::size_t> perm(s.grains.size());
      std::iota(perm.begin(), perm.end(), 0);
      if (order == "random") {
        std::mt19937_64 rng(12345);
        std::shuffle(perm.begin(), perm.end(), rng);
      } else {
        gs::Grains rows = s.grains;  // id := row, so the sorted ids are the permutation
        std::iota(rows.id.begin(), rows.id.end(), 0);
        const double r_max = *std::max_element(rows.radius.begin(), rows.radius.end());
        gs::sort_spatially(rows, s.walls, 2.0 * r_max);
        for (std::size_t r = 0; r < perm.size(); ++r) perm[r] = static_cast<std::size_t>(rows.id[r]);
      }
      s = reordered(s, perm);
    } else if (!order.empty()) {
      std::cerr << "bench_run: --order takes random or z, got " << order << "\n" << kUsage;
      return 2;
    }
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
  std::vector<gs::WallTarget> targets;
  for (long long k0 = 1; k0 <= steps; k0 += batch) {
    // Prescribed walls, y(t) = y0 -+ V t with t = k dt (the LAMMPS script's region motion).
    targets.clear();
    for (long long k = k0; k < k0 + batch && k <= steps; ++k) {
      const double shift = wall_speed * (static_cast<double>(k) * dt);
      targets.push_back({yb0 + shift, yt0 - shift});
    }
    gs::advance_steps(s, targets);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_seconds = cpu_now() - cpu0;

  const double n = static_cast<double>(s.grains.size());
  const gs::WallLoad load = gs::wall_load(s);
  const gs::Stress full = gs::contact_stress(s), pairs = pair_stress(s);
  const double rate = steps > 0 ? n * static_cast<double>(steps) / seconds : 0.0;
  // Pairs whose grains lie in different tiles (summed in phase B): what the row order decides.
  const double shared = s.pairs.size() ? 0.5 * static_cast<double>(s.plan.cross.size()) / static_cast<double>(s.pairs.size()) : 0.0;
  if (json) {
    std::printf("{\"code\": \"granular-sim\", \"grains\": %.0f, \"steps\": %lld, \"threads\": %d, \"seconds\": %.6g, "
                "\"cpu_seconds\": %.6g, \"grain_steps_per_s\": %.6g, \"wall_bottom\": %.10g, \"wall_top\": %.10g, \"sigma_yy\": %.10g, "
                "\"sigma_xx\": %.10g, \"sigma_yy_pairs\": %.10g, \"sigma_xx_pairs\": %.10g, \"coordination\": %.6g, "
                "\"rebuilds\": %lld, \"pairs_per_grain\": %.4g, \"shared_pair_fraction\": %.4g, "
                "\"kernel_variant\": \"%s\"}\n",
                n, steps, threads, seconds, cpu_seconds, rate, load.bottom, load.top, full.yy, full.xx, pairs.yy, pairs.xx,
                gs::coordination(s), static_cast<long long>(s.rebuilds - rebuilds0),
                static_cast<double>(s.pairs.size()) / n, shared, gs::kernel_variant());
  } else {
    std::printf("%.0f grains, %lld steps, %d thread(s), %s kernels: %.4g s (CPU %.4g s), %.4g grain-steps/s\n", n,
                steps, threads, gs::kernel_variant(), seconds, cpu_seconds, rate);
    std::printf("wall loads [N/m]: bottom %.10g, top %.10g\n", load.bottom, load.top);
    std::printf("sigma_yy [Pa]: %.10g (grain-grain part %.10g); sigma_xx: %.10g (%.10g)\n", full.yy, pairs.yy,
                full.xx, pairs.xx);
    std::printf("Z = %.4g, neighbour rebuilds %lld, listed pairs per grain %.4g\n", gs::coordination(s),
                static_cast<long long>(s.rebuilds - rebuilds0), static_cast<double>(s.pairs.size()) / n);
  }
  return 0;
}
