#pragma once
// The sweep's manifest DIR/sweep.json (docs/SWEEP.md "The manifest"): the design it holds and
// the results table's layout, so that a rerun recognises its directory and granular-analyze can
// write rows for its runs.
#include <filesystem>
#include <string>

#include "sweep/design.hpp"

namespace gs::sweep {

// The manifest's text for the sweep directory DIR: the design (file, text, axes, seeds, design
// digest), the results table's layout (results_layout: axes with key and unit, cycles,
// branch_samples) and every point (index, name, directory, seed, run_id, config_digest,
// values). A point's run_id is that of the run.toml in its run directory when that holds the
// point's configuration, else that of the run.toml this binary writes for it.
std::string manifest_json(const Design& d, const std::filesystem::path& dir);

// Writes DIR/sweep.json, or checks that an existing one records the same design: its
// design_digest is this design's, or this design's in the text form (design_digest over the
// points' run.toml texts: as this binary writes them, or as found in their run directories).
// Another design in the same DIR throws SweepError. A manifest of the same design in the text
// form, or without results_layout or the points' config_digest, is written again.
void write_or_check_manifest(const Design& d, const std::filesystem::path& dir);

}  // namespace gs::sweep
