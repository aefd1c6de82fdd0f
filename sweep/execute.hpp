#pragma once
// Running the points of a design: each in-process through the runner API (sim/runner.hpp),
// which starts a run or resumes it from its newest valid checkpoint. What a point's directory
// holds is read from its journal, so a rerun skips finished runs and resumes partial ones.
#include <cstdint>
#include <filesystem>
#include <string>

#include "sweep/design.hpp"

namespace gs::sweep {

enum class PointState { Absent, Partial, Finished, Failed };
const char* state_name(PointState s);

struct PointStatus {
  PointState state = PointState::Absent;
  std::int64_t cycles = 0;          // cycles completed (cycle_completed / checkpoint_adopted)
  std::string finish_reason;        // run_finished's reason
};

// Reads DIR/runs/NAME/journal.jsonl. Throws SweepError when the directory holds something
// else (no run.toml, or a run.toml whose configuration is not the point's).
PointStatus point_status(const std::filesystem::path& run_dir, const Point& p);

struct PointResult {
  PointState before = PointState::Absent;
  PointStatus after;
  int code = 0;                     // the runner's exit code (0 done, 1 failure, 2 bad input)
  double seconds = 0;               // wall time of this call
  bool computed = false;            // false when the point was already finished (skipped)
  std::string message;              // for a failure: why
};

struct ExecOptions {
  int threads = 1;
  bool verbose = false;             // the runner's own per-cycle lines
};

// Runs (or resumes, or skips) one point. Never throws for the point's own failures: they are
// in the result (code 1 run failure, 2 bad input).
PointResult run_point(const Design& d, const Point& p, const std::filesystem::path& dir, const ExecOptions& opt);

}  // namespace gs::sweep
