#pragma once
// A sweep design (docs/SWEEP.md): a base configuration plus lists of values for any
// configuration keys and a number of packings (seeds), expanded into points. Each point is one
// run of granular-sim with its own run directory DIR/runs/NAME. Parsing checks everything
// (every point's configuration is validated) before anything is written.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/config.hpp"

namespace gs::sweep {

// A bad sweep file: the message names the file and the key. Exit code 2.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One varied key and its values, each as TOML value text ("0.3", "\"arkode\"", "true").
struct Axis {
  std::string key;                  // "packing.polydispersity"
  std::string label;                // short name used in point names: "delta"
  std::vector<std::string> values;  // TOML text of each value, in file order
  std::vector<std::string> names;   // each value as it appears in a point name ("0.3")
};

struct Point {
  std::int64_t index = 0;           // 0 .. points-1: the Slurm array index
  std::string name;                 // "delta0.3_mu0.1_seed01": the run directory's name
  std::vector<std::size_t> value;   // index into each axis' values
  std::uint64_t seed = 0;           // packing.seed of this point
  std::string config_toml;          // the resolved configuration (gs::to_toml), its run.toml
  Config config;
  std::string config_digest;        // of its identity (sweep/identity.hpp), in its results-table row
};

struct Design {
  std::filesystem::path file;       // the sweep file
  std::string text;                 // its text
  std::string name;                 // sweep.name (default: the file's stem)
  std::string base_file;            // sweep.base, resolved ("" when none)
  std::vector<Axis> axes;           // in naming order: delta, mu, then the others by key
  std::vector<std::uint64_t> seeds; // the packings
  std::vector<Point> points;        // seed-major: every (delta, mu, ...) with the first seed,
                                    // then with the second, ...: a cut-short sweep covers the
                                    // whole design with fewer packings
  std::string digest;               // design_digest of every point's identity text
};

// Parses SWEEP.toml. Layout:
//   [sweep]
//   name = "paper"                  (optional)
//   base = "paper.toml"             (optional; relative to the sweep file; the sections below
//                                    override it key by key)
//   packings = 10                   (seeds first_seed .. first_seed + packings - 1), or
//   seeds = [1, 2, 3]
//   first_seed = 1
//   [sweep.parameters]
//   "packing.polydispersity" = [0.0, 0.05, ...]
//   "contact.friction" = [0.1, 0.3, 0.5]
//   [packing] ... [loading] ...     (base configuration, as in a granular-sim config file)
// Throws SweepError (bad [sweep] table) or ConfigError (a point's configuration is invalid),
// both naming the file and the key.
Design parse_design(const std::string& text, const std::filesystem::path& file);
Design load_design(const std::filesystem::path& file);

// The text of FILE; SweepError "FILE: WHAT does not exist or is not a file" (or "cannot be
// read") otherwise.
std::string read_text(const std::filesystem::path& file, const std::string& what);

// "25,1,13-15" -> {25, 1, 13, 14, 15}: indices below `points`, no repeats; SweepError otherwise.
std::vector<std::int64_t> parse_point_list(const std::string& text, std::int64_t points);

// DIR/runs/NAME
std::filesystem::path point_dir(const std::filesystem::path& dir, const Point& p);

// The text of RUN/run.toml when it is point p's configuration (it parses to p.config): the text
// the run was started with. Nothing when there is none or it holds another configuration.
std::optional<std::string> point_run_toml(const std::filesystem::path& run_dir, const Point& p);

// XXH3-128 over every point's name, "\n" and text_of(point), in point order, 32 hex digits. The
// design's digest hashes the identity texts; the text form, which manifests of earlier
// granular-sweeps hold, the points' run.toml texts.
std::string design_digest(const Design& d, const std::function<std::string(const Point&)>& text_of);

}  // namespace gs::sweep
