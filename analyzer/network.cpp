#include "analyzer/network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "analyzer/fit.hpp"

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

double ratio(double a, double b) { return b > 0 ? a / b : kNaN; }

}  // namespace

ContactClasses classify_contacts(const Peak& peak) {
  const std::size_t nc = peak.contacts();
  if (peak.normal_force.size() != nc || peak.branch_x.size() != nc || peak.branch_y.size() != nc)
    throw std::invalid_argument("classify_contacts: /peak/contacts columns differ in length");
  if (!(peak.mean_radius > 0))
    throw std::invalid_argument("classify_contacts: /peak mean_radius is not positive (" +
                                std::to_string(peak.mean_radius) + ")");
  ContactClasses c;
  c.two_rav = 2 * peak.mean_radius;
  c.length.resize(nc);
  c.is_long.resize(nc);
  c.is_strong.resize(nc);
  double sum = 0;
  for (std::size_t k = 0; k < nc; ++k) sum += peak.normal_force[k];
  c.mean_normal_force = nc > 0 ? sum / static_cast<double>(nc) : 0.0;
  for (std::size_t k = 0; k < nc; ++k) {
    // Branch vector length l = |x_i - x_j| (Sec. IV.A); long: l > 2 Rav; strong: Fn > <Fn>.
    c.length[k] = std::hypot(peak.branch_x[k], peak.branch_y[k]);
    c.is_long[k] = c.length[k] > c.two_rav;
    c.is_strong[k] = peak.normal_force[k] > c.mean_normal_force;
  }
  return c;
}

double folded_angle(double nx, double ny) {
  // phi from +y towards +x in (-pi, pi]; n and -n are one contact line: fold by +-pi.
  double phi = std::atan2(nx, ny);
  if (phi > kPi / 2) phi -= kPi;
  else if (phi <= -kPi / 2) phi += kPi;
  return phi;
}

NetworkSplit split_network(const std::vector<double>& fn, const std::vector<char>& is_long,
                           const std::vector<char>& is_strong) {
  NetworkSplit s;
  s.contacts = fn.size();
  for (std::size_t k = 0; k < fn.size(); ++k) {
    const bool lg = is_long[k] != 0, st = is_strong[k] != 0;
    s.long_contacts += lg;
    s.strong_contacts += st;
    s.strong_long_contacts += lg && st;
    s.load += fn[k];
    if (lg) s.load_long += fn[k];
    if (st) s.load_strong += fn[k];
  }
  return s;
}

LengthBins fn_by_length(const std::vector<double>& length_over_2rav,
                        const std::vector<double>& fn_over_mean, std::size_t bins, double edge) {
  LengthBins b;
  const std::size_t n = std::min(length_over_2rav.size(), fn_over_mean.size());
  if (n == 0 || bins == 0) return b;
  const auto [lo_it, hi_it] = std::minmax_element(length_over_2rav.begin(), length_over_2rav.begin() + n);
  double lo = *lo_it;
  const double hi = *hi_it;
  double width = (hi - lo) / static_cast<double>(bins);
  if (!(width > 0)) width = 1e-9 * std::max(1.0, std::abs(lo));   // all contacts of one length
  std::size_t nb = bins;
  double origin = lo, below = 0;   // bins are counted from `origin`, `below` of them left of it
  if (std::isfinite(edge)) {
    // Shift the edges so `edge` is one of them (no bin mixes long and short contacts).
    below = std::max(0.0, std::ceil((edge - lo) / width - 1e-9));
    origin = edge;
    lo = edge - below * width;
    nb = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((hi - lo) / width - 1e-9)));
  }
  // Right-closed bins (lo + q w, lo + (q+1) w]: a contact at l = 2 Rav (short) stays left of the
  // edge at 1 (measured from the edge itself, so no rounding moves it); the minimum goes into the
  // first bin.
  std::vector<double> sl(nb, 0), sf(nb, 0), sff(nb, 0), cnt(nb, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = std::ceil((length_over_2rav[k] - origin) / width) - 1 + below;
    const auto bin = static_cast<std::size_t>(std::clamp(u, 0.0, static_cast<double>(nb - 1)));
    sl[bin] += length_over_2rav[k];
    sf[bin] += fn_over_mean[k];
    sff[bin] += fn_over_mean[k] * fn_over_mean[k];
    cnt[bin] += 1;
  }
  for (std::size_t q = 0; q < nb; ++q) {
    b.centre.push_back(lo + (static_cast<double>(q) + 0.5) * width);
    b.count.push_back(cnt[q]);
    if (cnt[q] == 0) {
      b.mean_length.push_back(kNaN);
      b.mean_fn.push_back(kNaN);
      b.error_fn.push_back(kNaN);
      continue;
    }
    const double mean = sf[q] / cnt[q];
    b.mean_length.push_back(sl[q] / cnt[q]);
    b.mean_fn.push_back(mean);
    const double var = cnt[q] > 1 ? std::max(0.0, (sff[q] - cnt[q] * mean * mean) / (cnt[q] - 1)) : kNaN;
    b.error_fn.push_back(cnt[q] > 1 ? std::sqrt(var / cnt[q]) : kNaN);
  }
  return b;
}

