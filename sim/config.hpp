#pragma once
// Run configuration: one table of parameters (sim/config.cpp, kParameters) drives parsing,
// validation, the defaults written to RUN/run.toml, `granular-sim check --defaults` and
// docs/CONFIG.md, so that they cannot drift apart. SI units throughout.
#include <string>
#include <string_view>
#include <vector>

#include "sim/parameters.hpp"

namespace gs {

// One row of the parameter table.
struct ParameterInfo {
  std::string key;          // "packing.grains"
  std::string type;         // "integer", "real", "string", "boolean"
  std::string unit;         // "m", "Pa", "1", ...
  std::string default_text; // as written in run.toml
  std::string range;        // human-readable, e.g. "[0, 1)"
  std::string meaning;
};

const std::vector<ParameterInfo>& parameter_table();

// Parse TOML text (file name used in messages). Unknown keys (with a did-you-mean), wrong
// types and out-of-range values throw ConfigError naming file and key. Missing keys take the
// defaults. Cross-key checks (grains fit in the box, dt below the stability limit) included.
Config parse_config(const std::string& toml_text, const std::string& file_name);

// The fully resolved configuration as TOML (every key, defaults filled in), parseable back to
// an identical Config. Written to RUN/run.toml and into every checkpoint.
std::string to_toml(const Config& c);
// The same as JSON (via cereal), for the journal and `check --json`: one object per section,
// on a single line so that it can be embedded in journal.jsonl.
std::string to_json(const Config& c);
// The parameter table as Markdown (docs/CONFIG.md) and as a plain text table (check --defaults).
std::string parameter_table_markdown();
std::string parameter_table_text();

// One key at a time, for clients that edit a configuration (the Python package): the value of
// `key` ("packing.grains") as TOML text (`200`, `0.3`, `"linear"`), and setting it from such
// text, read by the key's row of the table with parse_config's messages, `where` in place of the
// file name ("WHERE: key 'packing.grains' = 0 is out of range: ...", an unknown key with the
// nearest known one). Setting checks the key alone; check_config makes the checks across keys.
std::string value_toml(const Config& c, const std::string& key, const std::string& where);
void set_value_toml(Config& c, const std::string& key, const std::string& value_toml, const std::string& where);
// parse_config's checks across keys (grains fit the box, periodic width, time step, ...).
void check_config(const Config& c, const std::string& where);

// s as a TOML basic string, quoted, with the escapes \" \\ \n \t \r and \uXXXX for the other
// control characters (all of them also valid JSON and C).
std::string toml_string(std::string_view s);

// "verlet", "arkode", "cvode".
const char* integrator_name(IntegratorMethod m);
// Whether this build has the SUNDIALS integrators (CMake option GS_WITH_SUNDIALS).
bool sundials_available();

}  // namespace gs
