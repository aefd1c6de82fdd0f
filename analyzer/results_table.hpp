#pragma once
// The results table of a sweep (docs/SWEEP.md "The results table"): one CSV row per finished
// run, with the run's facts from its journal, every scalar of its analysis (analyze_run, the
// numbers of its summary.json) and the per-run curves the ensemble needs on fixed columns, so
// that the ensemble (aggregate()) can be computed from the table alone, without the run
// directories. A sidecar FILE-columns.csv (column,unit,description) gives each column's unit
// and meaning. Rows are appended under an exclusive lock on FILE.lock and land atomically
// (FILE.tmp, fsync, rename, fsync of the directory), so concurrent writers (Slurm tasks, MPI
// workers) serialise and a crash leaves the old table or the new one.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analyzer/csv.hpp"
#include "analyzer/ensemble.hpp"
#include "analyzer/report.hpp"
#include "analyzer/results_schema.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

// A table this binary cannot use (another layout, a malformed row, a point recorded with
// another configuration): the message names the file and the line. Exit code 2.
class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The sidecar's text: "column,unit,description" and one line per column.
std::string sidecar_text(const TableLayout& layout);

// results.csv -> results-columns.csv is sidecar_path (analyzer/csv.hpp); FILE.lock; FILE.tmp.
std::filesystem::path lock_path(const std::filesystem::path& table);

// XXH3-128 of a text, 32 hex digits: the form of config_digest. granular-sweep hashes a
// configuration's identity text (sweep/identity.hpp); the digest of a run.toml's text (the
// "text form") is what tables and manifests of earlier granular-sweeps hold, and what this
// analyzer writes for a manifest without per-point digests.
std::string text_digest(const std::string& text);

// What the row says about the run beside its analysis.
struct RunFacts {
  std::string point;                       // the point's name (its run directory's name)
  std::int64_t index = -1;                 // the point's index in the design
  std::uint64_t seed = 0;
  std::vector<std::string> axis_values;    // one per layout axis: the value's TOML text
  std::string config_digest;
  std::string checkpoint;                  // "cycle-0012.h5": the run's last checkpoint
  std::string checkpoint_digest;           // the state digest the journal records for it
  std::int64_t cycles = 0, steps = 0;      // run_finished's cycles and step
  std::string finish_reason;               // "limit_cycle", "max_cycles"
  std::optional<std::int64_t> stationary_cycle;  // limit_cycle_reached's cycle
  std::optional<double> cpu_seconds, wall_seconds;  // summed over the journal's timed events
  std::string producer;
};

// Fills checkpoint, checkpoint_digest, cycles, steps, finish_reason, stationary_cycle and the
// CPU and wall seconds (the cpu_seconds and seconds of every run_stopped and run_finished
// event; none when run_finished has no cpu_seconds) from RUN/journal.jsonl. Throws TableError
// when the journal has no run_finished event or no digest for the final checkpoint.
void read_run_facts(const std::filesystem::path& run_dir, RunFacts& facts);

using Row = std::vector<std::string>;

// The row of a finished run: its facts and its analysis (analyze_run at the last cycle).
// Throws TableError when the analysis does not fit the layout (more cycles or samples than it
// has columns), std::logic_error for a scalar this binary has no column for (a new scalar of
// the analyzer must be added to the table's schema, analyzer/results_schema.cpp).
Row make_row(const TableLayout& layout, const RunFacts& facts, const Report& analysis);

// The row of the finished run in `run_dir`: `facts` holds the point's identity (point, index,
// seed, axis values, config digest, producer), the rest is read from the
// journal (read_run_facts) and checked against the analysis: the journal's final checkpoint
// must be the one analysed (the newest on disk) with the digest the journal recorded. Throws
// TableError naming the file otherwise.
Row finished_run_row(const TableLayout& layout, const std::filesystem::path& run_dir, RunFacts facts,
                     const RunData& run, const Report& analysis);

// A table as read: the header, the rows in file order and the line each starts on.
struct ResultsTable {
  std::filesystem::path file;
  std::vector<std::string> header;         // empty when the file does not exist
  std::vector<Row> rows;
  std::vector<std::size_t> lines;
  TableLayout layout;                      // the layout whose header it is
  // The row of point `name`, if any.
  std::optional<std::size_t> find(const std::string& point) const;
  // A column's cell of row r ("" when the table has no such column).
  const std::string& cell(std::size_t r, const std::string& column) const;
  std::map<std::string, std::size_t> column_index;
};

// Reads FILE and its sidecar. An absent FILE is an empty table. Throws TableError naming the
// file and line for a header this binary does not write, a sidecar that does not describe that
// header, a malformed row (wrong field count, a number that does not parse, a bad digest) or a
// point given twice.
ResultsTable read_table(const std::filesystem::path& file);

// TableError unless `t` (when it has a header) was written for `layout`: names the file, line 1
// and the first column that differs.
void check_layout(const ResultsTable& t, const TableLayout& layout);

enum class Appended { Added, AlreadyPresent };

// Appends `row` (make_row for `layout`) to FILE under an exclusive flock on FILE.lock: reads
// the table (read_table, check_layout), returns AlreadyPresent when the row's point is there
// with the same config_digest or one of `same_configuration` (other digests of the row's
// configuration: its text forms), throws TableError when it is there with another one, and
// otherwise writes the old content plus the row to FILE.tmp, fsyncs it, renames it over FILE
// and fsyncs the directory. The sidecar is written the same way when missing (before the
// table, so a table never exists without it). Blocks while another process holds the lock.
Appended append_row(const std::filesystem::path& file, const TableLayout& layout, const Row& row,
                    const std::vector<std::string>& same_configuration = {});

// A run's analysis rebuilt from its row: the scalars (with unit, meaning and error) and the
// tables aggregate() reads (network/fn_by_length, orientation/long and /short,
// hysteresis/cycles, modulus/curves' loading branch of the analysed cycle), the run's name and
// its stationary flag. aggregate() of these equals aggregate() of the runs' own analyses (the
// curves to their stored digits). Throws TableError for a row the header does not fit.
RunAnalysis report_from_row(const ResultsTable& table, std::size_t row);

// Every row of the table, in file order.
std::vector<RunAnalysis> analyses_from_table(const ResultsTable& table);

// What granular-analyze needs of a sweep's manifest (DIR/sweep.json, sweep/manifest.hpp) to write
// rows for its runs: the table layout and each point's identity.
struct ManifestPoint {
  std::int64_t index = -1;
  std::uint64_t seed = 0;
  std::string run_id;                      // XXH3-64 of the point's configuration (run.toml)
  std::string config_digest;               // the point's config_digest ("" in a manifest of an older granular-sweep)
  std::vector<std::string> values;         // one per axis, TOML text
};
struct SweepManifest {
  std::optional<TableLayout> layout;       // absent in a manifest of an older granular-sweep
  std::map<std::string, ManifestPoint> points;  // by name
};
// Throws TableError naming the file (and line, for JSON syntax) when it cannot be read.
SweepManifest read_manifest(const std::filesystem::path& file);

}  // namespace gs::analysis
