#pragma once
// Writers: a Report into summary.json, one CSV per table and results.h5, inside a staging
// directory that is renamed into place only when everything is written, so a failure never
// leaves a partial analysis behind. docs/ANALYSIS.md lists the files.
#include <filesystem>
#include <string>

#include "analyzer/report.hpp"

namespace gs::analysis {

inline constexpr const char* kSummaryFormat = "granular-solids-analysis";
inline constexpr int kSummaryVersion = 1;

// summary.json: {"format", "format_version", "sections": {section: {name: {value, error, unit,
// meaning}}}, "texts": {section: {name: text}}, "tables": {name: {description, rows, csv,
// csv_columns, hdf5, columns: [{name, unit}]}}}. Non-finite values and errors < 0 (not applicable)
// are null.
void write_summary_json(const Report& r, const std::filesystem::path& file);

// One table as CSV (analyzer/csv.hpp): a header of plain column names, then rows; numbers with
// 17 significant digits (they read back to the same double), NaN as an empty field; and its
// sidecar FILE-columns.csv with each column's unit.
void write_csv(const Table& t, const std::filesystem::path& file);

// results.h5 through ckpt::write_atomic (so it is verified like a checkpoint and reads with
// h5py): each table is a group /NAME of float64 columns, each with its `units` attribute, and
// the group's attributes description and columns (comma-separated, the table's order); the
// scalars are attributes of
// /scalars/SECTION (values), /scalars/SECTION/error, /unit and /meaning; the texts are
// attributes of /texts/SECTION.
void write_results_h5(const Report& r, const std::filesystem::path& file);

// The inverse of write_results_h5: a Report from results.h5 (verified by ckpt::read). Throws
// ckpt::CheckpointError naming the file.
Report read_results_h5(const std::filesystem::path& file);

// All three into dir: summary.json, results.h5 and NAME.csv per table (a slash in NAME makes a
// subdirectory, as in the HDF5 file). Throws std::runtime_error naming the file on failure,
// std::logic_error for a table whose columns differ in length.
void write_report(const Report& r, const std::filesystem::path& dir);

// A directory written beside its final place (FINAL.tmp-XXXXXX) and renamed over FINAL by
// commit(); an existing FINAL is swapped out atomically and then removed. Without commit() the
// destructor removes everything it wrote.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path final_dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

}  // namespace gs::analysis