ForceDistribution force_distribution(const std::vector<double>& f_over_mean, double bin_width,
                                     double max_f) {
  ForceDistribution d;
  if (!(bin_width > 0)) throw std::invalid_argument("force_distribution: bin width must be positive");
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil(max_f / bin_width - 1e-9)));
  d.count.assign(bins, 0);
  std::size_t total = 0;
  for (const double f : f_over_mean) {
    if (!std::isfinite(f) || f < 0) continue;
    const auto bin = std::min(static_cast<std::size_t>(f / bin_width), bins - 1);
    d.count[bin] += 1;
    ++total;
  }
  for (std::size_t q = 0; q < bins; ++q) {
    d.centre.push_back((static_cast<double>(q) + 0.5) * bin_width);
    // Density: sum(density) * bin_width = 1.
    d.density.push_back(total > 0 ? d.count[q] / (static_cast<double>(total) * bin_width) : 0.0);
  }
  return d;
}

ForceDistribution force_distribution(const std::vector<double>& f_over_mean, double bin_width) {
  if (f_over_mean.empty()) return {};
  double max_f = 0;
  for (const double f : f_over_mean)
    if (std::isfinite(f)) max_f = std::max(max_f, f);
  return force_distribution(f_over_mean, bin_width, std::max(max_f, bin_width) * (1 + 1e-12));
}

