#include "analyzer/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "analyzer/fit.hpp"
#include "analyzer/network.hpp"

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

OrientationHistogram orientation_histogram(const std::vector<double>& phi,
                                           const std::vector<double>& fn_over_mean,
                                           const std::vector<double>& ft_over_mean, std::size_t bins) {
  OrientationHistogram h;
  if (bins == 0) return h;
  const double width = kPi / static_cast<double>(bins);
  std::vector<double> sn(bins, 0), snn(bins, 0), st(bins, 0), stt(bins, 0), cnt(bins, 0);
  const std::size_t n = std::min({phi.size(), fn_over_mean.size(), ft_over_mean.size()});
  for (std::size_t k = 0; k < n; ++k) {
    // Bin q covers [-90 + q w, -90 + (q+1) w); +90 deg is the line -90 deg: bin 0.
    auto q = static_cast<std::ptrdiff_t>(std::floor((phi[k] + kPi / 2) / width));
    if (q >= static_cast<std::ptrdiff_t>(bins)) q = 0;
    if (q < 0) q = 0;
    sn[q] += fn_over_mean[k];
    snn[q] += fn_over_mean[k] * fn_over_mean[k];
    st[q] += ft_over_mean[k];
    stt[q] += ft_over_mean[k] * ft_over_mean[k];
    cnt[q] += 1;
  }
  auto sem = [](double s, double ss, double c) {
    if (c < 2) return kNaN;
    const double m = s / c;
    return std::sqrt(std::max(0.0, (ss - c * m * m) / (c - 1)) / c);
  };
  for (std::size_t q = 0; q < bins; ++q) {
    h.centre_deg.push_back((-kPi / 2 + (static_cast<double>(q) + 0.5) * width) * kDeg);
    h.count.push_back(cnt[q]);
    h.fn.push_back(cnt[q] > 0 ? sn[q] / cnt[q] : kNaN);
    h.ft.push_back(cnt[q] > 0 ? st[q] / cnt[q] : kNaN);
    h.fn_error.push_back(sem(sn[q], snn[q], cnt[q]));
    h.ft_error.push_back(sem(st[q], stt[q], cnt[q]));
  }
  return h;
}

