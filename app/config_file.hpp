#pragma once
// A configuration file (docs/CONFIG.md) read and parsed by the parameter table (sim/config.hpp).
#include <string>

#include "sim/config.hpp"

namespace gs {

// The configuration in the TOML file `path`. A missing, unreadable or non-regular file, and
// every error of parse_config, throw ConfigError naming the file (exit code 2).
Config load_config(const std::string& path);

}  // namespace gs