namespace {

const std::string kSection = "network";

// Fractions of contacts and of load (sum of Fn) by class.
void report_class_fractions(const ContactClasses& c, const NetworkSplit& s, Report& report) {
  const std::string& sec = kSection;
  const double n = static_cast<double>(s.contacts);
  report.scalar(sec, "contacts", n, "1", "grain-grain contacts at the peak (walls excluded)");
  report.scalar(sec, "mean_normal_force", c.mean_normal_force, "N/m",
                "<Fn> over the grain-grain contacts at the peak");
  report.scalar(sec, "two_rav", c.two_rav, "m", "2 Rav, the long/short threshold of the branch vector length");
  report.scalar(sec, "long_fraction", ratio(static_cast<double>(s.long_contacts), n), "1",
                "fraction of contacts that are long (l > 2 Rav, Sec. IV.A)");
  report.scalar(sec, "short_fraction", ratio(n - static_cast<double>(s.long_contacts), n), "1",
                "fraction of contacts that are short (l <= 2 Rav)");
  report.scalar(sec, "long_load_fraction", ratio(s.load_long, s.load), "1",
                "fraction of the load sum(Fn) carried by long contacts");
  report.scalar(sec, "short_load_fraction", ratio(s.load - s.load_long, s.load), "1",
                "fraction of the load sum(Fn) carried by short contacts");
  report.scalar(sec, "strong_fraction", ratio(static_cast<double>(s.strong_contacts), n), "1",
                "fraction of contacts that are strong (Fn > <Fn>)");
  report.scalar(sec, "strong_load_fraction", ratio(s.load_strong, s.load), "1",
                "fraction of the load sum(Fn) carried by strong contacts");
  report.scalar(sec, "weak_load_fraction", ratio(s.load - s.load_strong, s.load), "1",
                "fraction of the load sum(Fn) carried by weak contacts (Fn <= <Fn>)");
  report.scalar(sec, "strong_among_long", ratio(static_cast<double>(s.strong_long_contacts),
                                                static_cast<double>(s.long_contacts)), "1",
                "fraction of long contacts that are strong");
  report.scalar(sec, "strong_among_short",
                ratio(static_cast<double>(s.strong_contacts - s.strong_long_contacts),
                      n - static_cast<double>(s.long_contacts)), "1",
                "fraction of short contacts that are strong");
  report.scalar(sec, "long_among_strong", ratio(static_cast<double>(s.strong_long_contacts),
                                                static_cast<double>(s.strong_contacts)), "1",
                "fraction of strong contacts that are long");
}

// <Fn> of the long and of the short contacts, each over <Fn> of all.
void report_class_mean_forces(const Peak& peak, const ContactClasses& c, const NetworkSplit& s, Report& report) {
  const double n = static_cast<double>(s.contacts);
  const double mean_fn = c.mean_normal_force;
  double sum_long = 0, sum_short = 0;
  for (std::size_t k = 0; k < peak.contacts(); ++k) (c.is_long[k] ? sum_long : sum_short) += peak.normal_force[k];
  report.scalar(kSection, "mean_fn_long", ratio(ratio(sum_long, static_cast<double>(s.long_contacts)), mean_fn), "1",
                "<Fn> of long contacts / <Fn>");
  report.scalar(kSection, "mean_fn_short",
                ratio(ratio(sum_short, n - static_cast<double>(s.long_contacts)), mean_fn), "1",
                "<Fn> of short contacts / <Fn>");
}

// Per contact, the dimensionless quantities the figures plot: l / 2Rav, Fn/<Fn>, Ft/<Fn>,
// |Ft|/<Fn> and the contact angle.
struct ContactRatios {
  std::vector<double> length, fn, ft, abs_ft;   // l/2Rav, Fn/<Fn>, Ft/<Fn>, |Ft|/<Fn>
  std::vector<double> phi;                      // folded_angle [rad]
};

ContactRatios contact_ratios(const Peak& peak, const ContactClasses& c) {
  const std::size_t nc = peak.contacts();
  ContactRatios r;
  r.length.resize(nc);
  r.fn.resize(nc);
  r.ft.resize(nc);
  r.abs_ft.resize(nc);
  r.phi.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    r.length[k] = c.length[k] / c.two_rav;
    r.fn[k] = ratio(peak.normal_force[k], c.mean_normal_force);
    r.ft[k] = ratio(peak.tangential_force[k], c.mean_normal_force);
    r.abs_ft[k] = std::abs(r.ft[k]);
    r.phi[k] = folded_angle(peak.normal_x[k], peak.normal_y[k]);
  }
  return r;
}

// Fig. 3: <Fn>_l / <Fn> against l / 2Rav, with l = 2Rav a bin edge.
Table fn_by_length_table(const ContactRatios& r, std::size_t bins) {
  const LengthBins lb = fn_by_length(r.length, r.fn, bins, 1.0);
  Table t;
  t.description = "Fig. 3: mean normal force of contacts binned by branch vector length";
  t.add("l_over_2rav", "1", lb.centre);
  t.add("mean_l_over_2rav", "1", lb.mean_length);
  t.add("fn_over_mean", "1", lb.mean_fn);
  t.add("fn_over_mean_error", "1", lb.error_fn);
  t.add("count", "1", lb.count);
  return t;
}

