#pragma once
// Small, fast configurations and run-directory helpers for the protocol and restart tests.
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "checkpoints/checkpoint.hpp"
#include "sim/config.hpp"
#include "app/runner.hpp"

namespace gs::test {

// Run options for tests: no progress output, `threads` threads, optionally stopping as if
// killed after cycle `stop_after`.
inline RunOptions quiet(int threads = 1, std::int64_t stop_after = -1) {
  RunOptions o;
  o.threads = threads;
  o.stop_after_cycle = stop_after;
  o.progress = false;
  return o;
}

// About 100 grains that compact in ~0.2 M steps and cycle in ~15 k steps: the whole protocol
// in a couple of seconds. Faster loading (I = 1e-2) than the paper default, which is fine for
// testing the machinery (not for physics).
inline Config small_run_config(std::int64_t grains = 100) {
  Config c;
  c.packing.grains = grains;
  c.packing.polydispersity = 0.5;
  c.packing.width = 20.0;
  c.packing.height = 40.0 * static_cast<double>(grains) / 100.0;
  c.compaction.wall_speed = 10.0;
  c.compaction.relax_max_time = 0.003;
  c.loading.inertial_number = 1e-2;
  c.loading.samples_per_branch = 20;
  c.loading.max_cycles = 3;
  c.loading.min_cycles = 3;
  return c;
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// cycle number -> state_digest of every checkpoint in RUN/checkpoints.
inline std::map<std::int64_t, std::string> checkpoint_digests(const std::filesystem::path& run) {
  std::map<std::int64_t, std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(run / "checkpoints")) {
    if (e.path().extension() != ".h5") continue;
    const ckpt::Checkpoint c = ckpt::read(e.path());
    out[std::get<std::int64_t>(c.root.at("cycle"))] = std::get<std::string>(c.root.at("state_digest"));
  }
  return out;
}

}  // namespace gs::test
