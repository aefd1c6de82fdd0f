// libFuzzer target: the configuration parser must turn any byte string into either a Config
// or a ConfigError, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gs::Config c = gs::parse_config(text, "fuzz.toml");
    // What parses must also round-trip through the resolved TOML.
    if (!(gs::parse_config(gs::to_toml(c), "resolved.toml") == c)) __builtin_trap();
  } catch (const gs::ConfigError&) {
  }
  return 0;
}