// The per-contact line Fn/<Fn> = c0 + c1 l/2Rav and its zero crossing, which is l = 2Rav in the
// affine (monodisperse) regime.
void report_length_fit(const ContactRatios& r, Report& report) {
  const std::string& sec = kSection;
  const std::vector<double>& lr = r.length;
  const LineFit line = fit_line(lr, r.fn);
  report.scalar(sec, "fn_length_slope", line.c1, "1",
                "slope c1 of the per-contact fit Fn/<Fn> = c0 + c1 l/2Rav", line.c1_error);
  report.scalar(sec, "fn_length_intercept", line.c0, "1", "intercept c0 of that fit", line.c0_error);
  // l0 = -c0/c1; error by propagation with the covariance of (c0, c1) for a centred x.
  const double l0 = -line.c0 / line.c1;
  double mx = 0;
  for (const double v : lr) mx += v;
  mx /= std::max<double>(1, static_cast<double>(lr.size()));
  // Var(l0) = (Var(c0) + 2 l0 Cov(c0,c1) + l0^2 Var(c1)) / c1^2, Cov(c0, c1) = -mx Var(c1).
  const double v1 = line.c1_error * line.c1_error, v0 = line.c0_error * line.c0_error;
  const double var = (v0 - 2 * l0 * mx * v1 + l0 * l0 * v1) / (line.c1 * line.c1);
  report.scalar(sec, "fn_zero_length", l0, "1",
                "l/2Rav where that line reaches Fn = 0 (1 in the affine regime, Fig. 3)",
                std::sqrt(std::max(0.0, var)));
}

// Fig. 4: per-contact arrays for the network pictures (positions in the box, branch vector
// for periodic crossings, classes).
Table contacts_table(const Peak& peak, const ContactClasses& c, const ContactRatios& r) {
  const std::size_t nc = peak.contacts();
  Table pc;
  pc.description = "Fig. 4: contacts at the peak (x_i - x_j = branch, minimum image in x)";
  std::vector<double> xi(nc), yi(nc), xj(nc), yj(nc), is_long(nc), is_strong(nc), phi_deg(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto i = static_cast<std::size_t>(peak.ci[k]), j = static_cast<std::size_t>(peak.cj[k]);
    xi[k] = peak.x.at(i);
    yi[k] = peak.y.at(i);
    xj[k] = peak.x.at(j);
    yj[k] = peak.y.at(j);
    is_long[k] = c.is_long[k];
    is_strong[k] = c.is_strong[k];
    phi_deg[k] = r.phi[k] * 180.0 / 3.14159265358979323846;
  }
  pc.add("i", "1", std::vector<double>(peak.ci.begin(), peak.ci.end()));
  pc.add("j", "1", std::vector<double>(peak.cj.begin(), peak.cj.end()));
  pc.add("x_i", "m", xi);
  pc.add("y_i", "m", yi);
  pc.add("x_j", "m", xj);
  pc.add("y_j", "m", yj);
  pc.add("branch_x", "m", peak.branch_x);
  pc.add("branch_y", "m", peak.branch_y);
  pc.add("fn", "N/m", peak.normal_force);
  pc.add("ft", "N/m", peak.tangential_force);
  pc.add("fn_over_mean", "1", r.fn);
  pc.add("l_over_2rav", "1", r.length);
  pc.add("phi_deg", "deg", phi_deg);
  pc.add("is_long", "1", is_long);
  pc.add("is_strong", "1", is_strong);
  return pc;
}

Table grains_table(const Peak& peak) {
  Table gr;
  gr.description = "grains at the peak (for the network pictures)";
  gr.add("x", "m", peak.x);
  gr.add("y", "m", peak.y);
  gr.add("radius", "m", peak.radius);
  return gr;
}

Table box_table(const Peak& peak, double mean_fn) {
  Table box;
  box.description = "the box at the peak: periodic in x with period width, walls at y_bottom, y_top";
  box.add("width", "m", {peak.width});
  box.add("y_bottom", "m", {peak.y_bottom});
  box.add("y_top", "m", {peak.y_top});
  box.add("mean_radius", "m", {peak.mean_radius});
  box.add("mean_normal_force", "N/m", {mean_fn});
  return box;
}

// P(Fn/<Fn>) of all, long and short contacts and P(|Ft|/<Fn>), on common bins so that the
// curves compare bin by bin.
struct ForceDistributions {
  ForceDistribution all, long_contacts, short_contacts, abs_ft;
};

