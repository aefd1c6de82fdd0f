#pragma once
// Hysteresis convergence (Sec. II's limit cycle): per cycle the loop's area, its peak stress,
// its residual porosity, and the distance to the previous loop; the cycle from which the loop
// is stationary. Pure functions of the /samples series; docs/ANALYSIS.md defines each one.
#include <cstdint>
#include <optional>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

// Closed integral of sigma_yy d eps_yy around the loop [J/m^3]: the energy dissipated per
// unit volume and cycle. The loop is the cycle's loading (phase 1) then unloading (phase 2)
// samples in order, closed from the last sample back to the first; each segment is a
// trapezoid, so a polygonal loop gets its exact area. Positive when unloading runs below
// loading (clockwise in the eps-sigma plane).
double loop_area(const Samples& s);

// Largest sigma_yy of the loop [Pa].
double loop_peak_stress(const Samples& s);

// Porosity at the end of unloading (the cycle's last sample) [1].
double residual_porosity(const Samples& s);

// Distance between two successive loops [1]: RMS over the common strain grid of
// sigma_yy(later) - sigma_yy(earlier), divided by the later loop's largest |sigma_yy|.
// When both loops sample the same strains (the simulator's fixed grid) the samples are
// compared one to one, exactly as the simulator's limit-cycle test does; otherwise the
// earlier loop's branches are interpolated linearly onto the later loop's strains (loading
// onto loading, unloading onto unloading; strains outside the earlier branch's range are
// left out). NaN when the loops share no strain or the later one carries no stress.
double loop_distance(const Samples& earlier, const Samples& later);

// The limit cycle: the first cycle k >= 2 from which every loop distance d_j (j >= k) is below
// the tolerance. distance[n] belongs to cycles[n] (NaN where undefined, e.g. the first loop).
// Empty when the loops never settle below the tolerance.
std::optional<std::int64_t> limit_cycle(const std::vector<std::int64_t>& cycles, const std::vector<double>& distance,
                                        double tolerance);

// Adds the table "hysteresis/cycles" (one row per cycle >= 1), "hysteresis/loops" (every
// loop's samples, for the stress-strain figure) and the section "hysteresis". Returns the
// limit cycle, if reached.
std::optional<std::int64_t> add_hysteresis(const RunData& run, double tolerance, Report& report);

}  // namespace gs::analysis
