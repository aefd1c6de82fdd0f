#pragma once
// XDMF 2 sidecar beside a checkpoint so that ParaView opens it directly: grains as points
// (radius, velocity, force, ...) and contacts as line segments (normal/tangential force).
#include <filesystem>
#include <string>

#include "checkpoints/checkpoint.hpp"

namespace gs::ckpt {

// Writes XMF next to the HDF5 file `h5` (referenced by its file name, so the pair can be moved
// together). Describes the groups "state/grains" and, when present, "peak/grains" with
// "peak/contacts" as two grids. Atomic and durable like the checkpoint (write_text_durably,
// checkpoints/persist.hpp); throws std::runtime_error naming XMF.
void write_xdmf(const Checkpoint& c, const std::filesystem::path& h5, const std::filesystem::path& xmf);

}  // namespace gs::ckpt
