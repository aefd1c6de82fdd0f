#pragma once
// Synthetic inputs with known answers for the analyzer's tests: stress-strain loops on the
// simulator's grid, peak configurations, and whole run directories written through the
// checkpoint contract (ckpt::write_atomic), so no test needs the engine.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "analyzer/run_data.hpp"
#include "checkpoints/checkpoint.hpp"

namespace gs::test {

inline std::filesystem::path analysis_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-analysis-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// One loop as the simulator samples it: S + 1 loading samples from eps = 0 to eps_max
// (phase 1), then S + 1 unloading samples from eps_max back to 0 (phase 2; the first repeats
// the peak strain). The stresses are functions of the strain, one per branch.
struct LoopShape {
  std::function<double(double)> load_yy, load_xx, unload_yy, unload_xx;
};

inline analysis::Samples loop_samples(const LoopShape& f, std::size_t S = 20, double eps_max = 0.1) {
  analysis::Samples s;
  std::int64_t step = 0;
  const auto push = [&](double eps, std::int64_t phase, double yy, double xx) {
    s.step.push_back(step++);
    s.phase.push_back(phase);
    s.time.push_back(1e-3 * static_cast<double>(step));
    s.eps_yy.push_back(eps);
    s.sigma_xx.push_back(xx);
    s.sigma_yy.push_back(yy);
    s.sigma_xy.push_back(0.0);
    s.wall_force_bottom.push_back(yy);
    s.wall_force_top.push_back(yy);
    s.porosity.push_back(0.15 - 0.5 * eps + (phase == 2 ? 0.01 : 0.0));
    s.coordination.push_back(4.0);
    s.kinetic_energy.push_back(0.0);
  };
  for (std::size_t k = 0; k <= S; ++k) {
    const double e = eps_max * static_cast<double>(k) / static_cast<double>(S);
    push(e, 1, f.load_yy(e), f.load_xx(e));
  }
  for (std::size_t k = 0; k <= S; ++k) {
    const double e = eps_max * static_cast<double>(S - k) / static_cast<double>(S);
    push(e, 2, f.unload_yy(e), f.unload_xx(e));
  }
  return s;
}

// Straight branches: sigma = offset + slope eps.
inline LoopShape straight_loop(double load_yy_slope, double load_xx_slope, double unload_yy_slope,
                               double unload_xx_slope, double offset = 0.0) {
  return LoopShape{[=](double e) { return offset + load_yy_slope * e; }, [=](double e) { return load_xx_slope * e; },
                   [=](double e) { return unload_yy_slope * e; }, [=](double e) { return unload_xx_slope * e; }};
}

// A small peak: three grains in a row along x touching pairwise with known overlaps, the
// middle one on the bottom wall.
inline analysis::Peak small_peak(std::int64_t cycle) {
  analysis::Peak p;
  p.cycle = cycle;
  p.mean_radius = 0.01;
  p.width = 0.1;
  p.y_bottom = 0.0;
  p.y_top = 0.05;
  p.id = {0, 1, 2};
  p.x = {0.02, 0.0399, 0.0598};
  p.y = {0.0101, 0.0099, 0.0101};
  p.radius = {0.01, 0.01, 0.01};
  p.ci = {1, 2};
  p.cj = {0, 1};
  p.normal_force = {1e6, 2e6};
  p.tangential_force = {0.0, 1e5};
  p.overlap = {1e-4, 1e-4};
  p.branch_x = {0.0199, 0.0199};
  p.branch_y = {-0.0002, 0.0002};
  p.normal_x = {1.0, 1.0};
  p.normal_y = {0.0, 0.0};
  p.wall_grain = {1};
  p.wall_side = {0};
  p.wall_normal_force = {5e5};
  p.wall_tangential_force = {0.0};
  p.wall_overlap = {1e-4};
  return p;
}

inline std::string synthetic_config(double loop_tolerance = 1e-3) {
  return "[packing]\ngrains = 3\npolydispersity = 0.5\nmean_radius = 0.01\ndensity = 2650.0\n"
         "[contact]\nfriction = 0.3\nnormal_stiffness = 1.913e11\ntangential_stiffness = 1.8332e11\n"
         "[loading]\nmax_strain = 0.1\nloop_tolerance = " +
         std::to_string(loop_tolerance) + "\nmin_cycles = 2\n";
}

inline ckpt::Group samples_group(const analysis::Samples& s) {
  ckpt::Group g;
  g.columns = {{"step", s.step},
               {"phase", s.phase},
               {"time", s.time},
               {"eps_yy", s.eps_yy},
               {"sigma_xx", s.sigma_xx},
               {"sigma_yy", s.sigma_yy},
               {"sigma_xy", s.sigma_xy},
               {"wall_force_bottom", s.wall_force_bottom},
               {"wall_force_top", s.wall_force_top},
               {"porosity", s.porosity},
               {"coordination", s.coordination},
               {"kinetic_energy", s.kinetic_energy}};
  return g;
}

inline void put_peak(ckpt::Checkpoint& c, const analysis::Peak& p) {
  ckpt::Group top;
  top.attributes = {{"cycle", p.cycle},       {"step", p.step},         {"time", p.time},
                    {"eps_yy", p.eps_yy},     {"sigma_xx", p.sigma_xx}, {"sigma_yy", p.sigma_yy},
                    {"sigma_xy", p.sigma_xy}, {"mean_radius", p.mean_radius}, {"width", p.width},
                    {"y_bottom", p.y_bottom}, {"y_top", p.y_top}};
  c.groups["peak"] = top;
  c.groups["peak/grains"].columns = {{"id", p.id}, {"x", p.x}, {"y", p.y}, {"radius", p.radius}};
  c.groups["peak/contacts"].columns = {{"i", p.ci},
                                       {"j", p.cj},
                                       {"normal_force", p.normal_force},
                                       {"tangential_force", p.tangential_force},
                                       {"overlap", p.overlap},
                                       {"branch_x", p.branch_x},
                                       {"branch_y", p.branch_y},
                                       {"normal_x", p.normal_x},
                                       {"normal_y", p.normal_y}};
  c.groups["peak/wall_contacts"].columns = {{"grain", p.wall_grain},
                                            {"wall", p.wall_side},
                                            {"normal_force", p.wall_normal_force},
                                            {"tangential_force", p.wall_tangential_force},
                                            {"overlap", p.wall_overlap}};
}

// A checkpoint as the simulator writes it, minus /state (the analyzer never reads it).
// Cycle 0 holds a compaction series and no /peak; cycle k >= 1 a loop whose loading slope
// grows with k and the small peak.
inline ckpt::Checkpoint synthetic_checkpoint(std::int64_t cycle, const std::string& run_id = "0123456789abcdef",
                                             const std::string& config = synthetic_config()) {
  ckpt::Checkpoint c;
  c.root = {{"producer", std::string("analysis test")}, {"run_id", run_id}, {"cycle", cycle},
            {"step", static_cast<std::int64_t>(1000 * cycle)}, {"time", 0.1 * static_cast<double>(cycle)},
            {"config", config}};
  analysis::Samples s;
  if (cycle == 0) {
    s = loop_samples(straight_loop(1e9, 5e8, 1e9, 5e8), 4);
    std::fill(s.phase.begin(), s.phase.end(), 0);
  } else {
    const double k = 1.0 + 1.0 / static_cast<double>(cycle);  // loops converge as 1/cycle
    s = loop_samples(straight_loop(2e11 * k, 8e10, 1.5e11, 6e10, 1e9));
  }
  c.groups["samples"] = samples_group(s);
  if (cycle >= 1) put_peak(c, small_peak(cycle));
  return c;
}

inline std::filesystem::path checkpoint_path(const std::filesystem::path& run, std::int64_t cycle) {
  char name[32];
  std::snprintf(name, sizeof name, "cycle-%04lld.h5", static_cast<long long>(cycle));
  return run / "checkpoints" / name;
}

// RUN/checkpoints/cycle-0000.h5 .. cycle-<last>.h5
inline void write_synthetic_run(const std::filesystem::path& run, std::int64_t last) {
  std::filesystem::create_directories(run / "checkpoints");
  for (std::int64_t k = 0; k <= last; ++k) ckpt::write_atomic(synthetic_checkpoint(k), checkpoint_path(run, k));
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace gs::test
