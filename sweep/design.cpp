#include "sweep/design.hpp"

#include <xxhash.h>

#include <algorithm>
#include <memory>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "checkpoints/run_directory.hpp"
#include "sweep/identity.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {
namespace {

// Short names of the paper's axes in point names; other keys use their last component.
const std::map<std::string, std::string> kLabels = {
    {"packing.polydispersity", "delta"}, {"contact.friction", "mu"}, {"packing.grains", "N"}};
// The naming (and enumeration) order: the paper's axes first, the others by key.
int axis_rank(const std::string& key) {
  if (key == "packing.polydispersity") return 0;
  if (key == "contact.friction") return 1;
  return 2;
}

toml::table parse_toml(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& err) {
    const auto& at = err.source().begin;
    throw SweepError(file + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                     ": TOML syntax error: " + std::string(err.description()));
  }
}

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

// A value as it appears in a directory name: digits, letters, '.', '+', '-' only.
std::string value_name(const toml::node& n, bool exact) {
  char buf[64];
  if (const auto* d = n.as_floating_point()) {
    std::snprintf(buf, sizeof buf, exact ? "%.17g" : "%g", d->get());
    return buf;
  }
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  std::string s = n.is_string() ? n.as_string()->get() : node_text(n);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-') c = '-';
  return s;
}

bool is_config_key(const std::string& key) {
  for (const ParameterInfo& p : parameter_table())
    if (p.key == key) return true;
  return false;
}

std::string hex128(const XXH128_hash_t& h) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016" PRIx64 "%016" PRIx64, static_cast<std::uint64_t>(h.high64),
                static_cast<std::uint64_t>(h.low64));
  return buf;
}

// Sets section.field of `t` to `value` (a copy), creating the section.
void set_key(toml::table& t, const std::string& key, const toml::node& value) {
  const auto dot = key.find('.');
  const std::string section = key.substr(0, dot), field = key.substr(dot + 1);
  if (!t[section].is_table()) t.insert_or_assign(section, toml::table{});
  toml::table& s = *t[section].as_table();
  value.visit([&](const auto& v) { s.insert_or_assign(field, v); });
}

}  // namespace

std::string read_text(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw SweepError(file.string() + ": " + what + " does not exist or is not a file");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  if (!in) throw SweepError(file.string() + ": " + what + " cannot be read");
  return os.str();
}

std::vector<std::int64_t> parse_point_list(const std::string& text, std::int64_t points) {
  std::vector<std::int64_t> out;
  std::set<std::int64_t> seen;
  const auto bad = [&](const std::string& why) {
    return SweepError("--points " + text + ": " + why + " (expected indices and ranges in 0.." +
                      std::to_string(points - 1) + ", e.g. 25,1,13-15)");
  };
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    long long a = -1, b = -1;
    char tail = 0;
    if (std::sscanf(item.c_str(), "%lld-%lld%c", &a, &b, &tail) == 2) {
    } else if (std::sscanf(item.c_str(), "%lld%c", &a, &tail) == 1) {
      b = a;
    } else {
      throw bad("'" + item + "' is not an index or a range");
    }
    if (a < 0 || b < a || b >= points) throw bad("'" + item + "' is out of range");
    for (long long k = a; k <= b; ++k) {
      if (!seen.insert(k).second) throw bad("point " + std::to_string(k) + " is given twice");
      out.push_back(k);
    }
  }
  if (out.empty()) throw bad("no point");
  return out;
}

fs::path point_dir(const fs::path& dir, const Point& p) { return dir / "runs" / p.name; }

std::optional<std::string> point_run_toml(const fs::path& run_dir, const Point& p) {
  const fs::path file = run_dir / ckpt::kRunConfigFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  std::string text;
  try {
    text = read_text(file, "run configuration");
    if (!(parse_config(text, file.string()) == p.config)) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable, or no configuration of this binary: not the point's
  }
  return text;
}

std::string design_digest(const Design& d, const std::function<std::string(const Point&)>& text_of) {
  // Owned, so that an exception of text_of frees it.
  const std::unique_ptr<XXH3_state_t, decltype(&XXH3_freeState)> state(XXH3_createState(), &XXH3_freeState);
  XXH3_state_t* h = state.get();
  XXH3_128bits_reset(h);
  for (const Point& p : d.points) {
    const std::string text = text_of(p);
    XXH3_128bits_update(h, p.name.data(), p.name.size());
    XXH3_128bits_update(h, "\n", 1);
    XXH3_128bits_update(h, text.data(), text.size());
  }
  return hex128(XXH3_128bits_digest(h));
}

