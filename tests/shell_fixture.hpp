#pragma once
// Running a command line from a test: its exit code, whether SIGKILL ended it, and its
// output (stdout and stderr together); a fresh scratch directory and a file's bytes.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gs::test {

struct Result {
  int code;
  bool killed;
  std::string output;
};

inline Result shell(const std::string& cmd) {
  Result r{-1, false, {}};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // popen runs sh -c: a child killed by SIGKILL shows as exit 128 + 9.
  r.killed = WIFEXITED(status) && WEXITSTATUS(status) == 137;
  return r;
}

// An empty directory TMP/gs-PREFIX-NAME-PID, made afresh.
inline std::filesystem::path scratch(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("gs-" + prefix + "-" + name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace gs::test
