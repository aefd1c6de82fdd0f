#pragma once
// Section IV.A of the paper: the contact network at the peak split by branch-vector length
// (long l > 2 Rav, short l <= 2 Rav) and by normal force (strong Fn > <Fn>, weak Fn <= <Fn>);
// <Fn>_l against l / 2Rav (Fig. 3); the per-contact arrays the network pictures (Fig. 4) need;
// the force distributions P(Fn/<Fn>). Definitions: docs/ANALYSIS_SECTION4.md.
// The per-contact conventions here (classes, contact angle) are the ones orientation, fabric and
// clusters build on, so this unit includes none of them.
#include <cstddef>
#include <limits>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

// Per-contact classes of one peak; every vector has one entry per row of /peak/contacts.
struct ContactClasses {
  double mean_normal_force = 0;   // <Fn> over all grain-grain contacts (walls excluded) [N/m]
  double two_rav = 0;             // 2 Rav [m]
  std::vector<double> length;     // l = |branch| [m]
  std::vector<char> is_long;      // l > 2 Rav (Sec. IV.A)
  std::vector<char> is_strong;    // Fn > <Fn>
};
ContactClasses classify_contacts(const Peak& peak);

// The angle of the contact line from +y, positive towards +x: phi = atan2(n_x, n_y), folded
// into (-pi/2, pi/2] [rad]. A contact is an unoriented line, so n and -n are the same contact;
// the fold is the relabelling i <-> j, under which Fn and Ft (force on i along t = (-n_y, n_x))
// are both unchanged: F_j . t(-n) = (-F_i) . (-t) = F_i . t. So Ft is kept as stored.
double folded_angle(double nx, double ny);

// Counts and load (sum of Fn) of the classes. fn, is_long, is_strong: one entry per contact.
struct NetworkSplit {
  std::size_t contacts = 0, long_contacts = 0, strong_contacts = 0, strong_long_contacts = 0;
  double load = 0, load_long = 0, load_strong = 0;   // sums of Fn [N/m]
};
NetworkSplit split_network(const std::vector<double>& fn, const std::vector<char>& is_long,
                           const std::vector<char>& is_strong);

// <Fn>_l / <Fn> in `bins` equal right-closed bins (a, b] of l / 2Rav spanning [min, max] of the
// data (Fig. 3). A finite `edge` shifts the bins so that it is a bin edge (add_network uses 1,
// l = 2 Rav, so no bin mixes long and short contacts; there may then be bins + 1 bins).
// Empty bins are kept with count 0 and NaN means.
struct LengthBins {
  std::vector<double> centre;        // bin centre of l / 2Rav
  std::vector<double> mean_length;   // mean l / 2Rav of the contacts in the bin
  std::vector<double> mean_fn;       // <Fn>_l / <Fn>
  std::vector<double> error_fn;      // standard error of that mean (NaN below 2 contacts)
  std::vector<double> count;         // contacts in the bin
};
LengthBins fn_by_length(const std::vector<double>& length_over_2rav,
                        const std::vector<double>& fn_over_mean, std::size_t bins = 20,
                        double edge = std::numeric_limits<double>::quiet_NaN());

// Probability density of f = F / <Fn> on bins of width `bin_width` from 0 to the first bin edge
// at or above max(f): sum(density) * bin_width = 1 (an empty input gives an empty table).
struct ForceDistribution {
  std::vector<double> centre, density, count;
};
ForceDistribution force_distribution(const std::vector<double>& f_over_mean, double bin_width = 0.1);
// A fixed set of bin edges shared by several distributions (0, w, 2w, ... up to max_f).
ForceDistribution force_distribution(const std::vector<double>& f_over_mean, double bin_width,
                                     double max_f);

struct NetworkOptions {
  std::size_t length_bins = 20;      // bins of l / 2Rav for Fig. 3
  double force_bin_width = 0.1;      // bin width of P(Fn/<Fn>) in units of <Fn>
};

// Section "network": fractions of contacts and load (long/short, strong/weak, cross classes),
// the per-contact linear fit Fn/<Fn> = c0 + c1 l/2Rav and its zero crossing; tables
// "network/fn_by_length", "network/contacts", "network/grains", "network/box",
// "forces/distribution" (all, long, short, strong-network tail exponent in section "forces").
void add_network(const Peak& peak, Report& report, const NetworkOptions& options = {});

}  // namespace gs::analysis