namespace {

// "FILE: key 'sweep.KEY' WHAT"
SweepError key_error(const std::string& fname, const std::string& key, const std::string& what) {
  return SweepError(fname + ": key 'sweep." + key + "' " + what);
}

// The [sweep] table, taken out of the document (what remains is the base configuration's
// sections), with every key known.
toml::table take_sweep_table(toml::table& doc, const std::string& fname) {
  const toml::node* sweep_node = doc.get("sweep");
  if (!sweep_node || !sweep_node->is_table())
    throw SweepError(fname + ": missing table [sweep] (the design: packings or seeds, and [sweep.parameters]); "
                     "a plain configuration file is run with granular-sim run");
  toml::table sweep = *sweep_node->as_table();
  doc.erase("sweep");
  static const std::set<std::string> kKnown = {"name", "base", "packings", "seeds", "first_seed", "parameters"};
  for (const auto& [k, v] : sweep)
    if (!kKnown.count(std::string(k.str())))
      throw key_error(fname, std::string(k.str()), "is unknown: expected name, base, packings, seeds, first_seed, parameters");
  return sweep;
}

// The base configuration: sweep.base's file if given, overridden key by key by the sections
// of the sweep file itself; valid on its own. Sets d.base_file.
toml::table base_configuration(const toml::table& sweep, const toml::table& sections, const fs::path& file, Design& d) {
  const std::string fname = file.string();
  toml::table base;
  if (const toml::node* n = sweep.get("base")) {
    if (!n->is_string()) throw key_error(fname, "base", "must be a string (a configuration file, relative to " + fname + ")");
    fs::path b = n->as_string()->get();
    if (b.is_relative()) b = file.parent_path() / b;
    d.base_file = b.lexically_normal().string();
    const std::string btext = read_text(b, "the base configuration (sweep.base)");
    parse_config(btext, d.base_file);  // its own errors name it
    base = parse_toml(btext, d.base_file);
  }
  for (const auto& [section, node] : sections) {
    const toml::table* t = node.as_table();
    if (!t) {  // let the configuration parser name it
      base.insert_or_assign(section, toml::table{});
      continue;
    }
    for (const auto& [field, value] : *t) set_key(base, std::string(section.str()) + "." + std::string(field.str()), value);
  }
  std::ostringstream os;
  os << base;
  parse_config(os.str(), fname);  // the base configuration by itself
  return base;
}

// The packings: sweep.seeds, or sweep.packings seeds from sweep.first_seed (default 1 of 1).
std::vector<std::uint64_t> design_seeds(const toml::table& sweep, const std::string& fname) {
  std::vector<std::uint64_t> seeds;
  const toml::node* packings = sweep.get("packings");
  const toml::node* given = sweep.get("seeds");
  if (packings && given) throw key_error(fname, "packings", "and sweep.seeds are both given: give one of them");
  if (given) {
    const toml::array* a = given->as_array();
    if (!a || a->empty()) throw key_error(fname, "seeds", "must be a non-empty array of non-negative integers");
    for (const toml::node& s : *a) {
      if (!s.is_integer() || s.as_integer()->get() < 0)
        throw key_error(fname, "seeds", "must be a non-empty array of non-negative integers, got " + node_text(s));
      seeds.push_back(static_cast<std::uint64_t>(s.as_integer()->get()));
    }
    std::set<std::uint64_t> unique(seeds.begin(), seeds.end());
    if (unique.size() != seeds.size()) throw key_error(fname, "seeds", "has a seed twice");
    return seeds;
  }
  std::int64_t n = 1, first = 1;
  if (packings) {
    if (!packings->is_integer() || packings->as_integer()->get() < 1 || packings->as_integer()->get() > 100000)
      throw key_error(fname, "packings", "= " + node_text(*packings) + ": expected an integer in [1, 100000] (packings per point)");
    n = packings->as_integer()->get();
  }
  if (const toml::node* f = sweep.get("first_seed")) {
    if (!f->is_integer() || f->as_integer()->get() < 0) throw key_error(fname, "first_seed", "must be a non-negative integer");
    first = f->as_integer()->get();
  }
  for (std::int64_t k = 0; k < n; ++k) seeds.push_back(static_cast<std::uint64_t>(first + k));
  return seeds;
}

// One entry of [sweep.parameters]: the key and its values, with the names the points get.
Axis parse_axis(const std::string& given_key, const toml::node& v, const std::string& fname) {
  std::string key = given_key;
  // Unquoted dotted keys (packing.polydispersity = [...]) arrive as nested tables.
  if (const toml::table* sub = v.as_table()) {
    if (sub->size() != 1 || !sub->begin()->second.is_array())
      throw key_error(fname, "parameters." + key, "must be \"section.key\" = [values]");
    key += '.';
    key += sub->begin()->first.str();
  }
  const toml::node& vals = v.is_table() ? v.as_table()->begin()->second : v;
  const std::string where = "parameters.\"" + key + "\"";
  if (!is_config_key(key)) throw key_error(fname, where, "is not a configuration key (granular-sim check --defaults lists them)");
  if (key == "packing.seed") throw key_error(fname, where, "is not varied here: use sweep.packings or sweep.seeds");
  const toml::array* a = vals.as_array();
  if (!a || a->empty()) throw key_error(fname, where, "must be a non-empty array of values");
  Axis ax;
  ax.key = key;
  const auto it = kLabels.find(key);
  ax.label = it != kLabels.end() ? it->second : key.substr(key.find('.') + 1);
  // Short value names (0.3) where they tell the values apart, exact ones (0.30000000000000004) where not.
  for (bool exact : {false, true}) {
    ax.values.clear();
    ax.names.clear();
    for (const toml::node& e : *a) {
      if (e.is_array() || e.is_table()) throw key_error(fname, where, "must be an array of plain values, got " + node_text(e));
      ax.values.push_back(node_text(e));
      ax.names.push_back(value_name(e, exact));
    }
    std::set<std::string> unique(ax.names.begin(), ax.names.end());
    if (unique.size() == ax.names.size()) break;
    if (exact) throw key_error(fname, where, "has a value twice");
  }
  return ax;
}

// The axes of [sweep.parameters] in naming order (delta, mu, then the others by key); labels
// that would collide fall back to the full key.
std::vector<Axis> design_axes(const toml::table& sweep, const std::string& fname) {
  std::vector<Axis> axes;
  if (const toml::node* p = sweep.get("parameters")) {
    const toml::table* t = p->as_table();
    if (!t) throw key_error(fname, "parameters", "must be a table [sweep.parameters] of \"section.key\" = [values]");
    for (const auto& [k, v] : *t) axes.push_back(parse_axis(std::string(k.str()), v, fname));
  }
  std::stable_sort(axes.begin(), axes.end(), [](const Axis& a, const Axis& b) {
    return std::pair(axis_rank(a.key), a.key) < std::pair(axis_rank(b.key), b.key);
  });
  std::set<std::string> labels;
  for (const Axis& a : axes) labels.insert(a.label);
  if (labels.size() != axes.size())
    for (Axis& a : axes) {
      a.label = a.key;
      std::replace(a.label.begin(), a.label.end(), '.', '-');
    }
  return axes;
}

// Combination c of the axes' values (0 .. product of the axis sizes - 1): the index into each
// axis' values, the last axis fastest.
std::vector<std::size_t> combination(const std::vector<Axis>& axes, std::size_t c) {
  std::vector<std::size_t> value(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    value[a] = c % axes[a].values.size();
    c /= axes[a].values.size();
  }
  return value;
}

// "delta0.3_mu0.1_seed01": each axis' label and value name, then the seed, zero-padded to
// `seed_width` digits.
std::string point_name(const std::vector<Axis>& axes, const Point& p, int seed_width) {
  std::string name;
  for (std::size_t a = 0; a < axes.size(); ++a) name += axes[a].label + axes[a].names[p.value[a]] + '_';
  char sn[32];
  std::snprintf(sn, sizeof sn, "seed%0*llu", seed_width, static_cast<unsigned long long>(p.seed));
  return name + sn;
}

// The point's configuration as TOML text: the base configuration with the point's axis values
// and its seed as packing.seed.
std::string point_toml(const toml::table& base, const std::vector<Axis>& axes, const Point& p) {
  toml::table t = base;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    // Re-parse the value text: the simplest faithful copy of one TOML value.
    const toml::table v = toml::parse("v = " + axes[a].values[p.value[a]]);
    set_key(t, axes[a].key, *v.get("v"));
  }
  set_key(t, "packing.seed", toml::value<std::int64_t>(static_cast<std::int64_t>(p.seed)));
  std::ostringstream os;
  os << t;
  return os.str();
}

