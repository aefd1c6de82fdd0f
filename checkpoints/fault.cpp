#include "checkpoints/fault.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

namespace gs::ckpt {

namespace {

struct Fault {
  std::string name;
  // Passes left before the fault fires; 0 = disabled. Atomic: the checkpoint writer thread
  // passes checkpoint.tmp_written while the main thread passes the others.
  std::atomic<long> remaining = 0;
};

Fault read_configuration() {
  const char* spec = std::getenv("GS_FAULT");
  const char* colon = spec ? std::strrchr(spec, ':') : nullptr;
  if (!colon) return Fault{};
  return Fault{std::string(spec, colon), std::strtol(colon + 1, nullptr, 10)};
}

Fault& configured() {
  static Fault f = read_configuration();  // a prvalue: no copy of the atomic
  return f;
}

}  // namespace

bool fault_point(const char* name) {
  Fault& f = configured();
  if (f.name != name || f.remaining.load() <= 0) return false;
  return f.remaining.fetch_sub(1) == 1;
}

void die() {
  ::kill(::getpid(), SIGKILL);
  std::_Exit(137);  // not reached
}

}  // namespace gs::ckpt
