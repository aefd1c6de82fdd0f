#include "analyzer/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <stdio.h>  // renameat2
#include <stdlib.h> // mkdtemp
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "analyzer/csv.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/json.hpp"

namespace gs::analysis {
namespace {

namespace rj = json::rj;
namespace fs = std::filesystem;

using Json = json::PrettyWriter;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error("analysis output " + file.string() + ": " + what);
}

void check_table(const std::string& name, const Table& t) {
  if (t.names.size() != t.units.size() || t.names.size() != t.columns.size())
    throw std::logic_error("table " + name + ": names, units and columns differ in count");
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c].size() != t.rows())
      throw std::logic_error("table " + name + ": column " + t.names[c] + " has " + std::to_string(t.columns[c].size()) +
                             " rows, the first has " + std::to_string(t.rows()));
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) fail(file, std::string("cannot create: ") + std::strerror(errno));
  out << text;
  out.flush();
  if (!out) fail(file, "write failed");
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + v[k];
  return s;
}

}  // namespace

void write_summary_json(const Report& r, const fs::path& file) {
  rj::StringBuffer buf;
  Json w(buf);
  w.SetIndent(' ', 2);
  w.StartObject();
  w.Key("format");
  json::string(w, kSummaryFormat);
  w.Key("format_version");
  w.Int(kSummaryVersion);
  w.Key("sections");
  w.StartObject();
  for (const auto& [section, scalars] : r.scalars) {
    w.Key(section.c_str());
    w.StartObject();
    for (const auto& [name, s] : scalars) {
      w.Key(name.c_str());
      w.StartObject();
      w.Key("value");
      json::number(w, s.value);
      w.Key("error");
      if (s.error >= 0)
        json::number(w, s.error);
      else
        w.Null();
      w.Key("unit");
      json::string(w, s.unit);
      w.Key("meaning");
      json::string(w, s.meaning);
      w.EndObject();
    }
    w.EndObject();
  }
  w.EndObject();
  w.Key("texts");
  w.StartObject();
  for (const auto& [section, texts] : r.texts) {
    w.Key(section.c_str());
    w.StartObject();
    for (const auto& [name, text] : texts) {
      w.Key(name.c_str());
      json::string(w, text);
    }
    w.EndObject();
  }
  w.EndObject();
  w.Key("tables");
  w.StartObject();
  for (const auto& [name, t] : r.tables) {
    w.Key(name.c_str());
    w.StartObject();
    w.Key("description");
    json::string(w, t.description);
    w.Key("rows");
    w.Uint64(t.rows());
    w.Key("csv");
    json::string(w, name + ".csv");
    w.Key("csv_columns");
    json::string(w, sidecar_path(name + ".csv").string());
    w.Key("hdf5");
    json::string(w, "results.h5:/" + name);
    w.Key("columns");
    w.StartArray();
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      w.StartObject();
      w.Key("name");
      json::string(w, t.names[c]);
      w.Key("unit");
      json::string(w, t.units[c]);
      w.EndObject();
    }
    w.EndArray();
    w.EndObject();
  }
  w.EndObject();
  w.EndObject();
  if (!w.IsComplete()) fail(file, "JSON not complete (a text is not valid UTF-8?)");
  write_file(file, std::string(buf.GetString(), buf.GetSize()) + "\n");
}

void write_csv(const Table& t, const fs::path& file) {
  std::string out = csv_line(t.names);
  char cell[40];
  for (std::size_t row = 0; row < t.rows(); ++row) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const double v = t.columns[c][row];
      if (c) out += ",";
      if (std::isnan(v)) continue;  // a missing value is an empty field
      std::snprintf(cell, sizeof cell, "%.17g", v);
      out += cell;
    }
    out += "\n";
  }
  write_file(file, out);
  std::vector<SidecarRow> sidecar;
  for (std::size_t c = 0; c < t.names.size(); ++c) sidecar.push_back({t.names[c], t.units[c], ""});
  write_file(sidecar_path(file), sidecar_text(sidecar));
}

void write_results_h5(const Report& r, const fs::path& file) {
  ckpt::Checkpoint c;
  c.root["content"] = std::string("granular-analyze results: tables as groups of columns, scalars as attributes");
  for (const auto& [name, t] : r.tables) {
    ckpt::Group g;
    g.attributes["description"] = t.description;
    g.attributes["columns"] = join(t.names);
    for (std::size_t k = 0; k < t.names.size(); ++k) {
      g.columns[t.names[k]] = t.columns[k];
      g.units[t.names[k]] = t.units[k];
    }
    c.groups[name] = std::move(g);
  }
  for (const auto& [section, scalars] : r.scalars) {
    ckpt::Group values, errors, units, meanings;
    for (const auto& [name, s] : scalars) {
      values.attributes[name] = s.value;
      errors.attributes[name] = s.error >= 0 ? s.error : std::nan("");
      units.attributes[name] = s.unit;
      meanings.attributes[name] = s.meaning;
    }
    const std::string base = "scalars/" + section;
    c.groups[base] = std::move(values);
    c.groups[base + "/error"] = std::move(errors);
    c.groups[base + "/unit"] = std::move(units);
    c.groups[base + "/meaning"] = std::move(meanings);
  }
  for (const auto& [section, texts] : r.texts) {
    ckpt::Group g;
    for (const auto& [name, text] : texts) g.attributes[name] = text;
    c.groups["texts/" + section] = std::move(g);
  }
  ckpt::write_atomic(std::move(c), file);
}

