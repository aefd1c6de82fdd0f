#include "analyzer/fabric.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "analyzer/network.hpp"

namespace gs::analysis {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / std::numbers::pi;
}  // namespace

Fabric fabric_tensor(const std::vector<double>& nx, const std::vector<double>& ny) {
  Fabric f;
  const std::size_t n = std::min(nx.size(), ny.size());
  for (std::size_t k = 0; k < n; ++k) {
    // Normalise again so a branch vector works as well as a unit normal.
    const double len = std::hypot(nx[k], ny[k]);
    if (!(len > 0)) continue;
    const double ux = nx[k] / len, uy = ny[k] / len;
    f.xx += ux * ux;
    f.xy += ux * uy;
    f.yy += uy * uy;
    ++f.contacts;
  }
  if (f.contacts == 0) return f;
  const double c = static_cast<double>(f.contacts);
  f.xx /= c;
  f.xy /= c;
  f.yy /= c;
  // Eigenvalues (xx + yy)/2 +- sqrt(((yy - xx)/2)^2 + xy^2), so
  // a_c = 2 (lambda_1 - lambda_2) = 2 sqrt((yy - xx)^2 + 4 xy^2). With n = (sin phi, cos phi) and a
  // density 1 + a cos 2(phi - phi_c): yy - xx = (a/2) cos 2phi_c, 2 xy = (a/2) sin 2phi_c.
  f.a_c = 2 * std::sqrt((f.yy - f.xx) * (f.yy - f.xx) + 4 * f.xy * f.xy);
  f.phi_c = 0.5 * std::atan2(2 * f.xy, f.yy - f.xx);
  if (f.phi_c <= -kPi / 2) f.phi_c += kPi;
  return f;
}

Rose contact_rose(const std::vector<double>& nx, const std::vector<double>& ny, std::size_t bins) {
  Rose r;
  if (bins == 0) return r;
  const double width = kPi / static_cast<double>(bins);
  r.count.assign(bins, 0);
  std::size_t total = 0;
  for (std::size_t k = 0; k < std::min(nx.size(), ny.size()); ++k) {
    if (!(std::hypot(nx[k], ny[k]) > 0)) continue;
    const double phi = folded_angle(nx[k], ny[k]);
    auto q = static_cast<std::ptrdiff_t>(std::floor((phi + kPi / 2) / width));
    if (q >= static_cast<std::ptrdiff_t>(bins) || q < 0) q = 0;   // +90 deg is the line -90 deg
    r.count[q] += 1;
    ++total;
  }
  for (std::size_t q = 0; q < bins; ++q) {
    r.centre_deg.push_back((-kPi / 2 + (static_cast<double>(q) + 0.5) * width) * kDeg);
    // Fraction per rad times pi: 1 for an isotropic set.
    r.density.push_back(total > 0 ? r.count[q] / static_cast<double>(total) / width * kPi : 0.0);
  }
  return r;
}

void add_fabric(const Peak& peak, Report& report, std::size_t bins) {
  const ContactClasses c = classify_contacts(peak);
  const std::size_t nc = peak.contacts();
  // Classes: all, long, short, strong, weak.
  const char* names[5] = {"all", "long", "short", "strong", "weak"};
  const char* whats[5] = {"all contacts", "long contacts", "short contacts", "strong contacts (Fn > <Fn>)",
                          "weak contacts (Fn <= <Fn>)"};
  std::vector<double> nx[5], ny[5];
  for (std::size_t k = 0; k < nc; ++k) {
    const int classes[3] = {0, c.is_long[k] ? 1 : 2, c.is_strong[k] ? 3 : 4};
    for (const int s : classes) {
      nx[s].push_back(peak.normal_x[k]);
      ny[s].push_back(peak.normal_y[k]);
    }
  }
  Table tensor;
  tensor.description = "contact-fabric tensor <n n> by class (0 all, 1 long, 2 short, 3 strong, 4 weak)";
  std::vector<double> cls, a_c, phi_c, xx, xy, yy, count;
  Table rose;
  rose.description = "contact-orientation rose: density per bin of phi (from the y axis), 1 = isotropic";
  for (int s = 0; s < 5; ++s) {
    const Fabric f = fabric_tensor(nx[s], ny[s]);
    const std::string n = names[s];
    report.scalar("fabric", n + "_a_c", f.a_c, "1",
                  std::string("fabric anisotropy a_c = 2 (lambda_1 - lambda_2) of <n n> (") + whats[s] + ")");
    report.scalar("fabric", n + "_phi_c", f.phi_c * kDeg, "deg",
                  std::string("major fabric direction from the y axis (") + whats[s] + ")");
    report.scalar("fabric", n + "_xx", f.xx, "1", std::string("<n_x n_x> (") + whats[s] + ")");
    report.scalar("fabric", n + "_xy", f.xy, "1", std::string("<n_x n_y> (") + whats[s] + ")");
    report.scalar("fabric", n + "_yy", f.yy, "1", std::string("<n_y n_y> (") + whats[s] + ")");
    cls.push_back(s);
    a_c.push_back(f.a_c);
    phi_c.push_back(f.phi_c * kDeg);
    xx.push_back(f.xx);
    xy.push_back(f.xy);
    yy.push_back(f.yy);
    count.push_back(static_cast<double>(f.contacts));
    const Rose r = contact_rose(nx[s], ny[s], bins);
    if (s == 0) rose.add("phi_deg", "deg", r.centre_deg);
    rose.add("density_" + n, "1", r.density);
    rose.add("count_" + n, "1", r.count);
  }
  tensor.add("class", "1", cls);
  tensor.add("a_c", "1", a_c);
  tensor.add("phi_c_deg", "deg", phi_c);
  tensor.add("xx", "1", xx);
  tensor.add("xy", "1", xy);
  tensor.add("yy", "1", yy);
  tensor.add("contacts", "1", count);
  report.tables["fabric/tensor"] = std::move(tensor);
  report.tables["fabric/rose"] = std::move(rose);
}

}  // namespace gs::analysis
