#pragma once
// Running the points of a design: each in-process through the runner API (app/runner.hpp),
// which starts a run or resumes it from its newest valid checkpoint, then analysed into a row
// of the results table (sweep/results.hpp). What a point's directory holds is read from its
// journal and the table, so a rerun skips finished runs and resumes partial ones.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/design.hpp"

namespace gs::sweep {

enum class PointState { Absent, Partial, Finished, Failed, Recorded };
// "absent", "partial", "finished", "failed", "finished (table)": Recorded is a point whose row
// the results table holds, finished whether or not its run directory is still there.
const char* state_name(PointState s);

struct PointStatus {
  PointState state = PointState::Absent;
  std::int64_t cycles = 0;          // cycles completed (cycle_completed / checkpoint_adopted)
  std::string finish_reason;        // run_finished's reason
};

// Reads DIR/runs/NAME/journal.jsonl. Throws SweepError when the directory holds something
// else (no run.toml, or a run.toml whose configuration is not the point's).
PointStatus point_status(const std::filesystem::path& run_dir, const Point& p);

// What became of the point's row in the results table.
enum class RowOutcome { None, Appended, AlreadyThere };

struct PointResult {
  PointState before = PointState::Absent;
  PointStatus after;
  int code = 0;                     // 0 done, 1 run failure, 2 bad input (also a table that refuses the row)
  double seconds = 0;               // wall time of this call (computation and analysis)
  bool computed = false;            // false when the point was already finished (skipped)
  bool busy = false;                // another process is writing the point's run (code 2)
  RowOutcome row = RowOutcome::None;
  std::string message;              // for a failure: why
};

struct ExecOptions {
  int threads = 1;
  bool verbose = false;             // the runner's own per-cycle lines
  std::filesystem::path results;    // the results table (DIR/results.csv or --results FILE)
};

// Runs (or resumes, or skips) one point and records it: a point whose row is in the results
// table is skipped without looking at its run directory; a run that finishes here, or is found
// finished without a row, is analysed and its row appended. Never throws for the point's own
// failures: they are in the result (code 1 run failure, 2 bad input).
PointResult run_point(const Design& d, const Point& p, const std::filesystem::path& dir, const ExecOptions& opt);

// The sweep's exit code after a point's: 2 (bad input) outranks 1 (a run failed), which
// outranks 0.
inline int worse_exit_code(int so_far, int point) {
  if (point == 2 || so_far == 2) return 2;
  return point != 0 || so_far != 0 ? 1 : 0;
}

}  // namespace gs::sweep
