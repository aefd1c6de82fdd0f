// The seal of a checkpoint file (docs/CHECKPOINT.md "The seal"): its length and XXH3-128
// in the HDF5 user block at its start, written after HDF5 closed the file and checked
// before HDF5 opens it.
#include "checkpoints/seal.hpp"

#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

#include "checkpoints/error.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail_errno(const std::string& shown, const std::string& what) {
  throw CheckpointError(shown, "", what + ": " + std::strerror(errno));
}

// The seal: the first kSealBytes of every checkpoint are an HDF5 user block (HDF5, h5py and
// h5dump skip it) holding the length and XXH3-128 of the bytes after it. read() checks the
// seal before HDF5 parses anything, so a damaged file is refused without HDF5 ever walking
// damaged metadata (HDF5 1.10 can loop forever on a damaged global heap: found by fuzzing).
constexpr char kSealMagic[] = "granular-solids-checkpoint seal v1\n";

std::string seal_text(std::uintmax_t length, const std::string& hash) {
  std::string text = std::string(kSealMagic) + "length " + std::to_string(length) + "\nxxh3-128 " + hash + "\n";
  text.resize(kSealBytes, '\0');
  return text;
}

// The file's seal block (its first kSealBytes, or fewer if it is shorter), and the length
// and XXH3-128 of the bytes after it, streamed in blocks of 1 MiB: a checkpoint of a million
// grains (~290 MB) is never held in memory whole just to check its seal.
struct SealedBytes {
  std::string head;
  std::uintmax_t length = 0;  // bytes after the seal block
  std::string hash;           // their XXH3-128 as hex
};

SealedBytes hash_after_seal(const fs::path& file, const std::string& shown) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_errno(shown, "cannot open");
  SealedBytes out;
  out.head.resize(kSealBytes);
  in.read(out.head.data(), static_cast<std::streamsize>(kSealBytes));
  out.head.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) fail_errno(shown, "cannot read");
  const std::unique_ptr<XXH3_state_t, decltype(&XXH3_freeState)> state(XXH3_createState(), &XXH3_freeState);
  if (!state || XXH3_128bits_reset(state.get()) != XXH_OK) throw std::bad_alloc();
  std::vector<char> block(std::size_t{1} << 20);
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    XXH3_128bits_update(state.get(), block.data(), got);
    out.length += got;
  }
  if (in.bad()) fail_errno(shown, "cannot read");
  const XXH128_hash_t h = XXH3_128bits_digest(state.get());
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  out.hash = buf;
  return out;
}

}  // namespace

void write_seal(const fs::path& file, const std::string& shown) {
  const SealedBytes b = hash_after_seal(file, shown);
  if (b.head.size() < kSealBytes) throw CheckpointError(shown, "", "file shorter than its seal block");
  const std::string text = seal_text(b.length, b.hash);
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.write(text.data(), static_cast<std::streamsize>(text.size()));
  io.flush();
  if (!io) fail_errno(shown, "cannot write the seal");
}

void check_seal(const fs::path& file, const std::string& shown) {
  const SealedBytes b = hash_after_seal(file, shown);
  const std::string magic(kSealMagic);
  if (b.head.compare(0, magic.size(), magic) != 0)
    throw CheckpointError(shown, "seal", "not a granular-solids checkpoint (no seal block at the start of the file)");
  if (b.head.size() < kSealBytes) throw CheckpointError(shown, "seal", "file is shorter than its seal block (truncated)");
  const std::string expected = seal_text(b.length, b.hash);
  if (b.head.compare(0, kSealBytes, expected) != 0) {
    std::string header(b.head.data(), ::strnlen(b.head.data(), kSealBytes));
    std::replace(header.begin(), header.end(), '\n', ' ');
    throw CheckpointError(shown, "seal", "file bytes do not match the seal (damaged or truncated: " + std::to_string(b.length) +
                          " bytes after the seal; seal says: " + header.substr(magic.size()) + ")");
  }
}

}  // namespace gs::ckpt
