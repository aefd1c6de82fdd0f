#pragma once
// The runner: the only part of the simulator that touches the run directory. It drives the
// protocol from boundary to boundary, writes checkpoints and journal events, and resumes.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "checkpoints/run_directory.hpp"
#include "sim/config.hpp"

namespace gs {

// Where the run is, at a sample: what a client's own progress display needs.
struct RunProgress {
  const char* phase;         // "compaction", "relaxation", "loading", "unloading"
  std::int64_t cycle, step;  // the cycle under way (0 before cycling), the time step
  double eps_yy;             // strain at the last sample [1]
  double sigma_yy;           // stress at the last sample [Pa]
  double fraction;           // done of the phase (compaction, relaxation) or of the cycle [1]
};

struct RunOptions {
  int threads = 1;
  std::int64_t stop_after_cycle = -1;  // --max-cycles: stop as if interrupted (< 0: never)
  bool progress = true;                // progress bar on a TTY, plain lines otherwise
  bool writer_lock_held = false;       // the caller holds RUN's writer lock already (a sweep point)
  // Called on the run's thread at every sample (a few hundred per cycle), after the progress
  // bar; it may set *stop_requested. Empty: none.
  std::function<void(const RunProgress&)> on_progress;
  // Looked at at every sample. Once true, the run stops there: the checkpoint being written is
  // finished and journaled, a run_stopped event (reason "interrupted") names the checkpoint
  // that resume continues from, and run_new / resume_run return kRunInterrupted. The steps
  // since that checkpoint are dropped; a resumed run ends bit-identical all the same.
  const std::atomic<bool>* stop_requested = nullptr;
};

// What run_new and resume_run return when RunOptions::stop_requested stopped the run (128 +
// SIGINT, the shell's code for a run ended by Ctrl-C).
inline constexpr int kRunInterrupted = 130;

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

// Exit codes: 0 done (or stopped by --max-cycles), 1 run failure (last good checkpoint kept),
// kRunInterrupted (stopped by RunOptions::stop_requested).
// Bad input throws ConfigError / PackingError / UsageError / ckpt::CheckpointError (exit 2).
int run_new(const Config& cfg, const std::filesystem::path& run_dir, const RunOptions& opt);

// A duration for progress lines: "42s", "3m05s", "2h10m"; "?" if not finite or negative.
std::string format_duration(double seconds);
int resume_run(const std::filesystem::path& run_dir, const RunOptions& opt);

}  // namespace gs