ForceDistributions force_distributions(const ContactClasses& c, const ContactRatios& r, double bin_width) {
  std::vector<double> fl, fs;
  for (std::size_t k = 0; k < r.fn.size(); ++k) (c.is_long[k] ? fl : fs).push_back(r.fn[k]);
  double max_f = bin_width;
  for (std::size_t k = 0; k < r.fn.size(); ++k) max_f = std::max({max_f, r.fn[k], r.abs_ft[k]});
  max_f *= 1 + 1e-12;
  return {force_distribution(r.fn, bin_width, max_f), force_distribution(fl, bin_width, max_f),
          force_distribution(fs, bin_width, max_f), force_distribution(r.abs_ft, bin_width, max_f)};
}

Table force_distribution_table(const ForceDistributions& d) {
  Table fd;
  fd.description = "P(F/<Fn>): probability densities (sum * bin width = 1) of Fn/<Fn> (all, long, "
                   "short contacts) and |Ft|/<Fn>";
  fd.add("f", "1", d.all.centre);
  fd.add("p_fn", "1", d.all.density);
  fd.add("p_fn_long", "1", d.long_contacts.density);
  fd.add("p_fn_short", "1", d.short_contacts.density);
  fd.add("p_ft", "1", d.abs_ft.density);
  fd.add("count_fn", "1", d.all.count);
  return fd;
}

// The exponential tail P ~ exp(-beta f) over f > 1 by a line through ln P.
void report_force_tail(const ForceDistribution& all, Report& report) {
  std::vector<double> tx, ty;
  for (std::size_t q = 0; q < all.centre.size(); ++q)
    if (all.centre[q] > 1 && all.count[q] >= 5) {   // bins with >= 5 contacts: ln P is not dominated by noise
      tx.push_back(all.centre[q]);
      ty.push_back(std::log(all.density[q]));
    }
  const LineFit tail = fit_line(tx, ty);
  report.scalar("forces", "tail_beta", -tail.c1, "1",
                "beta of the strong-force tail P(Fn/<Fn>) ~ exp(-beta Fn/<Fn>), fit over Fn > <Fn> "
                "(bins with >= 5 contacts)", tail.c1_error);
  report.scalar("forces", "tail_bins", static_cast<double>(tail.points), "1", "bins in that tail fit");
}

// The largest Fn/<Fn> and <|Ft|>/<Fn>: how far the strong tail reaches, how much friction is used.
void report_force_ratios(const ContactRatios& r, const NetworkSplit& s, Report& report) {
  double max_ratio = 0;
  for (const double f : r.fn) max_ratio = std::max(max_ratio, f);
  report.scalar("forces", "max_fn_over_mean", max_ratio, "1", "largest Fn/<Fn>");
  double sum_abs_ft = 0;
  for (const double v : r.abs_ft) sum_abs_ft += v;
  report.scalar("forces", "mean_abs_ft_over_fn", ratio(sum_abs_ft, static_cast<double>(s.contacts)), "1",
                "<|Ft|>/<Fn>");
}

}  // namespace

void add_network(const Peak& peak, Report& report, const NetworkOptions& options) {
  const ContactClasses c = classify_contacts(peak);
  const NetworkSplit s = split_network(peak.normal_force, c.is_long, c.is_strong);
  report_class_fractions(c, s, report);
  report_class_mean_forces(peak, c, s, report);

  const ContactRatios r = contact_ratios(peak, c);
  report.tables["network/fn_by_length"] = fn_by_length_table(r, options.length_bins);
  report_length_fit(r, report);

  report.tables["network/contacts"] = contacts_table(peak, c, r);
  report.tables["network/grains"] = grains_table(peak);
  report.tables["network/box"] = box_table(peak, c.mean_normal_force);

  const ForceDistributions d = force_distributions(c, r, options.force_bin_width);
  report.tables["forces/distribution"] = force_distribution_table(d);
  report_force_tail(d.all, report);
  report_force_ratios(r, s, report);
}

}  // namespace gs::analysis
