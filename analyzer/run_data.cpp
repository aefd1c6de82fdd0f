// load_run: a run directory read through the checkpoint contract (docs/CHECKPOINT.md) into
// plain data. Every checkpoint is read whole and verified (format, version, digest) by
// ckpt::read; this file adds what the analysis relies on: one run, contiguous cycles, the
// /samples and /peak tables complete, of equal column lengths and with valid row indices.
#include "analyzer/run_data.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <system_error>

#include <toml++/toml.h>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/run_directory.hpp"

namespace gs::analysis {
namespace {

namespace fs = std::filesystem;
using ckpt::CheckpointError;
using ckpt::names::hdf5_path;

// The checkpoint's names (checkpoints/names.hpp), spelled as paths: peak::contacts::i is the
// dataset /peak/contacts/i.
namespace root = ckpt::names::root;
namespace state = ckpt::names::state;
namespace samples = ckpt::names::samples;
namespace peak = ckpt::names::peak;

// "attribute /cycle": a root attribute as messages name it.
std::string root_label(const char* name) { return "attribute " + hdf5_path(root::kGroup, name); }

// An accessor on an in-memory Checkpoint throws without a file name; add it. The message
// of such an error is "checkpoint: OBJECT: WHAT"; keep WHAT.
[[noreturn]] void rethrow_with_file(const CheckpointError& e, const fs::path& file) {
  std::string what = e.what();
  const std::string prefix = "checkpoint: " + (e.object().empty() ? std::string() : e.object() + ": ");
  if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
  throw CheckpointError(file.string(), e.object(), what);
}

const ckpt::Attribute& root_attribute(const ckpt::Checkpoint& c, const char* name, const char* type) {
  const auto it = c.root.find(name);
  if (it == c.root.end())
    throw CheckpointError("", root_label(name), std::string("missing (expected a scalar ") + type + ")");
  return it->second;
}

template <class T>
const T& root_as(const ckpt::Checkpoint& c, const char* name, const char* type) {
  const ckpt::Attribute& a = root_attribute(c, name, type);
  if (const T* v = std::get_if<T>(&a)) return *v;
  throw CheckpointError("", root_label(name), std::string("expected scalar ") + type);
}

// Every column of a table has the table's length (the first column read sets it).
class TableReader {
 public:
  TableReader(const ckpt::Checkpoint& c, const char* group) : g_(c.group(group)), where_(hdf5_path(group)) {}

  std::vector<double> doubles(const std::string& name) { return checked(g_.doubles(name, where_), name); }
  std::vector<std::int64_t> integers(const std::string& name) { return checked(g_.integers(name, where_), name); }
  double real(const std::string& name) const { return g_.real(name, where_); }
  std::int64_t integer(const std::string& name) const { return g_.integer(name, where_); }
  const std::string& where() const { return where_; }
  std::size_t rows() const { return rows_ ? *rows_ : 0; }

 private:
  template <class V>
  const V& checked(const V& v, const std::string& name) {
    if (!rows_) rows_ = v.size();
    if (v.size() != *rows_)
      throw CheckpointError("", "dataset " + where_ + "/" + name,
                            "length " + std::to_string(v.size()) + " differs from the table's " + std::to_string(*rows_));
    return v;
  }

