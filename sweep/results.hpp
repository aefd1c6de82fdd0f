#pragma once
// The sweep's results table (docs/SWEEP.md "The results table", analyzer/results_table.hpp):
// its layout for a design, which points it holds, and the row of a finished run, analysed and
// appended by the process that ran it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "analyzer/results_table.hpp"
#include "sweep/design.hpp"

namespace gs::sweep {

// DIR/results.csv unless --results FILE names another.
std::filesystem::path results_file(const std::filesystem::path& dir, const std::string& option);

// The columns' design-dependent part: the axes (label, key, unit), the largest
// loading.max_cycles and the largest loading.samples_per_branch + 1 over the points.
analysis::TableLayout table_layout(const Design& d);

// A point's row as the table holds it.
struct RecordedRun {
  std::int64_t cycles = 0;
  std::string finish_reason;
};

// Whether `digest`, a results-table row's config_digest, is point p's: its config_digest, or a
// text form: XXH3-128 of to_toml(p.config) (the run.toml this binary writes) or of the run.toml
// in `run_dir` when that holds p's configuration (what an earlier binary wrote).
bool is_point_digest(const std::string& digest, const Point& p, const std::filesystem::path& run_dir);

// The design's points that the table holds, by index. Throws SweepError (naming the file and
// line) when the table is not this design's (header), is malformed, or holds one of the
// design's points with a config_digest that is not the point's (is_point_digest; the point's
// run directory under DIR is looked at only for a digest of neither of its own forms).
std::map<std::int64_t, RecordedRun> recorded_points(const Design& d, const std::filesystem::path& dir,
                                                    const std::filesystem::path& table);

// Analyses the finished run of point p (its last cycle, the default options) and appends its
// row. Returns whether the row was added or was there already. Throws SweepError for a table
// that refuses the row (another layout, the point recorded with another configuration), and
// the analyzer's exceptions for a run that cannot be analysed.
analysis::Appended record_run(const Design& d, const Point& p, const std::filesystem::path& dir,
                              const std::filesystem::path& table);

}  // namespace gs::sweep
