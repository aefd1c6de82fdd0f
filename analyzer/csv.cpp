#include "analyzer/csv.hpp"

namespace gs::analysis {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k) line += ',';
    line += csv_field(fields[k]);
  }
  return line + "\n";
}

std::filesystem::path sidecar_path(const std::filesystem::path& table) {
  return table.parent_path() / (table.stem().string() + "-columns" + table.extension().string());
}

std::string sidecar_text(const std::vector<SidecarRow>& rows) {
  std::string text = csv_line({"column", "unit", "description"});
  for (const SidecarRow& r : rows) text += csv_line({r.column, r.unit, r.description});
  return text;
}

}  // namespace gs::analysis