Report read_results_h5(const fs::path& file) {
  const ckpt::Checkpoint c = ckpt::read(file);
  Report r;
  const auto text = [](const ckpt::Attribute& a) {
    return std::holds_alternative<std::string>(a) ? std::get<std::string>(a) : std::string();
  };
  const auto number = [](const ckpt::Attribute& a) {
    if (const auto* d = std::get_if<double>(&a)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(&a)) return static_cast<double>(*i);
    return std::nan("");
  };
  const auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::size_t start = 0;
    if (s.empty()) return out;
    for (;;) {
      const auto comma = s.find(',', start);
      out.push_back(s.substr(start, comma - start));
      if (comma == std::string::npos) return out;
      start = comma + 1;
    }
  };
  for (const auto& [key, g] : c.groups) {
    if (key.rfind("scalars/", 0) == 0) {
      const std::string rest = key.substr(8);
      const auto slash = rest.find('/');
      const std::string section = rest.substr(0, slash);
      const std::string part = slash == std::string::npos ? "" : rest.substr(slash + 1);
      for (const auto& [name, a] : g.attributes) {
        Scalar& s = r.scalars[section][name];
        if (part.empty()) s.value = number(a);
        else if (part == "error") s.error = std::isnan(number(a)) ? -1 : number(a);
        else if (part == "unit") s.unit = text(a);
        else if (part == "meaning") s.meaning = text(a);
      }
      continue;
    }
    if (key.rfind("texts/", 0) == 0) {
      for (const auto& [name, a] : g.attributes) r.texts[key.substr(6)][name] = text(a);
      continue;
    }
    const auto cols = g.attributes.find("columns");
    if (cols == g.attributes.end()) continue;
    Table t;
    const auto d = g.attributes.find("description");
    if (d != g.attributes.end()) t.description = text(d->second);
    const std::vector<std::string> names = split(text(cols->second));
    // Each column's own units attribute; files of format 1 had one comma-separated list on
    // the group instead.
    const auto u = g.attributes.find("units");
    std::vector<std::string> units = u == g.attributes.end() ? std::vector<std::string>() : split(text(u->second));
    units.resize(names.size());
    for (std::size_t k = 0; k < names.size(); ++k)
      if (const auto own = g.units.find(names[k]); own != g.units.end()) units[k] = own->second;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto col = g.columns.find(names[k]);
      if (col == g.columns.end()) throw ckpt::CheckpointError(file.string(), "/" + key + "/" + names[k], "missing column");
      std::vector<double> v;
      if (const auto* dv = std::get_if<std::vector<double>>(&col->second)) v = *dv;
      else for (const auto i : std::get<std::vector<std::int64_t>>(col->second)) v.push_back(static_cast<double>(i));
      t.add(names[k], units[k], std::move(v));
    }
    r.tables[key] = std::move(t);
  }
  return r;
}

void write_report(const Report& r, const fs::path& dir) {
  for (const auto& [name, t] : r.tables) check_table(name, t);
  std::error_code ec;
  for (const auto& [name, t] : r.tables) {
    const fs::path file = dir / (name + ".csv");
    fs::create_directories(file.parent_path(), ec);
    if (ec) fail(file.parent_path(), "cannot create: " + ec.message());
    write_csv(t, file);
  }
  write_summary_json(r, dir / "summary.json");
  try {
    write_results_h5(r, dir / "results.h5");
  } catch (const ckpt::CheckpointError& e) {
    fail(dir / "results.h5", e.what());
  }
}

StagedDirectory::StagedDirectory(fs::path final_dir) : final_(std::move(final_dir)) {
  if (final_.filename().empty()) final_ = final_.parent_path();  // "out/" -> "out"
  std::error_code ec;
  if (fs::exists(final_, ec) && !fs::is_directory(final_, ec)) fail(final_, "exists and is not a directory");
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) fail(parent, "cannot create: " + ec.message());
  std::string tmpl = (parent / (final_.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) fail(final_, std::string("cannot create a staging directory: ") + std::strerror(errno));
  staging_ = buf.data();
  // mkdtemp makes the directory private (0700); give it the permissions mkdir would.
  const ::mode_t mask = ::umask(0);
  ::umask(mask);
  fs::permissions(staging_, static_cast<fs::perms>(0777 & ~mask), ec);
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    // Swap the new analysis in atomically, then remove the old one (now at the staging path).
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
      fail(final_, std::string("cannot replace: ") + std::strerror(errno));
    committed_ = true;
    fs::remove_all(staging_, ec);
    return;
  }
  if (::rename(staging_.c_str(), final_.c_str()) != 0) fail(final_, std::string("cannot rename into place: ") + std::strerror(errno));
  committed_ = true;
}

}  // namespace gs::analysis
