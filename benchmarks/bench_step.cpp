// Throughput of the step loop on the dense paper packing (1000 grains, delta = 0.5, mu = 0.3,
// porosity 0.15 after compaction), both walls closing at 0.05 m/s as in the peer benchmarks.
// Reported as grain-steps per second.
//
//   build/benchmarks/bench_step [--checkpoint RUN/checkpoints/cycle-0000.h5] [--copies K]
//                               [--threads LIST] [benchmark flags]
//
// Without --checkpoint the packing is made first (generation + compaction, about a minute).
// --copies K replicates the packing K times along x in memory (as `granular-sim tile` does),
// for 1e4..1e6 grains. --threads 1,2 (the default) lists the thread counts to run.
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "benchmarks/bench_common.hpp"
#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "sim/measure.hpp"
#include "sim/verlet.hpp"

namespace {

std::unique_ptr<gs::System> g_dense;

void BM_StepDensePacking(benchmark::State& state) {
  gs::set_threads(static_cast<int>(state.range(0)));
  gs::System s = *g_dense;
  s.mu = 0.3;
  const double v = 0.05;  // each wall's speed [m/s]
  const double yb0 = s.walls.y_bottom, yt0 = s.walls.y_top;
  std::int64_t k = 0;
  for (auto _ : state) {
    ++k;
    const double shift = v * s.model.dt * static_cast<double>(k);
    gs::advance(s, yb0 + shift, yt0 - shift);
  }
  const double grains = static_cast<double>(s.grains.size());
  state.counters["grain_steps_per_s"] = benchmark::Counter(grains * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["Z"] = gs::coordination(s);
  state.counters["rebuilds"] = static_cast<double>(s.rebuilds - g_dense->rebuilds);
  state.counters["grains"] = grains;
  state.counters["pairs_per_grain"] = static_cast<double>(s.pairs.size()) / grains;
  state.counters["bytes_per_grain"] = static_cast<double>(gs::bench::bytes_held(s)) / grains;
  state.counters["max_rss_bytes_per_grain"] = gs::bench::max_rss_bytes() / grains;
  state.counters["threads"] = gs::threads();
}

}  // namespace

int main(int argc, char** argv) {
  std::string checkpoint, thread_list = "1,2";
  std::int64_t copies = 1;
  std::vector<char*> rest{argv[0]};
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--checkpoint") == 0 && a + 1 < argc) checkpoint = argv[++a];
    else if (std::strcmp(argv[a], "--copies") == 0 && a + 1 < argc) copies = std::atoll(argv[++a]);
    else if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc) thread_list = argv[++a];
    else if (std::strcmp(argv[a], "--help") == 0) {
      std::cout << "bench_step [--checkpoint CYCLE-0000.h5] [--copies K] [--threads LIST] [google-benchmark flags]\n"
                   "Grain-steps per second of the step loop (velocity Verlet, walls closing at 0.05 m/s each,\n"
                   "mu = 0.3) on the dense paper packing.\n"
                   "  --checkpoint FILE  the packing (e.g. RUN/checkpoints/cycle-0000.h5, or one written by\n"
                   "                     `granular-sim tile`); without it the paper packing is made first (~1 min)\n"
                   "  --copies K         replicate the packing K times along x in memory (K x the grains)\n"
                   "  --threads LIST     comma-separated thread counts, one benchmark each (default 1,2)\n"
                   "Counters: grain_steps_per_s (wall clock), Z, rebuilds during the run, grains, pairs_per_grain,\n"
                   "bytes_per_grain (capacities of the engine's arrays), max_rss_bytes_per_grain (whole process\n"
                   "peak, including the loaded checkpoint), threads. JSON: --benchmark_format=json.\n";
      benchmark::PrintDefaultHelp();
      return 0;
    } else rest.push_back(argv[a]);
  }
  if (copies < 1) {
    std::cerr << "bench_step: --copies: expected an integer >= 1\n";
    return 2;
  }
  std::vector<int> thread_counts;
  std::stringstream list(thread_list);
  for (std::string item; std::getline(list, item, ',');) {
    const int t = std::atoi(item.c_str());
    if (t < 1) {
      std::cerr << "bench_step: --threads " << thread_list << ": expected comma-separated integers >= 1\n";
      return 2;
    }
    thread_counts.push_back(t);
  }
  try {
    g_dense = std::make_unique<gs::System>(gs::bench::dense_packing(checkpoint, copies));
  } catch (const std::exception& e) {
    std::cerr << "bench_step: " << e.what() << "\n";
    return 2;
  }
  auto* b = benchmark::RegisterBenchmark("BM_StepDensePacking", BM_StepDensePacking);
  for (int t : thread_counts) b->Arg(t);
  b->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::AddCustomContext("kernel_variant", gs::kernel_variant());  // GS_KERNEL_VARIANT selects
  benchmark::AddCustomContext("cpu", gs::cpu_model() + "; " + gs::cpu_flags());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
