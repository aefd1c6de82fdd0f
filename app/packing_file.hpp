#pragma once
// The packing a run starts from when packing.file is set, read by the file's format: the one
// place that knows all three readers (app/packing_input.hpp for CSV, app/lammps.hpp, and
// app/snapshot.hpp for checkpoints), each of which checks what it read by check_packing.
#include "sim/config.hpp"
#include "sim/generate.hpp"

namespace gs {

// The packing that packing.file names, read by its extension (a checkpoint *.h5: its /state;
// a LAMMPS data file *.data or *.lmp; else a CSV of x, y, r) and checked: what a run starts
// from and what `granular-sim check CONFIG` checks. A missing file is a PackingError naming
// packing.file; a file that is not a checkpoint, a ckpt::CheckpointError.
Packing read_packing_file(const Config& c);

}  // namespace gs
