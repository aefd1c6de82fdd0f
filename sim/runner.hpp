#pragma once
// The runner: the only part of the simulator that touches the run directory. It drives the
// protocol from boundary to boundary, writes checkpoints and journal events, and resumes.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "checkpoints/run_directory.hpp"
#include "sim/config.hpp"

namespace gs {

struct RunOptions {
  int threads = 1;
  std::int64_t stop_after_cycle = -1;  // --max-cycles: stop as if interrupted (< 0: never)
  bool progress = true;                // progress bar on a TTY, plain lines otherwise
  bool writer_lock_held = false;       // the caller holds RUN's writer lock already (a sweep point)
};

// Bad usage of the run directory (exists already, not a run, ...): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another process holds the run directory's writer lock (checkpoints/run_directory.hpp): the
// message names it. Bad usage too (exit 2); a sweep skips the point and goes on.
class RunBusy : public UsageError {
 public:
  using UsageError::UsageError;
};

// RUN's writer lock, for a caller that writes the run through several calls (a sweep point
// looks at its state, runs it and records it): RunBusy if another process holds it. run_new and
// resume_run take it themselves unless RunOptions::writer_lock_held says the caller has it.
ckpt::WriterLock lock_run_directory(const std::filesystem::path& run_dir);

// Exit codes: 0 done (or stopped by --max-cycles), 1 run failure (last good checkpoint kept).
// Bad input throws ConfigError / PackingError / UsageError / ckpt::CheckpointError (exit 2).
int run_new(const Config& cfg, const std::filesystem::path& run_dir, const RunOptions& opt);

// A duration for progress lines: "42s", "3m05s", "2h10m"; "?" if not finite or negative.
std::string format_duration(double seconds);
int resume_run(const std::filesystem::path& run_dir, const RunOptions& opt);

}  // namespace gs
