#include "checkpoints/fault.hpp"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

namespace gs::ckpt {

namespace {

struct Fault {
  std::string name;
  long remaining = 0;  // passes left before the fault fires; 0 = disabled
};

Fault& configured() {
  static Fault f = [] {
    Fault x;
    const char* spec = std::getenv("GS_FAULT");
    if (!spec) return x;
    const char* colon = std::strrchr(spec, ':');
    if (!colon) return x;
    x.name.assign(spec, colon);
    x.remaining = std::strtol(colon + 1, nullptr, 10);
    return x;
  }();
  return f;
}

}  // namespace

bool fault_point(const char* name) {
  Fault& f = configured();
  if (f.remaining <= 0 || f.name != name) return false;
  return --f.remaining == 0;
}

void die() {
  ::kill(::getpid(), SIGKILL);
  std::_Exit(137);  // not reached
}

}  // namespace gs::ckpt
