#pragma once
// Durable writes of the run directory: a text file replaced atomically and durably (run.toml,
// the LAMMPS export, the XDMF sidecars whose text checkpoints/xdmf.hpp renders), and one
// checkpoint boundary's disk work as one call (the atomic write, the read-back that proves
// what is on disk verifies, the XDMF sidecar).
// write_verified owns its copy of the checkpoint and touches nothing else, so the runner runs
// it on a second thread while the simulation goes on (app/runner.cpp, docs/CHECKPOINT.md
// "Writing in the background").
#include <cstdint>
#include <filesystem>
#include <string>

#include "checkpoints/checkpoint.hpp"

namespace gs::ckpt {

// FILE.tmp written, fsynced and renamed over FILE, then the directory fsynced: a crash leaves
// the old FILE or the new one. Throws std::runtime_error naming FILE and the system's reason.
// A failure before the rename removes the half-written FILE.tmp and leaves an existing FILE
// untouched; a failure to sync the directory comes after FILE was replaced (the new content is
// in place, its durability across a power cut unproven).
void write_text_durably(const std::filesystem::path& file, const std::string& text);

// The XDMF sidecar of the checkpoint `c` stored at `h5` (xdmf_text, checkpoints/xdmf.hpp)
// written to `xmf` by write_text_durably; throws std::runtime_error naming XMF.
void write_xdmf(const Checkpoint& c, const std::filesystem::path& h5, const std::filesystem::path& xmf);

struct WriteReceipt {
  std::string digest;          // state_digest of the file as read back
  std::int64_t bytes = 0;      // its size on disk
  double write_seconds = 0;    // write_atomic (HDF5, seal, fsync of file and directory)
  double seconds = 0;          // the whole call, read-back and sidecar included
};

// write_atomic(c, h5), then read(h5) and write_xdmf beside it (same stem, .xmf). Throws
// CheckpointError (or std::exception from the file system) naming the file; on failure an
// existing file at h5 is untouched unless the read-back failed after the rename.
WriteReceipt write_verified(Checkpoint c, const std::filesystem::path& h5);

}  // namespace gs::ckpt
