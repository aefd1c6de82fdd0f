#pragma once
// Section IV.B of the paper: <Fn>_phi/<Fn> and <Ft>_phi/<Fn> against the contact angle phi from
// the loading axis y, for long and short contacts (Figs. 7 and 8), and the fits of Eqs. (2)
// and (3). Fold convention and bins: docs/ANALYSIS_SECTION4.md; the angle itself is
// folded_angle (analyzer/network.hpp).
#include <cstddef>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

// Bins of phi over (-90 deg, 90 deg]: `bins` equal bins (default 18, 10 deg wide); phi = 90 deg
// is the same line as -90 deg and goes to the first bin. Empty bins: count 0, NaN means.
struct OrientationHistogram {
  std::vector<double> centre_deg;   // bin centre [deg]
  std::vector<double> fn;           // <Fn>_phi / <Fn>
  std::vector<double> ft;           // <Ft>_phi / <Fn> (signed)
  std::vector<double> fn_error, ft_error;   // standard errors of those bin means
  std::vector<double> count;        // contacts in the bin
};
// phi [rad], fn_over_mean, ft_over_mean: one entry per contact (already selected).
OrientationHistogram orientation_histogram(const std::vector<double>& phi,
                                           const std::vector<double>& fn_over_mean,
                                           const std::vector<double>& ft_over_mean,
                                           std::size_t bins = 18);

struct OrientationOptions {
  std::size_t bins = 18;        // bins over 180 deg
  std::size_t fit_grid = 361;   // points of the fitted curves over (-90, 90] deg
};

// Section "orientation": Eq. (2)/(3) parameters with standard errors for "all", "long", "short"
// (free p and fixed p = 2); tables "orientation/{all,long,short}" (histograms) and
// "orientation/{all,long,short}_fit" (fitted curves on a fine grid).
void add_orientation(const Peak& peak, Report& report, const OrientationOptions& options = {});

}  // namespace gs::analysis
