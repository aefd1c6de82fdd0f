#include "analyzer/results_schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace gs::analysis {
namespace {

const ScalarColumn kScalars[] = {
    {"run", "analysed_cycle", "1", false, "the cycle whose peak and loading branch are analysed (modulus fit, packing, Sec. IV)"},
    {"run", "first_cycle", "1", false, "first checkpoint's cycle"},
    {"run", "friction", "1", false, "micro friction mu during cycling"},
    {"run", "grains", "1", false, "grains N"},
    {"run", "last_cycle", "1", false, "last checkpoint's cycle"},
    {"run", "loop_tolerance", "1", false, "the run's own limit-cycle tolerance (loading.loop_tolerance)"},
    {"run", "max_strain", "1", false, "eps_yy at the peak of each cycle"},
    {"run", "mean_radius", "m", false, "mean grain radius Rav"},
    {"run", "normal_stiffness", "Pa", false, "k_n (N/m per m of thickness)"},
    {"run", "polydispersity", "1", false, "polydispersity delta: radii uniform in Rav [1-delta, 1+delta]"},
    {"run", "tangential_stiffness", "Pa", false, "k_s (N/m per m of thickness)"},
    {"hysteresis", "cycles", "1", false, "loading cycles in the run"},
    {"hysteresis", "last_loop_area", "J/m^3", false, "energy dissipated per unit volume in the last cycle (closed integral of sigma_yy d eps_yy)"},
    {"hysteresis", "last_loop_distance", "1", false, "RMS sigma_yy difference of the last two loops / peak |sigma_yy| of the last"},
    {"hysteresis", "last_residual_porosity", "1", false, "porosity at the end of the last unloading"},
    {"hysteresis", "last_sigma_yy_peak", "Pa", false, "largest sigma_yy of the last loop"},
    {"hysteresis", "limit_cycle", "1", false, "first cycle from which every loop distance is below the tolerance (NaN: not reached)"},
    {"hysteresis", "stationary", "1", false, "1 when the run ended on a stationary loop by its own criterion (loading.stationarity), else 0"},
    {"hysteresis", "stationary_cycle", "1", false, "the cycle at which the run's criterion found the loop stationary (NaN: not reached)"},
    {"hysteresis", "tolerance", "1", false, "limit-cycle tolerance on the loop distance"},
    {"modulus", "K0", "Pa^(1-alpha)", true, "prefactor of K = K0 sigma_yy^alpha (sigma_yy in Pa)"},
    {"modulus", "K_2d_peak", "Pa", true, "true 2D bulk modulus at the peak: tangent of (sigma_xx + sigma_yy)/2 over the same window"},
    {"modulus", "K_2d_peak_unloading", "Pa", true, "true 2D bulk modulus at the start of unloading (tangent)"},
    {"modulus", "K_fit_at_peak", "Pa", true, "the fitted power law at the top of the fit window"},
    {"modulus", "K_peak", "Pa", true, "Eq. (1) K at the peak: tangent slope of (sigma_yy + 2 sigma_xx)/3 over the last strain window of loading"},
    {"modulus", "K_peak_unloading", "Pa", true, "Eq. (1) K at the peak from the first strain window of unloading (tangent)"},
    {"modulus", "alpha", "1", true, "exponent of K = K0 sigma_yy^alpha (Eq. 1 K, loading branch, fit window)"},
    {"modulus", "alpha_2d", "1", true, "exponent of the same fit to the true 2D bulk modulus K_2d"},
    {"modulus", "cycle", "1", false, "the cycle whose loading branch is fitted and whose peak K is given"},
    {"modulus", "fit_points", "1", false, "points of the loading branch in the fit window"},
    {"modulus", "fit_r_squared", "1", false, "coefficient of determination of the log-log fit"},
    {"modulus", "fit_sigma_max", "Pa", false, "fit window: highest sigma_yy"},
    {"modulus", "fit_sigma_min", "Pa", false, "fit window: lowest sigma_yy"},
    {"modulus", "fit_window_high", "1", false, "fit window: highest sigma_yy / peak sigma_yy"},
    {"modulus", "fit_window_low", "1", false, "fit window: lowest sigma_yy / peak sigma_yy"},
    {"modulus", "peak_strain_window", "1", false, "strain window of the peak tangent, as a fraction of the maximum strain"},
    {"modulus", "peak_tangent_points", "1", false, "samples in the peak tangent's window"},
    {"modulus", "sigma_yy_peak", "Pa", false, "largest sigma_yy of the chosen cycle's loading branch"},
    {"packing", "Rav", "m", false, "mean grain radius of the run (packing.mean_radius)"},
    {"packing", "Z", "1", false, "mean coordination 2 C / N, rattlers included, walls excluded"},
    {"packing", "Z_without_rattlers", "1", false, "mean coordination of the load-bearing grains (rattlers removed iteratively: < 2 contacts incl. walls)"},
    {"packing", "contacts", "1", false, "grain-grain contacts bearing force (fn > 0)"},
    {"packing", "cycle", "1", false, "the cycle whose peak is analysed"},
    {"packing", "grains", "1", false, "grains N"},
    {"packing", "porosity", "1", false, "void fraction at the peak, overlap lenses removed, box W (y_top - y_bottom), recomputed from /peak"},
    {"packing", "porosity_sample", "1", false, "the simulator's porosity sample at the peak (/samples)"},
    {"packing", "rattler_fraction", "1", false, "rattlers / N"},
    {"packing", "rattlers", "1", false, "grains with < 2 force-bearing contacts, iterated"},
    {"packing", "wall_contacts", "1", false, "grain-wall contacts"},
    {"packing", "xi_av", "m", false, "mean interpenetration over grain-grain contacts"},
    {"packing", "xi_av_over_Rav", "1", false, "mean interpenetration / Rav"},
    {"packing", "xi_max_over_Rav", "1", false, "largest interpenetration / Rav"},
    {"network", "contacts", "1", false, "grain-grain contacts at the peak (walls excluded)"},
    {"network", "fn_length_intercept", "1", true, "intercept c0 of that fit"},
    {"network", "fn_length_slope", "1", true, "slope c1 of the per-contact fit Fn/<Fn> = c0 + c1 l/2Rav"},
    {"network", "fn_zero_length", "1", true, "l/2Rav where that line reaches Fn = 0 (1 in the affine regime, Fig. 3)"},
    {"network", "long_among_strong", "1", false, "fraction of strong contacts that are long"},
    {"network", "long_fraction", "1", false, "fraction of contacts that are long (l > 2 Rav, Sec. IV.A)"},
    {"network", "long_load_fraction", "1", false, "fraction of the load sum(Fn) carried by long contacts"},
    {"network", "mean_fn_long", "1", false, "<Fn> of long contacts / <Fn>"},
    {"network", "mean_fn_short", "1", false, "<Fn> of short contacts / <Fn>"},
    {"network", "mean_normal_force", "N/m", false, "<Fn> over the grain-grain contacts at the peak"},
    {"network", "short_fraction", "1", false, "fraction of contacts that are short (l <= 2 Rav)"},
    {"network", "short_load_fraction", "1", false, "fraction of the load sum(Fn) carried by short contacts"},
    {"network", "strong_among_long", "1", false, "fraction of long contacts that are strong"},
    {"network", "strong_among_short", "1", false, "fraction of short contacts that are strong"},
    {"network", "strong_fraction", "1", false, "fraction of contacts that are strong (Fn > <Fn>)"},
    {"network", "strong_load_fraction", "1", false, "fraction of the load sum(Fn) carried by strong contacts"},
    {"network", "two_rav", "m", false, "2 Rav, the long/short threshold of the branch vector length"},
    {"network", "weak_load_fraction", "1", false, "fraction of the load sum(Fn) carried by weak contacts (Fn <= <Fn>)"},
    {"forces", "max_fn_over_mean", "1", false, "largest Fn/<Fn>"},
    {"forces", "mean_abs_ft_over_fn", "1", false, "<|Ft|>/<Fn>"},
    {"forces", "tail_beta", "1", true, "beta of the strong-force tail P(Fn/<Fn>) ~ exp(-beta Fn/<Fn>), fit over Fn > <Fn> (bins with >= 5 contacts)"},
    {"forces", "tail_bins", "1", false, "bins in that tail fit"},
    {"orientation", "all_a_n", "1", true, "Eq. (2) a_n, normal-force anisotropy, free p (all contacts)"},
    {"orientation", "all_a_n_p2", "1", true, "Eq. (2) a_n with p_n = 2 held (all contacts)"},
    {"orientation", "all_a_t", "1", true, "Eq. (3) a_t, tangential-force anisotropy, free p (all contacts)"},
    {"orientation", "all_a_t_p2", "1", true, "Eq. (3) a_t with p_t = 2 held (Rothenburg-Bathurst) (all contacts)"},
    {"orientation", "all_bins_fitted", "1", false, "non-empty bins used by the fits (all contacts)"},
    {"orientation", "all_contacts", "1", false, "contacts in the histogram (all contacts)"},
    {"orientation", "all_fit_n_converged", "1", false, "Eq. (2) fit converged (1) or not (0), free p (all contacts)"},
    {"orientation", "all_fit_n_rss", "1", false, "Eq. (2) residual sum of squares, free p (all contacts)"},
    {"orientation", "all_fit_t_converged", "1", false, "Eq. (3) fit converged (1) or not (0), free p (all contacts)"},
    {"orientation", "all_fit_t_rss", "1", false, "Eq. (3) residual sum of squares, free p (all contacts)"},
    {"orientation", "all_m_n", "1", true, "Eq. (2) m_n, free p (all contacts)"},
    {"orientation", "all_m_n_p2", "1", true, "Eq. (2) m_n with p_n = 2 held (Rothenburg-Bathurst) (all contacts)"},
    {"orientation", "all_p_n", "1", true, "Eq. (2) p_n, free p (all contacts)"},
    {"orientation", "all_p_t", "1", true, "Eq. (3) p_t, free p (all contacts)"},
    {"orientation", "all_phi_n", "deg", true, "Eq. (2) phi_n from the y axis, free p (all contacts)"},
    {"orientation", "all_phi_n_p2", "deg", true, "Eq. (2) phi_n with p_n = 2 held (all contacts)"},
    {"orientation", "all_phi_t", "deg", true, "Eq. (3) phi_t from the y axis, free p (all contacts)"},
    {"orientation", "all_phi_t_p2", "deg", true, "Eq. (3) phi_t with p_t = 2 held (all contacts)"},
    {"orientation", "bins", "1", false, "bins of phi over 180 deg (phi from the y axis, folded into (-90, 90] deg)"},
    {"orientation", "long_a_n", "1", true, "Eq. (2) a_n, normal-force anisotropy, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_a_n_p2", "1", true, "Eq. (2) a_n with p_n = 2 held (long contacts, l > 2 Rav)"},
    {"orientation", "long_a_t", "1", true, "Eq. (3) a_t, tangential-force anisotropy, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_a_t_p2", "1", true, "Eq. (3) a_t with p_t = 2 held (Rothenburg-Bathurst) (long contacts, l > 2 Rav)"},
    {"orientation", "long_bins_fitted", "1", false, "non-empty bins used by the fits (long contacts, l > 2 Rav)"},
    {"orientation", "long_contacts", "1", false, "contacts in the histogram (long contacts, l > 2 Rav)"},
    {"orientation", "long_fit_n_converged", "1", false, "Eq. (2) fit converged (1) or not (0), free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_fit_n_rss", "1", false, "Eq. (2) residual sum of squares, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_fit_t_converged", "1", false, "Eq. (3) fit converged (1) or not (0), free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_fit_t_rss", "1", false, "Eq. (3) residual sum of squares, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_m_n", "1", true, "Eq. (2) m_n, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_m_n_p2", "1", true, "Eq. (2) m_n with p_n = 2 held (Rothenburg-Bathurst) (long contacts, l > 2 Rav)"},
    {"orientation", "long_p_n", "1", true, "Eq. (2) p_n, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_p_t", "1", true, "Eq. (3) p_t, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_phi_n", "deg", true, "Eq. (2) phi_n from the y axis, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_phi_n_p2", "deg", true, "Eq. (2) phi_n with p_n = 2 held (long contacts, l > 2 Rav)"},
    {"orientation", "long_phi_t", "deg", true, "Eq. (3) phi_t from the y axis, free p (long contacts, l > 2 Rav)"},
    {"orientation", "long_phi_t_p2", "deg", true, "Eq. (3) phi_t with p_t = 2 held (long contacts, l > 2 Rav)"},
    {"orientation", "short_a_n", "1", true, "Eq. (2) a_n, normal-force anisotropy, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_a_n_p2", "1", true, "Eq. (2) a_n with p_n = 2 held (short contacts, l <= 2 Rav)"},
    {"orientation", "short_a_t", "1", true, "Eq. (3) a_t, tangential-force anisotropy, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_a_t_p2", "1", true, "Eq. (3) a_t with p_t = 2 held (Rothenburg-Bathurst) (short contacts, l <= 2 Rav)"},
    {"orientation", "short_bins_fitted", "1", false, "non-empty bins used by the fits (short contacts, l <= 2 Rav)"},
    {"orientation", "short_contacts", "1", false, "contacts in the histogram (short contacts, l <= 2 Rav)"},
    {"orientation", "short_fit_n_converged", "1", false, "Eq. (2) fit converged (1) or not (0), free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_fit_n_rss", "1", false, "Eq. (2) residual sum of squares, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_fit_t_converged", "1", false, "Eq. (3) fit converged (1) or not (0), free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_fit_t_rss", "1", false, "Eq. (3) residual sum of squares, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_m_n", "1", true, "Eq. (2) m_n, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_m_n_p2", "1", true, "Eq. (2) m_n with p_n = 2 held (Rothenburg-Bathurst) (short contacts, l <= 2 Rav)"},
    {"orientation", "short_p_n", "1", true, "Eq. (2) p_n, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_p_t", "1", true, "Eq. (3) p_t, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_phi_n", "deg", true, "Eq. (2) phi_n from the y axis, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_phi_n_p2", "deg", true, "Eq. (2) phi_n with p_n = 2 held (short contacts, l <= 2 Rav)"},
    {"orientation", "short_phi_t", "deg", true, "Eq. (3) phi_t from the y axis, free p (short contacts, l <= 2 Rav)"},
    {"orientation", "short_phi_t_p2", "deg", true, "Eq. (3) phi_t with p_t = 2 held (short contacts, l <= 2 Rav)"},
    {"fabric", "all_a_c", "1", false, "fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (all contacts)"},
    {"fabric", "all_phi_c", "deg", false, "major fabric direction from the y axis (all contacts)"},
    {"fabric", "all_xx", "1", false, "<n_x n_x> (all contacts)"},
    {"fabric", "all_xy", "1", false, "<n_x n_y> (all contacts)"},
    {"fabric", "all_yy", "1", false, "<n_y n_y> (all contacts)"},
    {"fabric", "long_a_c", "1", false, "fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (long contacts)"},
    {"fabric", "long_phi_c", "deg", false, "major fabric direction from the y axis (long contacts)"},
    {"fabric", "long_xx", "1", false, "<n_x n_x> (long contacts)"},
    {"fabric", "long_xy", "1", false, "<n_x n_y> (long contacts)"},
    {"fabric", "long_yy", "1", false, "<n_y n_y> (long contacts)"},
    {"fabric", "short_a_c", "1", false, "fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (short contacts)"},
    {"fabric", "short_phi_c", "deg", false, "major fabric direction from the y axis (short contacts)"},
    {"fabric", "short_xx", "1", false, "<n_x n_x> (short contacts)"},
    {"fabric", "short_xy", "1", false, "<n_x n_y> (short contacts)"},
    {"fabric", "short_yy", "1", false, "<n_y n_y> (short contacts)"},
    {"fabric", "strong_a_c", "1", false, "fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (strong contacts (Fn > <Fn>))"},
    {"fabric", "strong_phi_c", "deg", false, "major fabric direction from the y axis (strong contacts (Fn > <Fn>))"},
    {"fabric", "strong_xx", "1", false, "<n_x n_x> (strong contacts (Fn > <Fn>))"},
    {"fabric", "strong_xy", "1", false, "<n_x n_y> (strong contacts (Fn > <Fn>))"},
    {"fabric", "strong_yy", "1", false, "<n_y n_y> (strong contacts (Fn > <Fn>))"},
    {"fabric", "weak_a_c", "1", false, "fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (weak contacts (Fn <= <Fn>))"},
    {"fabric", "weak_phi_c", "deg", false, "major fabric direction from the y axis (weak contacts (Fn <= <Fn>))"},
    {"fabric", "weak_xx", "1", false, "<n_x n_x> (weak contacts (Fn <= <Fn>))"},
    {"fabric", "weak_xy", "1", false, "<n_x n_y> (weak contacts (Fn <= <Fn>))"},
    {"fabric", "weak_yy", "1", false, "<n_y n_y> (weak contacts (Fn <= <Fn>))"},
    {"clusters", "all_clusters", "1", false, "connected clusters of the network (all contacts)"},
    {"clusters", "all_largest", "1", false, "grains in the largest cluster (all contacts)"},
    {"clusters", "all_largest_fraction_all", "1", false, "largest cluster / all grains (all contacts)"},
    {"clusters", "all_largest_fraction_network", "1", false, "largest cluster / grains of the network (all contacts)"},
    {"clusters", "all_largest_y_extent", "1", false, "height of the largest cluster / box height (all contacts)"},
    {"clusters", "all_network_grains", "1", false, "grains with at least one contact of the class (all contacts)"},
    {"clusters", "all_spanning_clusters", "1", false, "clusters touching both walls (all contacts)"},
    {"clusters", "all_spans_y", "1", false, "1 if the largest cluster touches both walls (spans the sample in y) (all contacts)"},
    {"clusters", "all_wraps_x", "1", false, "1 if the largest cluster closes a loop around the periodic x direction (all contacts)"},
    {"clusters", "long_clusters", "1", false, "connected clusters of the network (long contacts, l > 2 Rav)"},
    {"clusters", "long_largest", "1", false, "grains in the largest cluster (long contacts, l > 2 Rav)"},
    {"clusters", "long_largest_fraction_all", "1", false, "largest cluster / all grains (long contacts, l > 2 Rav)"},
    {"clusters", "long_largest_fraction_network", "1", false, "largest cluster / grains of the network (long contacts, l > 2 Rav)"},
    {"clusters", "long_largest_y_extent", "1", false, "height of the largest cluster / box height (long contacts, l > 2 Rav)"},
    {"clusters", "long_network_grains", "1", false, "grains with at least one contact of the class (long contacts, l > 2 Rav)"},
    {"clusters", "long_null_largest_fraction_network", "1", true, "largest cluster / network grains with the class labels shuffled over the contacts (mean of 32 shuffles; error = their std) (long contacts, l > 2 Rav)"},
    {"clusters", "long_null_spans_y_probability", "1", false, "fraction of those shuffles whose largest cluster spans in y (long contacts, l > 2 Rav)"},
    {"clusters", "long_spanning_clusters", "1", false, "clusters touching both walls (long contacts, l > 2 Rav)"},
    {"clusters", "long_spans_y", "1", false, "1 if the largest cluster touches both walls (spans the sample in y) (long contacts, l > 2 Rav)"},
    {"clusters", "long_wraps_x", "1", false, "1 if the largest cluster closes a loop around the periodic x direction (long contacts, l > 2 Rav)"},
    {"clusters", "short_clusters", "1", false, "connected clusters of the network (short contacts, l <= 2 Rav)"},
    {"clusters", "short_largest", "1", false, "grains in the largest cluster (short contacts, l <= 2 Rav)"},
    {"clusters", "short_largest_fraction_all", "1", false, "largest cluster / all grains (short contacts, l <= 2 Rav)"},
    {"clusters", "short_largest_fraction_network", "1", false, "largest cluster / grains of the network (short contacts, l <= 2 Rav)"},
    {"clusters", "short_largest_y_extent", "1", false, "height of the largest cluster / box height (short contacts, l <= 2 Rav)"},
    {"clusters", "short_network_grains", "1", false, "grains with at least one contact of the class (short contacts, l <= 2 Rav)"},
    {"clusters", "short_null_largest_fraction_network", "1", true, "largest cluster / network grains with the class labels shuffled over the contacts (mean of 32 shuffles; error = their std) (short contacts, l <= 2 Rav)"},
    {"clusters", "short_null_spans_y_probability", "1", false, "fraction of those shuffles whose largest cluster spans in y (short contacts, l <= 2 Rav)"},
    {"clusters", "short_spanning_clusters", "1", false, "clusters touching both walls (short contacts, l <= 2 Rav)"},
    {"clusters", "short_spans_y", "1", false, "1 if the largest cluster touches both walls (spans the sample in y) (short contacts, l <= 2 Rav)"},
    {"clusters", "short_wraps_x", "1", false, "1 if the largest cluster closes a loop around the periodic x direction (short contacts, l <= 2 Rav)"},
    {"clusters", "strong_clusters", "1", false, "connected clusters of the network (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_largest", "1", false, "grains in the largest cluster (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_largest_fraction_all", "1", false, "largest cluster / all grains (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_largest_fraction_network", "1", false, "largest cluster / grains of the network (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_largest_y_extent", "1", false, "height of the largest cluster / box height (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_network_grains", "1", false, "grains with at least one contact of the class (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_null_largest_fraction_network", "1", true, "largest cluster / network grains with the class labels shuffled over the contacts (mean of 32 shuffles; error = their std) (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_null_spans_y_probability", "1", false, "fraction of those shuffles whose largest cluster spans in y (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_spanning_clusters", "1", false, "clusters touching both walls (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_spans_y", "1", false, "1 if the largest cluster touches both walls (spans the sample in y) (strong contacts, Fn > <Fn>)"},
    {"clusters", "strong_wraps_x", "1", false, "1 if the largest cluster closes a loop around the periodic x direction (strong contacts, Fn > <Fn>)"},
    {"clusters", "weak_clusters", "1", false, "connected clusters of the network (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_largest", "1", false, "grains in the largest cluster (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_largest_fraction_all", "1", false, "largest cluster / all grains (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_largest_fraction_network", "1", false, "largest cluster / grains of the network (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_largest_y_extent", "1", false, "height of the largest cluster / box height (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_network_grains", "1", false, "grains with at least one contact of the class (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_null_largest_fraction_network", "1", true, "largest cluster / network grains with the class labels shuffled over the contacts (mean of 32 shuffles; error = their std) (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_null_spans_y_probability", "1", false, "fraction of those shuffles whose largest cluster spans in y (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_spanning_clusters", "1", false, "clusters touching both walls (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_spans_y", "1", false, "1 if the largest cluster touches both walls (spans the sample in y) (weak contacts, Fn <= <Fn>)"},
    {"clusters", "weak_wraps_x", "1", false, "1 if the largest cluster closes a loop around the periodic x direction (weak contacts, Fn <= <Fn>)"},
};

// Two digits at least, so that a table's columns sort as they stand (loop_distance.07).
std::string padded(std::int64_t k, std::int64_t largest) {
  const std::size_t width = std::max<std::size_t>(2, std::to_string(largest).size());
  const std::string digits = std::to_string(k);
  return std::string(width > digits.size() ? width - digits.size() : 0, '0') + digits;
}

}  // namespace

