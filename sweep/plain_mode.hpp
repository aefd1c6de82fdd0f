#pragma once
// The plain mode (and the Slurm task's): the points one after the other in this process, with
// the progress lines of sweep/progress.hpp.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "sweep/execute.hpp"

namespace gs::sweep {

// Runs the points `which` in turn (run_point). Returns 0, or the worst code of a point (2
// before 1).
int run_in_turn(const Design& d, const std::filesystem::path& dir, const ExecOptions& opt,
                const std::vector<std::int64_t>& which);

}  // namespace gs::sweep
