#pragma once
// Mapping between the engine's state and the checkpoint contract (docs/CHECKPOINT.md).
// /state holds exactly what the step needs to continue bit for bit; everything else
// (neighbour list, per-contact forces) is rebuilt on restore.
#include <string>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/run_directory.hpp"
#include "sim/config.hpp"
#include "sim/protocol.hpp"
#include "sim/system.hpp"

namespace gs {

struct RunInfo {
  std::string config_toml;  // resolved configuration (run.toml)
  std::string run_id;       // digest of config_toml: tells checkpoints of different runs apart
};

ckpt::Checkpoint make_checkpoint(const System& s, const ProtocolState& p, const CycleRecord& rec,
                                 const RunInfo& info);

struct Restored {
  System system;
  ProtocolState protocol;
};
// Throws ckpt::CheckpointError naming the dataset when something required is missing or
// inconsistent (lengths, indices).
Restored restore(const ckpt::Checkpoint& c, const Config& cfg, const std::string& file);
// The same from a checkpoint given up by the caller: its columns move into the system
// instead of being copied (one copy of a large state in memory, not two).
Restored restore(ckpt::Checkpoint&& c, const Config& cfg, const std::string& file);

// Grains and walls of a checkpoint's /state as a starting packing (packing.file = *.h5):
// /state/grains/id, x, y and radius of one length (else ckpt::CheckpointError naming the
// dataset) and /state/walls' width, y_bottom and y_top, each grain's row recorded for the
// messages. Only parsed: the three-argument form also checks it against the configuration
// (check_packing, app/packing_input.hpp), as read_packing_file (app/packing_file.hpp) does.
struct Packing;
Packing packing_from_checkpoint(const ckpt::Checkpoint& c, const std::string& file);
Packing packing_from_checkpoint(const ckpt::Checkpoint& c, const std::string& file, const Config& cfg);

// The run_id of a resolved configuration, defined with the run directory's other names.
using ckpt::run_id_of;

}  // namespace gs
