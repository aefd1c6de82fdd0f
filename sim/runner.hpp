#pragma once
// The runner: the only part of the simulator that touches the run directory. It drives the
// protocol from boundary to boundary, writes checkpoints and journal events, and resumes.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "sim/config.hpp"

namespace gs {

struct RunOptions {
  int threads = 1;
  std::int64_t stop_after_cycle = -1;  // --max-cycles: stop as if interrupted (< 0: never)
  bool progress = true;                // progress bar on a TTY, plain lines otherwise
};

// Bad usage of the run directory (exists already, not a run, ...): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit codes: 0 done (or stopped by --max-cycles), 1 run failure (last good checkpoint kept).
// Bad input throws ConfigError / PackingError / UsageError / ckpt::CheckpointError (exit 2).
int run_new(const Config& cfg, const std::filesystem::path& run_dir, const RunOptions& opt);

// A duration for progress lines: "42s", "3m05s", "2h10m"; "?" if not finite or negative.
std::string format_duration(double seconds);
int resume_run(const std::filesystem::path& run_dir, const RunOptions& opt);

}  // namespace gs
