#pragma once
// What an analysis produces, as plain data; writers turn it into RUN/analysis/summary.json
// (scalars by section), one CSV per table, results.h5 (one group per table, h5py-friendly)
// and the figures (analyzer/plot.py reads results.h5 and summary.json). Each analysis unit
// adds its results here and knows nothing about files.
#include <map>
#include <string>
#include <vector>

namespace gs::analysis {

struct Scalar {
  double value = 0;
  double error = -1;     // standard error; < 0 when not applicable
  std::string unit;      // "Pa", "1", ...
  std::string meaning;   // one line, e.g. "bulk modulus at the peak of the limit cycle, Eq. (1)"
};

// A table: equal-length columns. Name becomes the CSV file (name.csv) and the HDF5 group
// (/name); sub-tables use slashes ("orientation/long").
struct Table {
  std::string description;
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<std::vector<double>> columns;

  void add(std::string name, std::string unit, std::vector<double> column) {
    names.push_back(std::move(name));
    units.push_back(std::move(unit));
    columns.push_back(std::move(column));
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

struct Report {
  // section -> name -> value; sections e.g. "run", "hysteresis", "modulus", "packing",
  // "network", "orientation", "fabric", "clusters".
  std::map<std::string, std::map<std::string, Scalar>> scalars;
  std::map<std::string, std::map<std::string, std::string>> texts;
  std::map<std::string, Table> tables;

  void scalar(const std::string& section, const std::string& name, double value, std::string unit,
              std::string meaning, double error = -1) {
    scalars[section][name] = Scalar{value, error, std::move(unit), std::move(meaning)};
  }
  void text(const std::string& section, const std::string& name, std::string value) {
    texts[section][name] = std::move(value);
  }

  // Lookups that a report may fail (a section or table the analysis did not write): nullptr.
  const Scalar* find_scalar(const std::string& section, const std::string& name) const {
    const auto a = scalars.find(section);
    if (a == scalars.end()) return nullptr;
    const auto b = a->second.find(name);
    return b == a->second.end() ? nullptr : &b->second;
  }
  const std::vector<double>* find_column(const std::string& table, const std::string& name) const {
    const auto t = tables.find(table);
    if (t == tables.end()) return nullptr;
    for (std::size_t c = 0; c < t->second.names.size(); ++c)
      if (t->second.names[c] == name) return &t->second.columns[c];
    return nullptr;
  }
};

}  // namespace gs::analysis
