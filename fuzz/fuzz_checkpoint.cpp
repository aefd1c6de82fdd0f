// libFuzzer target: the checkpoint reader must turn any file into either a verified
// Checkpoint or a CheckpointError naming the file, never a crash or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "checkpoints/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/gs-fuzz-checkpoint-" + std::to_string(getpid()) + ".h5";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const gs::ckpt::Checkpoint c = gs::ckpt::read(path);
    (void)gs::ckpt::digest(c);
  } catch (const gs::ckpt::CheckpointError&) {
  }
  return 0;
}