const std::string kAxisPrefix = "design axis ";

std::span<const ScalarColumn> scalar_columns() { return kScalars; }

std::string two_decimals(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// The phi bins' centres exactly as analyzer/orientation.cpp computes them.
double phi_centre(int q) {
  const double width = std::numbers::pi / kPhiBins;
  return (-std::numbers::pi / 2 + (static_cast<double>(q) + 0.5) * width) * (180.0 / std::numbers::pi);
}

std::string length_column(const char* what, int b) { return std::string("fn_by_length.") + what + "." + padded(b, kLengthBins - 1); }
std::string phi_column(const char* cls, const char* what, int q) {
  return std::string("orientation_") + cls + "." + what + "." + padded(q, kPhiBins - 1);
}
std::string cycle_column(const char* what, std::int64_t c, std::int64_t cycles) {
  return std::string("per_cycle.") + what + "." + padded(c, cycles);
}
std::string sample_column(const char* what, std::int64_t k, std::int64_t samples) {
  return std::string("loading_branch.") + what + "." + padded(k, samples - 1);
}
std::string scalar_column(const ScalarColumn& s) { return std::string(s.section) + "." + s.name; }

namespace {

void add_fixed_columns(const TableLayout& layout, std::vector<ColumnInfo>& c) {
  using K = CellKind;
  c.push_back({"point", "-", "the point's name, also its run directory DIR/runs/POINT", K::Text});
  c.push_back({"index", "1", "the point's index in the design (0-based; the Slurm array index)", K::Integer});
  c.push_back({"seed", "1", "packing.seed of the point (its packing)", K::Integer});
  for (const AxisColumn& a : layout.axes)
    c.push_back({a.label, a.unit, kAxisPrefix + a.key + ": the point's value", K::Text});
  c.push_back({"config_digest", "-",
               "identifies the point's configuration: XXH3-128 of its keys that differ from their reference "
               "values (docs/SWEEP.md, Digests), or of the text of its RUN/run.toml; 32 hex digits",
               K::Text});
  c.push_back({"checkpoint", "-", "file name of the run's last checkpoint (RUN/checkpoints/), the one analysed", K::Text});
  c.push_back({"checkpoint_digest", "-", "the state digest the run's journal records for that checkpoint", K::Text});
  c.push_back({"cycles", "1", "loading cycles completed (the journal's run_finished)", K::Integer});
  c.push_back({"finish_reason", "-", "why the run ended: limit_cycle (stationary loop) or max_cycles", K::Text});
  c.push_back({"stationary", "1", "1 if finish_reason is limit_cycle, else 0", K::Integer});
  c.push_back({"stationary_cycle", "1", "cycle of the journal's limit_cycle_reached event; empty if none", K::Integer});
  c.push_back({"steps", "1", "time steps at the last checkpoint", K::Integer});
  c.push_back({"cpu_seconds", "s",
               "CPU time of computing the run, all threads: the cpu_seconds of its journal's run_stopped and "
               "run_finished events summed over the processes that ran it (a run stopped and resumed counts every "
               "part; a part killed before it journaled its timing does not count); empty when the journal does not "
               "record it",
               K::Number});
  c.push_back({"wall_seconds", "s", "wall time of the same parts (their seconds)", K::Number});
  c.push_back({"producer", "-", "version of the program that analysed the run and wrote the row", K::Text});
}

void add_scalar_columns(std::vector<ColumnInfo>& c) {
  for (const ScalarColumn& s : kScalars) {
    c.push_back({scalar_column(s), s.unit, s.meaning, CellKind::Number});
    if (s.has_error)
      c.push_back({scalar_column(s) + "_error", s.unit, "standard error of " + scalar_column(s), CellKind::Number});
  }
}

void add_curve_columns(const TableLayout& layout, std::vector<ColumnInfo>& c) {
  const auto bin = [](int b) {
    return "l/2Rav in (" + two_decimals(b * kLengthBinWidth) + ", " + two_decimals((b + 1) * kLengthBinWidth) + "]";
  };
  for (int b = 0; b < kLengthBins; ++b)
    c.push_back({length_column("fn_over_mean", b), "1",
                 "Fig. 3: <Fn>_l/<Fn> at the analysed peak of the contacts with " + bin(b) +
                     " (the run's bins of network/fn_by_length placed by their mean l, count-weighted)",
                 CellKind::Number});
  for (int b = 0; b < kLengthBins; ++b)
    c.push_back({length_column("count", b), "1", "Fig. 3: contacts with " + bin(b), CellKind::Number});
  for (const char* cls : {"long", "short"}) {
    const std::string who = std::string(cls) == "long" ? "long contacts (l > 2 Rav)" : "short contacts (l <= 2 Rav)";
    const auto where = [&](int q) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "phi bin %d of %d over (-90, 90] deg from the y axis (centre %g deg)", q, kPhiBins,
                    std::round(phi_centre(q) * 1e6) / 1e6);
      return std::string(buf);
    };
    for (int q = 0; q < kPhiBins; ++q)
      c.push_back({phi_column(cls, "fn_over_mean", q), "1", "Fig. 7: <Fn>_phi/<Fn> of the " + who + ", " + where(q),
                   CellKind::Number});
    for (int q = 0; q < kPhiBins; ++q)
      c.push_back({phi_column(cls, "ft_over_mean", q), "1", "Fig. 8: <Ft>_phi/<Fn> of the " + who + ", " + where(q),
                   CellKind::Number});
    for (int q = 0; q < kPhiBins; ++q)
      c.push_back({phi_column(cls, "count", q), "1", "contacts: " + who + ", " + where(q), CellKind::Number});
  }
  for (std::int64_t k = 1; k <= layout.cycles; ++k)
    c.push_back({cycle_column("loop_distance", k, layout.cycles), "1",
                 "cycle " + std::to_string(k) + ": RMS sigma_yy difference to the previous loop / its peak (hysteresis/cycles)",
                 CellKind::Number});
  for (std::int64_t k = 1; k <= layout.cycles; ++k)
    c.push_back({cycle_column("loop_area", k, layout.cycles), "J/m^3",
                 "cycle " + std::to_string(k) + ": energy dissipated per unit volume (loop area)", CellKind::Number});
  for (std::int64_t k = 1; k <= layout.cycles; ++k)
    c.push_back({cycle_column("sigma_yy_peak", k, layout.cycles), "Pa",
                 "cycle " + std::to_string(k) + ": largest sigma_yy of the loop", CellKind::Number});
  for (std::int64_t k = 0; k < layout.branch_samples; ++k)
    c.push_back({sample_column("sigma_yy", k, layout.branch_samples), "Pa",
                 "sample " + std::to_string(k) + " of the analysed cycle's loading branch (modulus/curves): sigma_yy",
                 CellKind::Number});
  for (std::int64_t k = 0; k < layout.branch_samples; ++k)
    c.push_back({sample_column("K", k, layout.branch_samples), "Pa",
                 "sample " + std::to_string(k) + " of the same branch: K by Eq. (1), central difference (K_at_stress "
                 "interpolates these)",
                 CellKind::Number});
}

}  // namespace

std::vector<ColumnInfo> table_columns(const TableLayout& layout) {
  std::vector<ColumnInfo> c;
  add_fixed_columns(layout, c);
  add_scalar_columns(c);
  add_curve_columns(layout, c);
  return c;
}

}  // namespace gs::analysis
