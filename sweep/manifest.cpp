#include "sweep/manifest.hpp"

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "app/snapshot.hpp"
#include "checkpoints/json.hpp"
#include "sweep/results.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {
namespace {

// What granular-analyze needs to write rows of this design's results table (the columns'
// design-dependent part, sweep/results.hpp).
void results_layout_json(json::PrettyWriter& w, const Design& d) {
  const analysis::TableLayout l = table_layout(d);
  w.StartObject();
  json::key(w, "axes");
  w.StartArray();
  for (const auto& a : l.axes) {
    w.StartObject();
    json::field(w, "label", a.label);
    json::field(w, "key", a.key);
    json::field(w, "unit", a.unit);
    w.EndObject();
  }
  w.EndArray();
  json::field(w, "cycles", l.cycles);
  json::field(w, "branch_samples", l.branch_samples);
  w.EndObject();
}

void write_manifest(const std::string& text, const fs::path& file) {
  // Unique temporary name: Slurm array tasks may write the same manifest at the same time.
  const fs::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, file);
}

// Whether `digest` is the design's digest in its text form (design_digest over the points'
// run.toml texts): with the run.toml this binary writes for every point, or with the run.toml of
// each point's run directory where that holds the point's configuration.
bool is_text_form_digest(const std::string& digest, const Design& d, const fs::path& dir) {
  if (digest == design_digest(d, [](const Point& p) { return p.config_toml; })) return true;
  return digest == design_digest(d, [&](const Point& p) { return point_run_toml(point_dir(dir, p), p).value_or(p.config_toml); });
}

}  // namespace

std::string manifest_json(const Design& d, const fs::path& dir) {
  json::rj::StringBuffer out;
  json::PrettyWriter w(out);
  w.SetIndent(' ', 2);
  w.StartObject();
  json::field(w, "format", "granular-solids-sweep");
  json::field(w, "format_version", std::int64_t{1});
  json::field(w, "name", d.name);
  json::field(w, "design_digest", d.digest);
  json::field(w, "sweep_file", fs::absolute(d.file).lexically_normal().string());
  json::field(w, "base_file", d.base_file);
  json::field(w, "sweep_text", d.text);
  json::field(w, "order", "seed-major: every combination of the axes with the first seed, then the next seed; the last axis "
                "varies fastest");
  json::key(w, "axes");
  w.StartArray();
  for (const Axis& a : d.axes) {
    w.StartObject();
    json::field(w, "key", a.key);
    json::field(w, "label", a.label);
    json::key(w, "values");
    w.StartArray();
    for (const std::string& v : a.values) json::string(w, v);
    w.EndArray();
    w.EndObject();
  }
  w.EndArray();
  json::key(w, "seeds");
  w.StartArray();
  for (const std::uint64_t seed : d.seeds) w.Uint64(seed);
  w.EndArray();
  json::key(w, "results_layout");
  results_layout_json(w, d);
  json::key(w, "points");
  w.StartArray();
  for (const Point& p : d.points) {
    w.StartObject();
    json::field(w, "index", p.index);
    json::field(w, "name", p.name);
    json::field(w, "dir", "runs/" + p.name);
    json::key(w, "seed");
    w.Uint64(p.seed);
    // The run's own: a run started by a granular-sim of another parameter table has the run_id
    // of its run.toml, which granular-analyze checks the run directory against.
    json::field(w, "run_id", run_id_of(point_run_toml(point_dir(dir, p), p).value_or(p.config_toml)));
    json::field(w, "config_digest", p.config_digest);
    json::key(w, "values");
    w.StartObject();
    for (std::size_t a = 0; a < d.axes.size(); ++a) json::field(w, d.axes[a].key, d.axes[a].values[p.value[a]]);
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
  return std::string(out.GetString(), out.GetSize()) + "\n";
}

void write_or_check_manifest(const Design& d, const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  std::error_code ec;
  if (fs::exists(file, ec)) {
    const std::string old = read_text(file, "sweep manifest");
    const std::string key = "\"design_digest\": \"";
    const auto at = old.find(key);
    const std::string digest = at == std::string::npos ? "" : old.substr(at + key.size(), 32);
    const bool text_form = digest != d.digest && is_text_form_digest(digest, d, dir);
    if (digest != d.digest && !text_form)
      throw SweepError(file.string() + ": this directory holds another sweep (design_digest " +
                       (digest.empty() ? std::string("missing") : digest) + ", this design's is " + d.digest +
                       "); choose a new --out, or rerun with the sweep file that made it");
    // The same design, recorded in the text form or without what granular-analyze needs to
    // append rows (the results layout, the points' digests): written again. Otherwise it stays
    // as it is, so that a rerun (every Slurm task) does not read every point's run.toml.
    if (text_form || old.find("\"results_layout\"") == std::string::npos || old.find("\"config_digest\"") == std::string::npos)
      write_manifest(manifest_json(d, dir), file);
    return;
  }
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw SweepError(dir.string() + ": exists and is not a directory");
  fs::create_directories(dir / "runs");
  write_manifest(manifest_json(d, dir), file);
}

}  // namespace gs::sweep
