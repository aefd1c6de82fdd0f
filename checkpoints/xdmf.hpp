#pragma once
// XDMF 2 sidecar beside a checkpoint so that ParaView opens it directly: grains as points
// (radius, velocity, force, ...) and contacts as line segments (normal/tangential force).
#include <filesystem>
#include <string>

#include "checkpoints/checkpoint.hpp"

namespace gs::ckpt {

// The XMF text of a sidecar at `xmf` describing the checkpoint `c` stored at `h5`, which it
// references relative to xmf's directory (so the pair can be moved together). Describes the
// groups "state/grains" and, when present, "peak/grains" with "peak/contacts" as two grids.
// Only the text: write_xdmf (checkpoints/persist.hpp) puts it on disk, atomically and durably
// like the checkpoint it describes.
std::string xdmf_text(const Checkpoint& c, const std::filesystem::path& h5, const std::filesystem::path& xmf);

}  // namespace gs::ckpt
