#pragma once
// What the analyzer reads from a run directory, as plain data. Loaded only through the
// checkpoint contract (checkpoints/); the analyzer never includes the engine (sim/), so any
// stored run can be analysed by any later analyzer. Schema: docs/CHECKPOINT.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gs::analysis {

// One cycle's stress-strain series (/samples). phase: 0 compaction/relaxation, 1 loading,
// 2 unloading. Stresses in Pa, compression positive; strain compression positive.
struct Samples {
  std::vector<std::int64_t> step, phase;
  std::vector<double> time, eps_yy, sigma_xx, sigma_yy, sigma_xy;
  std::vector<double> wall_force_bottom, wall_force_top, porosity, coordination, kinetic_energy;
  std::size_t size() const { return eps_yy.size(); }
};

// The configuration at maximum compression of a cycle (/peak).
struct Peak {
  std::int64_t cycle = 0, step = 0;
  double time = 0, eps_yy = 0, sigma_xx = 0, sigma_yy = 0, sigma_xy = 0;
  double mean_radius = 0;                   // Rav [m]
  double width = 0, y_bottom = 0, y_top = 0; // the box [m]
  // /peak/grains
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius;
  // /peak/contacts: i, j row indices into the grains; branch = x_i - x_j (minimum image),
  // normal = branch / |branch| (from j to i); forces on i along n and t = (-n_y, n_x).
  std::vector<std::int64_t> ci, cj;
  std::vector<double> normal_force, tangential_force, overlap, branch_x, branch_y, normal_x, normal_y;
  // /peak/wall_contacts: grain row, wall (0 bottom, 1 top)
  std::vector<std::int64_t> wall_grain, wall_side;
  std::vector<double> wall_normal_force, wall_tangential_force, wall_overlap;
  std::size_t grains() const { return x.size(); }
  std::size_t contacts() const { return ci.size(); }
};

struct Cycle {
  std::int64_t cycle = 0;          // 0 = compaction (no peak)
  std::filesystem::path file;      // the checkpoint it came from
  Samples samples;
  std::optional<Peak> peak;
};

// The few run parameters the analysis needs, read from the resolved configuration text
// stored in every checkpoint (root attribute "config").
struct RunParameters {
  std::int64_t grains = 0;
  double polydispersity = 0, mean_radius = 0, density = 0, friction = 0, max_strain = 0;
  double normal_stiffness = 0, tangential_stiffness = 0;
  double loop_tolerance = 0;       // loading.loop_tolerance
  std::int64_t min_cycles = 0;     // loading.min_cycles
  // loading.stationarity: how the run recognised its limit cycle ("statistical" or
  // "loop_distance"; runs that predate the key used the loop distance).
  std::string stationarity = "loop_distance";
};

struct RunData {
  std::filesystem::path dir;
  std::string run_id, config_toml;
  RunParameters parameters;
  std::vector<Cycle> cycles;       // ascending by cycle number, contiguous from 0 or 1
  // Why the run ended, from its last checkpoint (/state/protocol finish_reason):
  // "limit_cycle" (stationary by its own criterion at its last cycle), "max_cycles", or empty
  // for a run that has not finished.
  std::string finish_reason;
};

// Reads RUN/checkpoints/cycle-*.h5 (every one, verified). Throws ckpt::CheckpointError naming
// the file and dataset on a damaged, foreign (run_id differs) or unreadable checkpoint, and
// std::invalid_argument when RUN is not a run directory.
RunData load_run(const std::filesystem::path& run_dir);

}  // namespace gs::analysis