  const ckpt::Group& g_;
  std::string where_;
  std::optional<std::size_t> rows_;
};

Samples read_samples(const ckpt::Checkpoint& c) {
  TableReader t(c, samples::kGroup);
  Samples s;
  s.eps_yy = t.doubles(samples::eps_yy);
  s.step = t.integers(samples::step);
  s.phase = t.integers(samples::phase);
  s.time = t.doubles(samples::time);
  s.sigma_xx = t.doubles(samples::sigma_xx);
  s.sigma_yy = t.doubles(samples::sigma_yy);
  s.sigma_xy = t.doubles(samples::sigma_xy);
  s.wall_force_bottom = t.doubles(samples::wall_force_bottom);
  s.wall_force_top = t.doubles(samples::wall_force_top);
  s.porosity = t.doubles(samples::porosity);
  s.coordination = t.doubles(samples::coordination);
  s.kinetic_energy = t.doubles(samples::kinetic_energy);
  return s;
}

void check_rows(const std::vector<std::int64_t>& index, std::size_t n, const std::string& dataset,
                const std::string& into) {
  for (std::size_t k = 0; k < index.size(); ++k)
    if (index[k] < 0 || static_cast<std::size_t>(index[k]) >= n)
      throw CheckpointError("", "dataset " + dataset,
                            "row " + std::to_string(k) + ": index " + std::to_string(index[k]) + " outside " + into +
                                " (" + std::to_string(n) + " rows)");
}

Peak read_peak(const ckpt::Checkpoint& c) {
  Peak p;
  const TableReader top(c, peak::kGroup);
  p.cycle = top.integer(peak::cycle);
  p.step = top.integer(peak::step);
  p.time = top.real(peak::time);
  p.eps_yy = top.real(peak::eps_yy);
  p.sigma_xx = top.real(peak::sigma_xx);
  p.sigma_yy = top.real(peak::sigma_yy);
  p.sigma_xy = top.real(peak::sigma_xy);
  p.mean_radius = top.real(peak::mean_radius);
  p.width = top.real(peak::width);
  p.y_bottom = top.real(peak::y_bottom);
  p.y_top = top.real(peak::y_top);

  TableReader g(c, peak::grains::kGroup);
  p.x = g.doubles(peak::grains::x);
  p.id = g.integers(peak::grains::id);
  p.y = g.doubles(peak::grains::y);
  p.radius = g.doubles(peak::grains::radius);

  TableReader k(c, peak::contacts::kGroup);
  p.ci = k.integers(peak::contacts::i);
  p.cj = k.integers(peak::contacts::j);
  p.normal_force = k.doubles(peak::contacts::normal_force);
  p.tangential_force = k.doubles(peak::contacts::tangential_force);
  p.overlap = k.doubles(peak::contacts::overlap);
  p.branch_x = k.doubles(peak::contacts::branch_x);
  p.branch_y = k.doubles(peak::contacts::branch_y);
  p.normal_x = k.doubles(peak::contacts::normal_x);
  p.normal_y = k.doubles(peak::contacts::normal_y);
  check_rows(p.ci, p.grains(), hdf5_path(peak::contacts::kGroup, peak::contacts::i), g.where());
  check_rows(p.cj, p.grains(), hdf5_path(peak::contacts::kGroup, peak::contacts::j), g.where());

  TableReader w(c, peak::wall_contacts::kGroup);
  p.wall_grain = w.integers(peak::wall_contacts::grain);
  p.wall_side = w.integers(peak::wall_contacts::wall);
  p.wall_normal_force = w.doubles(peak::wall_contacts::normal_force);
  p.wall_tangential_force = w.doubles(peak::wall_contacts::tangential_force);
  p.wall_overlap = w.doubles(peak::wall_contacts::overlap);
  check_rows(p.wall_grain, p.grains(), hdf5_path(peak::wall_contacts::kGroup, peak::wall_contacts::grain),
             g.where());
  check_rows(p.wall_side, 2, hdf5_path(peak::wall_contacts::kGroup, peak::wall_contacts::wall),
             "the two walls (0 bottom, 1 top)");
  return p;
}

// The resolved configuration is complete (every default filled in), so a missing key means a
// foreign or damaged text, not an old default.
RunParameters read_parameters(const std::string& text) {
  const std::string where = root_label(root::config);
  toml::table doc;
  try {
    doc = toml::parse(std::string_view(text), std::string_view(root::config));
  } catch (const toml::parse_error& e) {
    throw CheckpointError("", where, std::string("not valid TOML: ") + std::string(e.description()));
  }
  const auto real = [&](const char* key) {
    const auto v = doc.at_path(key).value<double>();  // integers convert too
    if (!v) throw CheckpointError("", where, std::string("key ") + key + ": missing or not a number");
    return *v;
  };
  const auto integer = [&](const char* key) {
    const auto v = doc.at_path(key).value_exact<std::int64_t>();
    if (!v) throw CheckpointError("", where, std::string("key ") + key + ": missing or not an integer");
    return *v;
  };
  RunParameters p;
  p.grains = integer("packing.grains");
  p.polydispersity = real("packing.polydispersity");
  p.mean_radius = real("packing.mean_radius");
  p.density = real("packing.density");
  p.friction = real("contact.friction");
  p.normal_stiffness = real("contact.normal_stiffness");
  p.tangential_stiffness = real("contact.tangential_stiffness");
  p.max_strain = real("loading.max_strain");
  p.loop_tolerance = real("loading.loop_tolerance");
  p.min_cycles = integer("loading.min_cycles");
  if (const auto v = doc.at_path("loading.stationarity").value<std::string>()) p.stationarity = *v;
  return p;
}

// /state/protocol's finish_reason attribute: empty while the run goes on. The analysis needs
// only the samples and the peak, so a checkpoint without the restart state (one written by
// another tool) is read as a run of unknown end, not refused.
std::string finish_reason(const ckpt::Checkpoint& c) {
  const auto g = c.groups.find(state::protocol::kGroup);
  if (g == c.groups.end()) return "";
  const auto a = g->second.attributes.find(state::protocol::finish_reason);
  if (a == g->second.attributes.end()) return "";
  if (!std::holds_alternative<std::string>(a->second))
    throw CheckpointError("", hdf5_path(state::protocol::kGroup, state::protocol::finish_reason),
                          "not a string attribute");
  return std::get<std::string>(a->second);
}

std::vector<ckpt::ListedCheckpoint> listed_checkpoints(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::exists(run_dir, ec))
    throw std::invalid_argument("run directory " + run_dir.string() + ": does not exist");
  if (!fs::is_directory(run_dir, ec))
    throw std::invalid_argument("run directory " + run_dir.string() + ": not a directory");
  const std::string expected = " (a run directory holds checkpoints/cycle-NNNN.h5, docs/CHECKPOINT.md)";
  if (!fs::is_directory(run_dir / ckpt::kCheckpointsDir, ec))
    throw std::invalid_argument("run directory " + run_dir.string() + ": not a run: no checkpoints/" + expected);
  std::vector<ckpt::ListedCheckpoint> out = ckpt::list_checkpoints(run_dir);
  if (out.empty())
    throw std::invalid_argument("run directory " + run_dir.string() + ": not a run: no checkpoints/cycle-NNNN.h5" +
                                expected);
  return out;
}

}  // namespace

