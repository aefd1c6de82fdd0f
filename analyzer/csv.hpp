#pragma once
// CSV as every table of the analyzer is written (docs/ANALYSIS.md "CSV files"): RFC 4180
// fields, a header of plain column names, a missing value as an empty field, and the units in a
// sidecar FILE-columns.csv beside FILE.csv (column,unit,description, one line per column in
// the table's order). Plain names and nothing but numbers below them, so that
// pandas.read_csv(FILE) gives numeric columns without options.
#include <filesystem>
#include <string>
#include <vector>

namespace gs::analysis {

// A field quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csv_field(const std::string& s);
// The fields joined by commas, with a newline.
std::string csv_line(const std::vector<std::string>& fields);

// results.csv -> results-columns.csv (same directory).
std::filesystem::path sidecar_path(const std::filesystem::path& table);

struct SidecarRow {
  std::string column, unit, description;
};
// "column,unit,description" and one line per row.
std::string sidecar_text(const std::vector<SidecarRow>& rows);

}  // namespace gs::analysis
