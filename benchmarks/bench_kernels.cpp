// Google Benchmark micro-benchmarks of the step loop's kernels on the dense paper packing,
// replicated along x to 1e3, 1e4, 1e5 and 1e6 grains:
//   BM_ContactForces   compute_forces (pair forces, scatter, walls, drag), no integration
//   BM_NeighbourRebuild build_neighbors (cell list, Verlet list, history merge, step plan)
//   BM_KickDrift       kick_and_drift (half kick, drift, skin criterion)
//   BM_Step            advance (the whole velocity-Verlet step, walls closing at 0.05 m/s)
// Arguments: /copies/threads. Counters: grain_steps_per_s (grains x iterations per second of
// wall clock), bytes_per_grain (capacities of the engine's arrays).
//
//   build/benchmarks/bench_kernels --checkpoint RUN/checkpoints/cycle-0000.h5 [benchmark flags]
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "benchmarks/bench_common.hpp"
#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "sim/forces.hpp"

namespace {

std::string g_checkpoint;
std::map<std::int64_t, std::unique_ptr<gs::System>> g_cache;

const gs::System& packing(std::int64_t copies) {
  auto& p = g_cache[copies];
  if (!p) p = std::make_unique<gs::System>(gs::bench::dense_packing(g_checkpoint, copies));
  return *p;
}

void finish(benchmark::State& state, const gs::System& s) {
  const double grains = static_cast<double>(s.grains.size());
  state.counters["grain_steps_per_s"] = benchmark::Counter(grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["grains"] = grains;
  state.counters["bytes_per_grain"] = static_cast<double>(gs::bench::bytes_held(s)) / grains;
}

void BM_ContactForces(benchmark::State& state) {
  gs::set_threads(static_cast<int>(state.range(1)));
  gs::System s = packing(state.range(0));
  s.mu = 0.3;
  for (auto _ : state) gs::compute_forces(s);
  finish(state, s);
}

void BM_NeighbourRebuild(benchmark::State& state) {
  gs::set_threads(static_cast<int>(state.range(1)));
  gs::System s = packing(state.range(0));
  for (auto _ : state) gs::build_neighbors(s);
  finish(state, s);
}

void BM_KickDrift(benchmark::State& state) {
  gs::set_threads(static_cast<int>(state.range(1)));
  gs::System s = packing(state.range(0));
  bool rebuild = false;
  for (auto _ : state) {
    rebuild = gs::kick_and_drift(s) || rebuild;
    benchmark::DoNotOptimize(rebuild);
  }
  finish(state, s);
}

void BM_Step(benchmark::State& state) {
  gs::set_threads(static_cast<int>(state.range(1)));
  gs::System s = packing(state.range(0));
  s.mu = 0.3;
  const double v = 0.05;  // each wall's speed [m/s]
  const double yb0 = s.walls.y_bottom, yt0 = s.walls.y_top;
  std::int64_t k = 0;
  for (auto _ : state) {
    ++k;
    const double shift = v * s.model.dt * static_cast<double>(k);
    gs::advance(s, yb0 + shift, yt0 - shift);
  }
  finish(state, s);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t copies : {1, 10, 100, 1000})
    for (std::int64_t threads : {1, 2}) b->Args({copies, threads});
  b->ArgNames({"copies", "threads"})->Unit(benchmark::kMicrosecond)->UseRealTime();
}

BENCHMARK(BM_ContactForces)->Apply(sizes);
BENCHMARK(BM_NeighbourRebuild)->Apply(sizes);
BENCHMARK(BM_KickDrift)->Apply(sizes);
BENCHMARK(BM_Step)->Apply(sizes);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest{argv[0]};
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--checkpoint") == 0 && a + 1 < argc) g_checkpoint = argv[++a];
    else if (std::strcmp(argv[a], "--help") == 0) {
      std::cout << "bench_kernels [--checkpoint CYCLE-0000.h5] [google-benchmark flags]\n"
                   "Micro-benchmarks of the step loop's kernels (contact forces, neighbour rebuild, kick and\n"
                   "drift, whole step) on the dense paper packing replicated 1, 10, 100, 1000 times along x,\n"
                   "on 1 and 2 threads (arguments /copies/threads). Without --checkpoint the packing is made\n"
                   "first (~1 min). Select with --benchmark_filter, e.g. 'BM_Step/copies:1/'.\n";
      benchmark::PrintDefaultHelp();
      return 0;
    } else rest.push_back(argv[a]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::AddCustomContext("kernel_variant", gs::kernel_variant());  // GS_KERNEL_VARIANT selects
  benchmark::AddCustomContext("cpu", gs::cpu_model() + "; " + gs::cpu_flags());
  try {
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::cerr << "bench_kernels: " << e.what() << "\n";
    return 2;
  }
  benchmark::Shutdown();
  return 0;
}
