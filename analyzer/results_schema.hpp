#pragma once
// The results table's schema (docs/SWEEP.md "The results table"): every column a row holds, its
// unit and meaning, and the names of the curve columns; the layout a design gives it. The file
// itself (cells, reading, the locked append, rows from and back to analyses) is
// analyzer/results_table.hpp.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gs::analysis {

// One design axis: its column is named by the label (delta, mu, or the key's last part).
struct AxisColumn {
  std::string label;  // "delta"
  std::string key;    // "packing.polydispersity"
  std::string unit;   // the configuration key's unit ("1", "Pa", "-" for text)
  bool operator==(const AxisColumn&) const = default;
};

// The design-dependent part of the header; the rest is fixed by this binary.
struct TableLayout {
  std::vector<AxisColumn> axes;    // in the design's axis order
  std::int64_t cycles = 0;         // per_cycle.*.1..C: the design's largest loading.max_cycles
  std::int64_t branch_samples = 0; // loading_branch.*.0..S-1: the largest samples_per_branch + 1
  bool operator==(const TableLayout&) const = default;
};

// Fig. 3's common bins of l/2Rav: (b w, (b+1) w] for b = 0..kLengthBins-1, w = the ensemble's
// default bin (EnsembleOptions::length_bin). They cover l <= 2 Rav (1 + delta) for every
// delta < 1 (packing.polydispersity's range).
inline constexpr int kLengthBins = 40;
inline constexpr double kLengthBinWidth = 0.05;
// Figs. 7-8: the orientation histograms' bins over (-90, 90] deg (analyze_run's default).
inline constexpr int kPhiBins = 18;

// What a column's cells hold; read_table refuses a cell that is not of its column's kind.
enum class CellKind { Text, Integer, Number };

struct ColumnInfo {
  std::string name, unit, description;
  CellKind kind = CellKind::Number;
};

// Every column this binary writes for `layout`, in order: identity and run facts, one per
// axis, the analysis scalars (section.name, section.name_error), the curves.
std::vector<ColumnInfo> table_columns(const TableLayout& layout);
std::vector<ColumnInfo> table_columns(const TableLayout& layout);

// Every scalar of analyze_run (the sections of summary.json), in the order of the table: the
// sections in the order the analysis computes them, the names within a section sorted.
// tests/test_results_table.cpp checks this list against the analysis of a real run (names,
// units, which have an error, meanings): a scalar added to the analyzer fails that test until
// it is added here, and make_row refuses a report with a scalar it has no column for.
struct ScalarColumn {
  const char* section;
  const char* name;
  const char* unit;
  bool has_error;
  const char* meaning;
};
std::span<const ScalarColumn> scalar_columns();

// Column names: "section.name" of a scalar; the curves' "fn_by_length.WHAT.BB",
// "orientation_CLASS.WHAT.QQ", "per_cycle.WHAT.CC", "loading_branch.WHAT.KKK".
std::string scalar_column(const ScalarColumn& s);
std::string length_column(const char* what, int b);
std::string phi_column(const char* cls, const char* what, int q);
std::string cycle_column(const char* what, std::int64_t c, std::int64_t cycles);
std::string sample_column(const char* what, std::int64_t k, std::int64_t samples);

// The centre of phi bin q [deg], exactly as analyzer/orientation.cpp computes it.
double phi_centre(int q);
// "0.35": a bin edge as the descriptions write it.
std::string two_decimals(double v);

// The description of an axis column starts with this, then the configuration key.
extern const std::string kAxisPrefix;

}  // namespace gs::analysis
