// Throughput of the step loop on the dense paper packing (1000 grains, delta = 0.5, mu = 0.3,
// porosity 0.15 after compaction), both walls closing at 0.05 m/s as in the peer benchmarks.
// Reported as grain-steps per second.
//
//   build/benchmarks/bench_step [--checkpoint RUN/checkpoints/cycle-0000.h5] [benchmark flags]
//
// Without --checkpoint the packing is made first (generation + compaction, about a minute).
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "checkpoints/checkpoint.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "sim/measure.hpp"
#include "sim/protocol.hpp"
#include "sim/snapshot.hpp"

namespace {

std::unique_ptr<gs::System> g_dense;

gs::System make_dense(const std::string& checkpoint) {
  if (!checkpoint.empty()) {
    const gs::ckpt::Checkpoint c = gs::ckpt::read(checkpoint);
    const gs::Config cfg = gs::parse_config(std::get<std::string>(c.root.at("config")), checkpoint + ":/config");
    return gs::restore(c, cfg, checkpoint).system;
  }
  std::cerr << "bench_step: making the dense packing (generation and compaction)...\n";
  gs::Config cfg;  // the paper packing
  gs::Rng rng(cfg.packing.seed);
  gs::Packing p = gs::random_packing(cfg, rng);
  double r_min = p.grains.radius[0];
  for (double r : p.grains.radius) r_min = std::min(r_min, r);
  gs::System s = gs::make_system(gs::make_model(cfg, r_min), std::move(p.grains), p.walls);
  gs::Protocol proto(cfg, s);
  proto.advance(s, nullptr);  // to the end of compaction and relaxation
  return s;
}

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
}
BENCHMARK(BM_StepDensePacking)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  std::string checkpoint;
  std::vector<char*> rest{argv[0]};
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--checkpoint") == 0 && a + 1 < argc) checkpoint = argv[++a];
    else if (std::strcmp(argv[a], "--help") == 0) {
      std::cout << "bench_step [--checkpoint CYCLE-0000.h5] [google-benchmark flags]\n"
                   "Grain-steps per second of the step loop on the dense paper packing, 1 and 2 threads.\n";
      benchmark::PrintDefaultHelp();
      return 0;
    } else rest.push_back(argv[a]);
  }
  try {
    g_dense = std::make_unique<gs::System>(make_dense(checkpoint));
  } catch (const std::exception& e) {
    std::cerr << "bench_step: " << e.what() << "\n";
    return 2;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
