#pragma once
// The engine's state at a frame sample as a checkpoints/frames.hpp Frame (the runner writes
// it; the engine opens no file). Reads the system only: writing frames changes no bit of a run.
#include <cstdint>

#include "checkpoints/frames.hpp"
#include "sim/protocol.hpp"
#include "sim/system.hpp"

namespace gs {

// Frame `index` of the cycle, from `s` as it is at the sample `m` just taken.
ckpt::Frame capture_frame(const System& s, const Sample& m, Phase phase, std::int64_t index);

}  // namespace gs
