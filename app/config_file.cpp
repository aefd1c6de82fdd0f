#include "app/config_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace gs {

Config load_config(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw ConfigError(path + ": configuration file does not exist");
  if (!fs::is_regular_file(path, ec))
    throw ConfigError(path + ": configuration file is not a regular file");
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.is_open() || in.bad()) throw ConfigError(path + ": configuration file cannot be read");
  return parse_config(text, path);
}

}  // namespace gs
