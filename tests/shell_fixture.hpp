#pragma once
// Running a command line from a test: its exit code, whether SIGKILL ended it, and its
// output (stdout and stderr together).
#include <sys/wait.h>

#include <array>
#include <cstdio>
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

}  // namespace gs::test
