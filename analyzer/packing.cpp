#include "analyzer/packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gs::analysis {

bool bears_force(double normal_force) { return normal_force > 0.0; }

Coordination coordination(const Peak& p) {
  Coordination c;
  const std::size_t N = p.grains();
  c.grains = N;
  c.contacts_per_grain.assign(N, 0);
  c.rattler.assign(N, false);
  for (std::size_t k = 0; k < p.contacts(); ++k) {
    if (!bears_force(p.normal_force[k])) continue;
    ++c.contacts;
    ++c.contacts_per_grain[p.ci[k]];
    ++c.contacts_per_grain[p.cj[k]];
  }
  for (std::size_t k = 0; k < p.wall_grain.size(); ++k)
    if (bears_force(p.wall_normal_force[k])) ++c.contacts_per_grain[p.wall_grain[k]];
  c.Z = N ? 2.0 * static_cast<double>(c.contacts) / static_cast<double>(N) : 0.0;

  // Remove grains with < 2 contacts, with their contacts, until none is left (each pass can
  // leave a neighbour of a removed grain below 2).
  std::vector<std::int64_t> left = c.contacts_per_grain;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t g = 0; g < N; ++g) {
      if (c.rattler[g] || left[g] >= 2) continue;
      c.rattler[g] = true;
      changed = true;
    }
    if (!changed) break;
    std::fill(left.begin(), left.end(), 0);
    for (std::size_t k = 0; k < p.contacts(); ++k) {
      const auto i = static_cast<std::size_t>(p.ci[k]), j = static_cast<std::size_t>(p.cj[k]);
      if (!bears_force(p.normal_force[k]) || c.rattler[i] || c.rattler[j]) continue;
      ++left[i];
      ++left[j];
    }
    for (std::size_t k = 0; k < p.wall_grain.size(); ++k)
      if (bears_force(p.wall_normal_force[k])) ++left[p.wall_grain[k]];
  }
  c.rattlers = static_cast<std::size_t>(std::count(c.rattler.begin(), c.rattler.end(), true));
  for (std::size_t k = 0; k < p.contacts(); ++k)
    if (bears_force(p.normal_force[k]) && !c.rattler[p.ci[k]] && !c.rattler[p.cj[k]]) ++c.backbone_contacts;
  const std::size_t kept = N - c.rattlers;
  c.Z_without_rattlers = kept ? 2.0 * static_cast<double>(c.backbone_contacts) / static_cast<double>(kept) : 0.0;
  return c;
}

double segment_area(double r, double h) {
  if (h >= r) return 0.0;
  if (h <= -r) return std::numbers::pi * r * r;
  return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
}

double lens_area(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return std::numbers::pi * r * r;
  }
  // The common chord lies at h1 from centre 1 and d - h1 from centre 2.
  const double h1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
  return segment_area(r1, h1) + segment_area(r2, d - h1);
}

double void_fraction(const Peak& p) {
  double covered = 0;
  for (double r : p.radius) covered += std::numbers::pi * r * r;
  for (std::size_t k = 0; k < p.contacts(); ++k) {
    const double ri = p.radius[p.ci[k]], rj = p.radius[p.cj[k]];
    covered -= lens_area(ri, rj, ri + rj - p.overlap[k]);
  }
  for (std::size_t k = 0; k < p.wall_grain.size(); ++k) {
    if (!(p.wall_overlap[k] > 0)) continue;
    const double r = p.radius[p.wall_grain[k]];
    covered -= segment_area(r, r - p.wall_overlap[k]);
  }
  const double area = p.width * (p.y_top - p.y_bottom);
  return area > 0 ? 1.0 - covered / area : std::numeric_limits<double>::quiet_NaN();
}

Interpenetration interpenetration(const Peak& p) {
  Interpenetration x;
  x.contacts = p.contacts();
  double sum = 0;
  for (double o : p.overlap) {
    sum += o;
    x.max = std::max(x.max, o);
  }
  x.mean = x.contacts ? sum / static_cast<double>(x.contacts) : 0.0;
  return x;
}

void add_packing(const Peak& peak, double sample_porosity, Report& report) {
  const Coordination c = coordination(peak);
  const double phi = void_fraction(peak);
  const Interpenetration xi = interpenetration(peak);
  const double Rav = peak.mean_radius;
  const std::string sec = "packing";
  report.scalar(sec, "cycle", static_cast<double>(peak.cycle), "1", "the cycle whose peak is analysed");
  report.scalar(sec, "grains", static_cast<double>(c.grains), "1", "grains N");
  report.scalar(sec, "contacts", static_cast<double>(c.contacts), "1", "grain-grain contacts bearing force (fn > 0)");
  report.scalar(sec, "wall_contacts", static_cast<double>(peak.wall_grain.size()), "1", "grain-wall contacts");
  report.scalar(sec, "Z", c.Z, "1", "mean coordination 2 C / N, rattlers included, walls excluded");
  report.scalar(sec, "Z_without_rattlers", c.Z_without_rattlers, "1",
                "mean coordination of the load-bearing grains (rattlers removed iteratively: < 2 contacts incl. walls)");
  report.scalar(sec, "rattlers", static_cast<double>(c.rattlers), "1", "grains with < 2 force-bearing contacts, iterated");
  report.scalar(sec, "rattler_fraction", c.grains ? static_cast<double>(c.rattlers) / static_cast<double>(c.grains) : 0.0,
                "1", "rattlers / N");
  report.scalar(sec, "porosity", phi, "1",
                "void fraction at the peak, overlap lenses removed, box W (y_top - y_bottom), recomputed from /peak");
  report.scalar(sec, "porosity_sample", sample_porosity, "1", "the simulator's porosity sample at the peak (/samples)");
  report.scalar(sec, "xi_av", xi.mean, "m", "mean interpenetration over grain-grain contacts");
  report.scalar(sec, "xi_av_over_Rav", Rav > 0 ? xi.mean / Rav : std::numeric_limits<double>::quiet_NaN(), "1",
                "mean interpenetration / Rav");
  report.scalar(sec, "xi_max_over_Rav", Rav > 0 ? xi.max / Rav : std::numeric_limits<double>::quiet_NaN(), "1",
                "largest interpenetration / Rav");
  report.scalar(sec, "Rav", Rav, "m", "mean grain radius of the run (packing.mean_radius)");

  Table g;
  g.description = "grains at the peak: radius, force-bearing contacts (walls included) and the rattler flag";
  std::vector<double> id, r, n, rat;
  for (std::size_t k = 0; k < peak.grains(); ++k) {
    id.push_back(static_cast<double>(peak.id[k]));
    r.push_back(peak.radius[k]);
    n.push_back(static_cast<double>(c.contacts_per_grain[k]));
    rat.push_back(c.rattler[k] ? 1.0 : 0.0);
  }
  g.add("id", "1", id);
  g.add("radius", "m", r);
  g.add("contacts", "1", n);
  g.add("rattler", "1", rat);
  report.tables["packing/grains"] = std::move(g);
}

}  // namespace gs::analysis