RunData load_run(const std::filesystem::path& run_dir) {
  const std::vector<ckpt::ListedCheckpoint> listed = listed_checkpoints(run_dir);
  RunData run;
  run.dir = run_dir;
  for (std::size_t n = 0; n < listed.size(); ++n) {
    const ckpt::ListedCheckpoint& l = listed[n];
    const ckpt::Checkpoint c = ckpt::read(l.file);  // names the file itself
    try {
      const std::int64_t cycle = root_as<std::int64_t>(c, root::cycle, "int64");
      if (cycle != l.cycle)
        throw CheckpointError("", root_label(root::cycle),
                              "cycle " + std::to_string(cycle) + " does not match the file name");
      const std::string& run_id = root_as<std::string>(c, root::run_id, "string");
      if (n == 0) {
        if (cycle > 1)
          throw CheckpointError("", "", "the run's first checkpoint is cycle " + std::to_string(cycle) +
                                            " (expected " + ckpt::checkpoint_file_name(0) + " or " +
                                            ckpt::checkpoint_file_name(1) + ")");
        run.run_id = run_id;
        run.config_toml = root_as<std::string>(c, root::config, "string");
        run.parameters = read_parameters(run.config_toml);
      } else {
        if (run_id != run.run_id)
          throw CheckpointError("", root_label(root::run_id),
                                "foreign checkpoint: run_id " + run_id + " differs from " + run.run_id + " of " +
                                    listed.front().file.filename().string());
        if (cycle != listed[n - 1].cycle + 1) {
          throw CheckpointError(ckpt::checkpoint_path(run_dir, listed[n - 1].cycle + 1).string(), "",
                                "missing: the run's checkpoints jump from cycle " + std::to_string(listed[n - 1].cycle) +
                                    " to " + std::to_string(cycle));
        }
      }
      Cycle cy;
      cy.cycle = cycle;
      cy.file = l.file;
      cy.samples = read_samples(c);
      // Every cycle >= 1 keeps its maximum compression (/peak); cycle-0000 has none.
      if (cycle >= 1) cy.peak = read_peak(c);
      run.cycles.push_back(std::move(cy));
      if (n + 1 == listed.size()) run.finish_reason = finish_reason(c);
    } catch (const CheckpointError& e) {
      if (!e.file().empty()) throw;
      rethrow_with_file(e, l.file);
    }
  }
  return run;
}

}  // namespace gs::analysis