// The points, seed-major, the last axis fastest, each with its resolved configuration and its
// config_digest; the design digest over every point's name and identity.
void make_points(Design& d, const toml::table& base, const std::string& fname) {
  std::size_t combos = 1;
  for (const Axis& a : d.axes) combos *= a.values.size();
  if (combos * d.seeds.size() > 1000000) throw SweepError(fname + ": the design has more than 10^6 points");
  const std::uint64_t max_seed = *std::max_element(d.seeds.begin(), d.seeds.end());
  const int seed_width = static_cast<int>(std::to_string(max_seed).size());
  for (const std::uint64_t seed : d.seeds)
    for (std::size_t c = 0; c < combos; ++c) {
      Point p;
      p.index = static_cast<std::int64_t>(d.points.size());
      p.seed = seed;
      p.value = combination(d.axes, c);
      p.name = point_name(d.axes, p, seed_width);
      p.config = parse_config(point_toml(base, d.axes, p), fname + " (point " + std::to_string(p.index) + ", " + p.name + ")");
      p.config_toml = to_toml(p.config);
      p.config_digest = config_digest(p.config);
      d.points.push_back(std::move(p));
    }
  d.digest = design_digest(d, [](const Point& p) { return identity_text(p.config); });
}

}  // namespace

Design parse_design(const std::string& text, const fs::path& file) {
  const std::string fname = file.string();
  Design d;
  d.file = file;
  d.text = text;
  toml::table doc = parse_toml(text, fname);
  const toml::table sweep = take_sweep_table(doc, fname);
  d.name = file.stem().string();
  if (const toml::node* n = sweep.get("name")) {
    if (!n->is_string()) throw key_error(fname, "name", "must be a string");
    d.name = n->as_string()->get();
  }
  const toml::table base = base_configuration(sweep, doc, file, d);
  d.seeds = design_seeds(sweep, fname);
  d.axes = design_axes(sweep, fname);
  make_points(d, base, fname);
  return d;
}

Design load_design(const fs::path& file) {
  return parse_design(read_text(file, "sweep file"), file);
}

}  // namespace gs::sweep
