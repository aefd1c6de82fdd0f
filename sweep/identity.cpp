#include "sweep/identity.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <stdexcept>
#include <string_view>

#include <toml++/toml.h>

#include "analyzer/results_table.hpp"

namespace gs::sweep {
namespace {

// Each key's reference value: its default when the identity digest was defined, kept as it was.
// A key at its reference value is left out of the identity. A changed default therefore shows:
// configurations at the new default name the key, and differ from the runs made at the old one.
const std::map<std::string_view, std::string_view> kReference = {
    {"compaction.approach_porosity", "0.25"},
    {"compaction.approach_speed", "25.0"},
    {"compaction.friction", "0.0"},
    {"compaction.relax_energy_fraction", "1e-04"},
    {"compaction.relax_max_time", "0.02"},
    {"compaction.target_porosity", "0.15"},
    {"compaction.wall_speed", "5.0"},
    {"contact.friction", "0.3"},
    {"contact.law", "\"linear\""},
    {"contact.match_overlap", "0.0"},
    {"contact.normal_stiffness", "1.913e+11"},
    {"contact.poisson_ratio", "0.08"},
    {"contact.tangential_stiffness", "1.8332e+11"},
    {"contact.young_modulus", "9.504e+10"},
    {"damping.background", "0.0"},
    {"damping.mode", "\"restitution\""},
    {"damping.normal_coefficient", "2e-07"},
    {"damping.restitution", "0.7"},
    {"damping.tangential_coefficient", "2e-07"},
    {"damping.tangential_fraction", "0.5"},
    {"integrator.absolute_tolerance", "1e-09"},
    {"integrator.max_step_fraction", "0.1"},
    {"integrator.method", "\"verlet\""},
    {"integrator.relative_tolerance", "1e-06"},
    {"loading.inertial_number", "0.001"},
    {"loading.loop_tolerance", "0.001"},
    {"loading.max_cycles", "30"},
    {"loading.max_strain", "0.1"},
    {"loading.min_cycles", "3"},
    {"loading.rate_control", "\"inertial\""},
    {"loading.reference_pressure", "1e+09"},
    {"loading.samples_per_branch", "100"},
    {"loading.stationarity", "\"statistical\""},
    {"loading.stationarity_tolerance", "0.001"},
    {"loading.stationarity_window", "6"},
    {"neighbors.skin", "0.2"},
    {"output.checkpoint_vtk", "true"},
    {"output.frames_per_branch", "0"},
    {"packing.density", "2650.0"},
    {"packing.file", "\"\""},
    {"packing.grains", "1000"},
    {"packing.height", "150.0"},
    {"packing.max_initial_overlap", "0.25"},
    {"packing.mean_radius", "0.02"},
    {"packing.polydispersity", "0.5"},
    {"packing.seed", "1"},
    {"packing.width", "50.0"},
    {"safety.check_interval", "1000"},
    {"safety.max_overlap", "1.0"},
    {"time.step", "0.0"},
    {"time.step_fraction", "0.1"}
};

std::string real(double x) {
  char buf[64];
  std::string s(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
  if (s.find_first_not_of("+-0123456789") == std::string::npos) s += ".0";
  return s;
}

// The value of `key` in c, in the identity's own form.
std::string canonical_value(const Config& c, const std::string& key) {
  const std::string text = value_toml(c, key, "identity");
  const toml::table t = toml::parse("v = " + text);
  const toml::node& v = *t.get("v");
  if (const auto* i = v.as_integer()) return std::to_string(i->get());
  if (const auto* d = v.as_floating_point()) return real(d->get());
  if (const auto* b = v.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = v.as_string()) return toml_string(s->get());
  throw std::logic_error("identity_text: key '" + key + "' has a value of no plain type: " + text);
}

std::vector<std::string> sorted_keys() {
  std::vector<std::string> keys;
  for (const ParameterInfo& p : parameter_table()) keys.push_back(p.key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace

std::string identity_text(const Config& c) {
  static const Config defaults;
  std::string out;
  for (const std::string& key : sorted_keys()) {
    const std::string value = canonical_value(c, key);
    const auto ref = kReference.find(key);
    if (value == (ref != kReference.end() ? std::string(ref->second) : canonical_value(defaults, key))) continue;
    out += key + " = " + value + "\n";
  }
  return out;
}

std::string config_digest(const Config& c) { return analysis::text_digest(identity_text(c)); }

std::vector<std::string> keys_without_reference() {
  std::vector<std::string> out;
  for (const std::string& key : sorted_keys())
    if (!kReference.count(key)) out.push_back(key);
  return out;
}

}  // namespace gs::sweep
