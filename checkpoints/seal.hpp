#pragma once
// The seal (checkpoints/seal.cpp, docs/CHECKPOINT.md "The seal"): the first kSealBytes of a
// checkpoint, an HDF5 user block, hold the length and XXH3-128 of the bytes after it. Part of
// the checkpoint layer; checkpoint.cpp writes the seal of every file it writes and checks it
// before HDF5 parses anything.
#include <cstddef>
#include <filesystem>
#include <string>

namespace gs::ckpt {

inline constexpr std::size_t kSealBytes = 512;  // HDF5 user blocks are 0 or a power of two >= 512

// Seals `file` in place (its first kSealBytes are overwritten). Throws CheckpointError
// naming `shown` (the name the user knows: the final path, not PATH.tmp).
void write_seal(const std::filesystem::path& file, const std::string& shown);

// Throws CheckpointError naming `shown` and the "seal" unless the file's first kSealBytes
// are the seal of the bytes after them.
void check_seal(const std::filesystem::path& file, const std::string& shown);

}  // namespace gs::ckpt