namespace {

// Fits Eqs. (2) and (3) to one histogram (non-empty bins, unweighted) and writes the scalars
// "<name>_<param>" and the tables "orientation/<name>" and "orientation/<name>_fit".
void fit_and_report(const std::string& name, const std::string& what, const OrientationHistogram& h,
                    const OrientationOptions& options, Report& report, Table& params) {
  const std::string sec = "orientation";
  std::vector<double> x, yn, yt;
  for (std::size_t q = 0; q < h.centre_deg.size(); ++q) {
    if (h.count[q] <= 0) continue;   // empty bins are excluded from the fits
    x.push_back(h.centre_deg[q] / kDeg);
    yn.push_back(h.fn[q]);
    yt.push_back(h.ft[q]);
  }
  const NormalLawFit n_free = fit_normal_law(x, yn);
  const NormalLawFit n_two = fit_normal_law(x, yn, {}, 2.0);
  const TangentialLawFit t_free = fit_tangential_law(x, yt);
  const TangentialLawFit t_two = fit_tangential_law(x, yt, {}, 2.0);

  auto put = [&](const std::string& key, double v, double e, const std::string& unit, const std::string& m) {
    report.scalar(sec, name + "_" + key, v, unit, m + " (" + what + ")", e);
  };
  double count = 0;
  for (const double c : h.count) count += c;
  put("contacts", count, -1, "1", "contacts in the histogram");
  put("bins_fitted", static_cast<double>(x.size()), -1, "1", "non-empty bins used by the fits");
  put("m_n", n_free.value.m, n_free.error.m, "1", "Eq. (2) m_n, free p");
  put("a_n", n_free.value.a, n_free.error.a, "1", "Eq. (2) a_n, normal-force anisotropy, free p");
  put("p_n", n_free.value.p, n_free.error.p, "1", "Eq. (2) p_n, free p");
  put("phi_n", n_free.value.phi * kDeg, n_free.error.phi * kDeg, "deg", "Eq. (2) phi_n from the y axis, free p");
  put("fit_n_rss", n_free.rss, -1, "1", "Eq. (2) residual sum of squares, free p");
  put("fit_n_converged", n_free.converged ? 1 : 0, -1, "1", "Eq. (2) fit converged (1) or not (0), free p");
  put("m_n_p2", n_two.value.m, n_two.error.m, "1", "Eq. (2) m_n with p_n = 2 held (Rothenburg-Bathurst)");
  put("a_n_p2", n_two.value.a, n_two.error.a, "1", "Eq. (2) a_n with p_n = 2 held");
  put("phi_n_p2", n_two.value.phi * kDeg, n_two.error.phi * kDeg, "deg", "Eq. (2) phi_n with p_n = 2 held");
  put("a_t", t_free.value.a, t_free.error.a, "1", "Eq. (3) a_t, tangential-force anisotropy, free p");
  put("p_t", t_free.value.p, t_free.error.p, "1", "Eq. (3) p_t, free p");
  put("phi_t", t_free.value.phi * kDeg, t_free.error.phi * kDeg, "deg", "Eq. (3) phi_t from the y axis, free p");
  put("fit_t_rss", t_free.rss, -1, "1", "Eq. (3) residual sum of squares, free p");
  put("fit_t_converged", t_free.converged ? 1 : 0, -1, "1", "Eq. (3) fit converged (1) or not (0), free p");
  put("a_t_p2", t_two.value.a, t_two.error.a, "1", "Eq. (3) a_t with p_t = 2 held (Rothenburg-Bathurst)");
  put("phi_t_p2", t_two.value.phi * kDeg, t_two.error.phi * kDeg, "deg", "Eq. (3) phi_t with p_t = 2 held");

  // One row of "orientation/parameters" per class (plots read the fits from results.h5 alone).
  const double row[] = {n_free.value.m, n_free.error.m, n_free.value.a, n_free.error.a, n_free.value.p,
                        n_free.error.p, n_free.value.phi * kDeg, n_free.error.phi * kDeg,
                        n_two.value.m, n_two.error.m, n_two.value.a, n_two.error.a,
                        n_two.value.phi * kDeg, n_two.error.phi * kDeg,
                        t_free.value.a, t_free.error.a, t_free.value.p, t_free.error.p,
                        t_free.value.phi * kDeg, t_free.error.phi * kDeg,
                        t_two.value.a, t_two.error.a, t_two.value.phi * kDeg, t_two.error.phi * kDeg};
  static const char* cols[] = {"m_n", "m_n_error", "a_n", "a_n_error", "p_n", "p_n_error", "phi_n_deg",
                               "phi_n_deg_error", "m_n_p2", "m_n_p2_error", "a_n_p2", "a_n_p2_error",
                               "phi_n_p2_deg", "phi_n_p2_deg_error", "a_t", "a_t_error", "p_t", "p_t_error",
                               "phi_t_deg", "phi_t_deg_error", "a_t_p2", "a_t_p2_error", "phi_t_p2_deg",
                               "phi_t_p2_deg_error"};
  if (params.names.empty()) {
    params.add("class", "1", {});
    for (const char* c : cols) params.add(c, std::string(c).find("deg") != std::string::npos ? "deg" : "1", {});
  }
  params.columns[0].push_back(static_cast<double>(params.rows()));
  for (std::size_t k = 0; k < std::size(cols); ++k) params.columns[k + 1].push_back(row[k]);

  Table t;
  t.description = "Figs. 7-8: normal and tangential force by contact angle phi from the y axis (" + what + ")";
  t.add("phi_deg", "deg", h.centre_deg);
  t.add("fn_over_mean", "1", h.fn);
  t.add("fn_over_mean_error", "1", h.fn_error);
  t.add("ft_over_mean", "1", h.ft);
  t.add("ft_over_mean_error", "1", h.ft_error);
  t.add("count", "1", h.count);
  report.tables["orientation/" + name] = std::move(t);

  Table f;
  f.description = "fitted Eqs. (2) and (3) on a fine grid (" + what + "); NaN where a fit failed";
  std::vector<double> g, fn, fn2, ft, ft2;
  const std::size_t m = std::max<std::size_t>(options.fit_grid, 2);
  for (std::size_t k = 0; k < m; ++k) {
    const double deg = -90.0 + 180.0 * static_cast<double>(k) / static_cast<double>(m - 1);
    g.push_back(deg);
    fn.push_back(n_free.value(deg / kDeg));
    fn2.push_back(n_two.value(deg / kDeg));
    ft.push_back(t_free.value(deg / kDeg));
    ft2.push_back(t_two.value(deg / kDeg));
  }
  f.add("phi_deg", "deg", g);
  f.add("fn_fit", "1", fn);
  f.add("fn_fit_p2", "1", fn2);
  f.add("ft_fit", "1", ft);
  f.add("ft_fit_p2", "1", ft2);
  report.tables["orientation/" + name + "_fit"] = std::move(f);
}

}  // namespace

void add_orientation(const Peak& peak, Report& report, const OrientationOptions& options) {
  const ContactClasses c = classify_contacts(peak);
  const std::size_t nc = peak.contacts();
  // All histograms are normalised by the <Fn> of all contacts, so long and short compare.
  std::vector<double> phi[3], fn[3], ft[3];   // all, long, short
  for (std::size_t k = 0; k < nc; ++k) {
    const double p = folded_angle(peak.normal_x[k], peak.normal_y[k]);
    const double f = c.mean_normal_force > 0 ? peak.normal_force[k] / c.mean_normal_force : kNaN;
    const double t = c.mean_normal_force > 0 ? peak.tangential_force[k] / c.mean_normal_force : kNaN;
    for (const int s : {0, c.is_long[k] ? 1 : 2}) {
      phi[s].push_back(p);
      fn[s].push_back(f);
      ft[s].push_back(t);
    }
  }
  report.scalar("orientation", "bins", static_cast<double>(options.bins), "1",
                "bins of phi over 180 deg (phi from the y axis, folded into (-90, 90] deg)");
  const char* names[3] = {"all", "long", "short"};
  const char* whats[3] = {"all contacts", "long contacts, l > 2 Rav", "short contacts, l <= 2 Rav"};
  Table params;
  params.description = "Eq. (2) and (3) fits by class (0 all, 1 long, 2 short): free p and p = 2 held";
  for (int s = 0; s < 3; ++s)
    fit_and_report(names[s], whats[s], orientation_histogram(phi[s], fn[s], ft[s], options.bins), options,
                   report, params);
  report.tables["orientation/parameters"] = std::move(params);
}

}  // namespace gs::analysis
