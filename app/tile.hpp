#pragma once
// Larger packings from a checkpoint's: K copies of its periodic strip side by side along x
// (`granular-sim tile CHECKPOINT K OUT.h5`). This is how the performance benchmarks build
// 1e4..1e6-grain packings with the same structure as the paper's 1000-grain one.
#include <cstdint>
#include <string>

#include "checkpoints/checkpoint.hpp"

namespace gs {

// The state of checkpoint `c` (read from `file`, for messages) replicated k times along x:
//   - the periodic width becomes k W and copy q's grains sit at x + q W;
//   - rows: copy-major; within a copy the rows of the source in ascending x (so that rows near
//     in memory are near in space: the step loop's tiles are then vertical strips); the row
//     order is stable and documented in docs/CHECKPOINT.md;
//   - ids: copy q's grain with source id n gets id q (max id + 1) + n;
//   - every contact is copied with its history (spring, forces, normal), including contacts
//     across the periodic seam, which join copy q to its neighbour q +- 1 (mod k);
//   - velocities, spins, forces, wall springs and the protocol state are copied as they are;
//     the configuration in /config gets packing.grains = k N and packing.width = k W;
//   - /samples starts empty (the record of the source run is not the tiled run's).
// Throws ckpt::CheckpointError for a checkpoint that does not restore, std::invalid_argument
// for k < 1.
ckpt::Checkpoint tile_checkpoint(const ckpt::Checkpoint& c, std::int64_t k, const std::string& file);

}  // namespace gs
