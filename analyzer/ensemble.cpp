#include "analyzer/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "analyzer/fit.hpp"

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double scalar(const Report& r, const std::string& section, const std::string& name) {
  const Scalar* s = r.find_scalar(section, name);
  return s ? s->value : kNaN;
}

// (delta, mu) of a run, rounded so that 0.3 from two runs' configurations is one key.
using Key = std::pair<double, double>;
double rounded(double v) { return std::round(v * 1e9) / 1e9; }
Key key_of(const Report& r) {
  return {rounded(scalar(r, "run", "polydispersity")), rounded(scalar(r, "run", "friction"))};
}

// Count-weighted pooling of binned means over runs, with the run-to-run standard error.
struct Pool {
  double sum = 0, count = 0;
  std::vector<double> per_run;  // each run's bin mean
  void add(double mean, double n) {
    if (!(n > 0) || !std::isfinite(mean)) return;
    sum += mean * n;
    count += n;
    per_run.push_back(mean);
  }
  double value() const { return count > 0 ? sum / count : kNaN; }
};

// Runs among `members` that finished at the limit cycle; NaN when no member's flag is known,
// so that an ensemble of runs without journals does not claim that none became stationary.
double stationary_count(const std::vector<RunAnalysis>& runs, const std::vector<std::size_t>& members) {
  double known = 0, yes = 0;
  for (const std::size_t r : members)
    if (runs[r].stationary) ++known, yes += *runs[r].stationary ? 1 : 0;
  return known > 0 ? yes : kNaN;
}

}  // namespace

Stats stats(const std::vector<double>& values) {
  Stats s;
  double sum = 0;
  for (const double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0;
  for (const double v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(s.n - 1));
  s.sem = s.std / std::sqrt(static_cast<double>(s.n));
  return s;
}

double k_at_stress(const Report& r, double stress) {
  const auto* cyc = r.find_column("modulus/curves", "cycle");
  const auto* br = r.find_column("modulus/curves", "branch");
  const auto* sig = r.find_column("modulus/curves", "sigma_yy");
  const auto* k = r.find_column("modulus/curves", "K");
  const double analysed = scalar(r, "modulus", "cycle");
  if (!cyc || !br || !sig || !k || !std::isfinite(stress)) return kNaN;
  std::vector<std::pair<double, double>> branch;  // (sigma, K) in sample order
  for (std::size_t i = 0; i < cyc->size(); ++i)
    if ((*cyc)[i] == analysed && (*br)[i] == 1) branch.emplace_back((*sig)[i], (*k)[i]);
  for (std::size_t i = 0; i + 1 < branch.size(); ++i) {
    const auto [s0, k0] = branch[i];
    const auto [s1, k1] = branch[i + 1];
    if (s0 <= stress && stress <= s1 && s1 > s0) return k0 + (k1 - k0) * (stress - s0) / (s1 - s0);
  }
  return kNaN;
}

const std::vector<Quantity>& ensemble_quantities() {
  static const std::vector<Quantity> q = {
      {"K_peak", "modulus", "K_peak"},
      {"K_peak_unloading", "modulus", "K_peak_unloading"},
      {"K_2d_peak", "modulus", "K_2d_peak"},
      {"K_at_stress", "", ""},  // computed: k_at_stress
      {"alpha", "modulus", "alpha"},
      {"sigma_yy_peak", "modulus", "sigma_yy_peak"},
      {"Z", "packing", "Z"},
      {"Z_without_rattlers", "packing", "Z_without_rattlers"},
      {"rattler_fraction", "packing", "rattler_fraction"},
      {"porosity", "packing", "porosity"},
      {"xi_av_over_Rav", "packing", "xi_av_over_Rav"},
      {"limit_cycle", "hysteresis", "limit_cycle"},
      {"cycles", "hysteresis", "cycles"},
      {"last_loop_distance", "hysteresis", "last_loop_distance"},
      {"last_loop_area", "hysteresis", "last_loop_area"},
      {"long_fraction", "network", "long_fraction"},
      {"long_load_fraction", "network", "long_load_fraction"},
      {"long_among_strong", "network", "long_among_strong"},
      {"mean_fn_long", "network", "mean_fn_long"},
      {"mean_fn_short", "network", "mean_fn_short"},
      {"fn_length_slope", "network", "fn_length_slope"},
      {"all_a_n", "orientation", "all_a_n"},
      {"all_a_t", "orientation", "all_a_t"},
      {"long_a_n", "orientation", "long_a_n"},
      {"long_a_t", "orientation", "long_a_t"},
      {"short_a_n", "orientation", "short_a_n"},
      {"short_a_t", "orientation", "short_a_t"},
      {"long_p_n", "orientation", "long_p_n"},
      {"long_p_t", "orientation", "long_p_t"},
      {"short_p_n", "orientation", "short_p_n"},
      {"short_p_t", "orientation", "short_p_t"},
      {"all_p_n", "orientation", "all_p_n"},
      {"all_p_t", "orientation", "all_p_t"},
      {"long_a_n_p2", "orientation", "long_a_n_p2"},
      {"long_a_t_p2", "orientation", "long_a_t_p2"},
      {"short_a_n_p2", "orientation", "short_a_n_p2"},
      {"short_a_t_p2", "orientation", "short_a_t_p2"},
      {"short_spans_y", "clusters", "short_spans_y"},
      {"short_largest_fraction_network", "clusters", "short_largest_fraction_network"},
      {"short_clusters", "clusters", "short_clusters"},
      {"long_spans_y", "clusters", "long_spans_y"},
  };
  return q;
}

namespace {

// Runs grouped by (delta, mu): the row indices of each point's runs, in the runs' order.
using Groups = std::map<Key, std::vector<std::size_t>>;
// values[r][q]: quantity q (ensemble_quantities()) of run r.
using Values = std::vector<std::vector<double>>;

// The stress of K_at_stress: the one asked for, else half the smallest peak sigma_yy, so that
// every run's loading branch reaches it.
double resolve_k_stress(const std::vector<RunAnalysis>& runs, double asked) {
  if (std::isfinite(asked)) return asked;
  double smallest = kNaN;
  for (const RunAnalysis& r : runs) {
    const double p = scalar(r.report, "modulus", "sigma_yy_peak");
    if (std::isfinite(p) && !(p >= smallest)) smallest = p;
  }
  return 0.5 * smallest;
}

// The unit of a quantity as the first run that has its scalar states it.
std::string quantity_unit(const std::vector<RunAnalysis>& runs, const Quantity& q) {
  if (!q.section[0]) return "Pa";  // K_at_stress
  for (const RunAnalysis& r : runs) {
    const auto a = r.report.scalars.find(q.section);
    if (a == r.report.scalars.end()) continue;
    const auto b = a->second.find(q.scalar);
    if (b != a->second.end()) return b->second.unit;
  }
  return "1";
}

Values quantity_values(const std::vector<RunAnalysis>& runs, double k_stress) {
  const auto& quantities = ensemble_quantities();
  Values values(runs.size(), std::vector<double>(quantities.size(), kNaN));
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t q = 0; q < quantities.size(); ++q)
      values[r][q] = quantities[q].section[0] ? scalar(runs[r].report, quantities[q].section, quantities[q].scalar)
                                              : k_at_stress(runs[r].report, k_stress);
  return values;
}

Groups group_by_point(const std::vector<RunAnalysis>& runs) {
  Groups groups;
  for (std::size_t r = 0; r < runs.size(); ++r) groups[key_of(runs[r].report)].push_back(r);
  return groups;
}

Table runs_table(const std::vector<RunAnalysis>& runs, const Values& values) {
  const auto& quantities = ensemble_quantities();
  Table t;
  t.description = "one row per run: its (delta, mu), whether it finished at the limit cycle (stationary 1/0, NaN "
                  "unknown) and the ensemble quantities";
  std::vector<double> idx, delta, mu;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    idx.push_back(static_cast<double>(r));
    delta.push_back(key_of(runs[r].report).first);
    mu.push_back(key_of(runs[r].report).second);
  }
  t.add("run", "1", idx);
  t.add("delta", "1", delta);
  t.add("mu", "1", mu);
  std::vector<double> flag;
  for (const RunAnalysis& r : runs) flag.push_back(r.stationary ? (*r.stationary ? 1.0 : 0.0) : kNaN);
  t.add("stationary", "1", flag);
  for (std::size_t q = 0; q < quantities.size(); ++q) {
    std::vector<double> c;
    for (std::size_t r = 0; r < runs.size(); ++r) c.push_back(values[r][q]);
    t.add(quantities[q].name, quantity_unit(runs, quantities[q]), c);
  }
  return t;
}

Table points_table(const std::vector<RunAnalysis>& runs, const Groups& groups, const Values& values) {
  const auto& quantities = ensemble_quantities();
  Table t;
  t.description = "one row per (delta, mu): number of runs, how many of them finished at the limit cycle "
                  "(runs_stationary), and per quantity the mean over the runs, the sample standard deviation and the "
                  "standard error of the mean (std / sqrt(runs))";
  std::vector<double> delta, mu, n, n_stationary;
  std::vector<std::vector<double>> mean(quantities.size()), sd(quantities.size()), sem(quantities.size());
  for (const auto& [key, members] : groups) {
    delta.push_back(key.first);
    mu.push_back(key.second);
    n.push_back(static_cast<double>(members.size()));
    n_stationary.push_back(stationary_count(runs, members));
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      std::vector<double> v;
      for (const std::size_t r : members) v.push_back(values[r][q]);
      const Stats s = stats(v);
      mean[q].push_back(s.mean);
      sd[q].push_back(s.std);
      sem[q].push_back(s.sem);
    }
  }
  t.add("delta", "1", delta);
  t.add("mu", "1", mu);
  t.add("runs", "1", n);
  t.add("runs_stationary", "1", n_stationary);
  for (std::size_t q = 0; q < quantities.size(); ++q) {
    const std::string u = quantity_unit(runs, quantities[q]);
    t.add(std::string(quantities[q].name) + "_mean", u, mean[q]);
    t.add(std::string(quantities[q].name) + "_std", u, sd[q]);
    t.add(std::string(quantities[q].name) + "_sem", u, sem[q]);
  }
  return t;
}

// The slope of quantity q over the runs: against delta for each mu, or (against_mu) against mu
// for each delta. Each run is one point, so the packing-to-packing scatter is in the
// residuals and hence in the slope's standard error, even with one packing per point.
Table trend_table(const std::vector<RunAnalysis>& runs, const Values& values, std::size_t q, bool against_mu) {
  const Quantity& quantity = ensemble_quantities()[q];
  std::map<double, std::pair<std::vector<double>, std::vector<double>>> lines;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Key k = key_of(runs[r].report);
    if (!std::isfinite(values[r][q])) continue;
    auto& [x, y] = lines[against_mu ? k.first : k.second];
    x.push_back(against_mu ? k.second : k.first);
    y.push_back(values[r][q]);
  }
  Table t;
  t.description = std::string("least-squares slope of ") + quantity.name + " against " +
                  (against_mu ? "mu, per delta" : "delta, per mu") + " over the runs, with its standard error";
  std::vector<double> fixed, slope, slope_se, intercept, n, xs;
  for (const auto& [f, xy] : lines) {
    std::set<double> distinct(xy.first.begin(), xy.first.end());
    if (distinct.size() < 2) continue;
    const LineFit fit = fit_line(xy.first, xy.second);
    fixed.push_back(f);
    slope.push_back(fit.c1);
    slope_se.push_back(xy.first.size() > 2 ? fit.c1_error : kNaN);
    intercept.push_back(fit.c0);
    n.push_back(static_cast<double>(xy.first.size()));
    xs.push_back(static_cast<double>(distinct.size()));
  }
  t.add(against_mu ? "delta" : "mu", "1", fixed);
  const std::string u = quantity_unit(runs, quantity);
  t.add("slope", u, slope);
  t.add("slope_error", u, slope_se);
  t.add("intercept", u, intercept);
  t.add("runs", "1", n);
  t.add("distinct_x", "1", xs);
  return t;
}

// ensemble/trend_delta/Q and ensemble/trend_mu/Q for the quantities whose trends the figures
// and the reproduction discuss.
void add_trend_tables(const std::vector<RunAnalysis>& runs, const Values& values, Report& out) {
  const auto& quantities = ensemble_quantities();
  for (const char* qn : {"K_peak", "K_at_stress", "K_peak_unloading", "Z", "porosity", "xi_av_over_Rav", "long_a_n",
                         "long_a_t", "short_a_n", "short_a_t", "alpha"}) {
    std::size_t q = 0;
    while (std::string(quantities[q].name) != qn) ++q;
    out.tables[std::string("ensemble/trend_delta/") + qn] = trend_table(runs, values, q, false);
    out.tables[std::string("ensemble/trend_mu/") + qn] = trend_table(runs, values, q, true);
  }
}

// Fig. 3: <Fn>_l / <Fn> on common bins of l / 2Rav of width w (each run's bins placed by their
// mean l).
Table fn_by_length_table(const std::vector<RunAnalysis>& runs, const Groups& groups, double w) {
  Table t;
  t.description = "Fig. 3 per (delta, mu): <Fn>_l/<Fn> pooled over the runs (count-weighted) on common bins of l/2Rav, "
                  "with the standard error of the runs' bin means";
  std::vector<double> cd, cm, cl, cv, ce, cc, cr;
  for (const auto& [key, members] : groups) {
    std::map<long, Pool> bins;
    for (const std::size_t r : members) {
      const Report& rep = runs[r].report;
      const auto* l = rep.find_column("network/fn_by_length", "mean_l_over_2rav");
      const auto* f = rep.find_column("network/fn_by_length", "fn_over_mean");
      const auto* c = rep.find_column("network/fn_by_length", "count");
      if (!l || !f || !c) continue;
      std::map<long, std::pair<double, double>> mine;  // this run's sums per common bin
      for (std::size_t i = 0; i < l->size(); ++i) {
        if (!((*c)[i] > 0) || !std::isfinite((*l)[i])) continue;
        // Right-closed bins (b w, (b+1) w], as the run's own: l = 2 Rav stays in a short bin.
        const long b = static_cast<long>(std::ceil((*l)[i] / w - 1e-9)) - 1;
        mine[b].first += (*f)[i] * (*c)[i];
        mine[b].second += (*c)[i];
      }
      for (const auto& [b, sc] : mine) bins[b].add(sc.first / sc.second, sc.second);
    }
    for (const auto& [b, p] : bins) {
      cd.push_back(key.first);
      cm.push_back(key.second);
      cl.push_back((static_cast<double>(b) + 0.5) * w);
      cv.push_back(p.value());
      ce.push_back(stats(p.per_run).sem);
      cc.push_back(p.count);
      cr.push_back(static_cast<double>(p.per_run.size()));
    }
  }
  t.add("delta", "1", cd);
  t.add("mu", "1", cm);
  t.add("l_over_2rav", "1", cl);
  t.add("fn_over_mean", "1", cv);
  t.add("fn_over_mean_sem", "1", ce);
  t.add("contacts", "1", cc);
  t.add("runs", "1", cr);
  return t;
}

// Figs. 7-8: orientation histograms (the same bins in every run) pooled per (delta, mu).
Table orientation_table(const std::vector<RunAnalysis>& runs, const Groups& groups) {
  Table t;
  t.description = "Figs. 7-8 per (delta, mu) and class (1 long, 2 short): <Fn>_phi/<Fn> and <Ft>_phi/<Fn> pooled over "
                  "the runs (count-weighted), with the standard error of the runs' bin means";
  std::vector<double> cd, cm, ck, cp, fn, fne, ft, fte, cc, cr;
  for (const auto& [key, members] : groups)
    for (int cls = 1; cls <= 2; ++cls) {
      const std::string table = cls == 1 ? "orientation/long" : "orientation/short";
      std::map<double, std::pair<Pool, Pool>> bins;
      for (const std::size_t r : members) {
        const Report& rep = runs[r].report;
        const auto* phi = rep.find_column(table, "phi_deg");
        const auto* f = rep.find_column(table, "fn_over_mean");
        const auto* g = rep.find_column(table, "ft_over_mean");
        const auto* c = rep.find_column(table, "count");
        if (!phi || !f || !g || !c) continue;
        for (std::size_t i = 0; i < phi->size(); ++i) {
          auto& [pn, pt] = bins[rounded((*phi)[i])];
          pn.add((*f)[i], (*c)[i]);
          pt.add((*g)[i], (*c)[i]);
        }
      }
      for (const auto& [phi, pp] : bins) {
        cd.push_back(key.first);
        cm.push_back(key.second);
        ck.push_back(cls);
        cp.push_back(phi);
        fn.push_back(pp.first.value());
        fne.push_back(stats(pp.first.per_run).sem);
        ft.push_back(pp.second.value());
        fte.push_back(stats(pp.second.per_run).sem);
        cc.push_back(pp.first.count);
        cr.push_back(static_cast<double>(pp.first.per_run.size()));
      }
    }
  t.add("delta", "1", cd);
  t.add("mu", "1", cm);
  t.add("class", "1", ck);
  t.add("phi_deg", "deg", cp);
  t.add("fn_over_mean", "1", fn);
  t.add("fn_over_mean_sem", "1", fne);
  t.add("ft_over_mean", "1", ft);
  t.add("ft_over_mean_sem", "1", fte);
  t.add("contacts", "1", cc);
  t.add("runs", "1", cr);
  return t;
}

// Convergence of the hysteresis loops: per (delta, mu) and cycle, over the runs that have it.
Table convergence_table(const std::vector<RunAnalysis>& runs, const Groups& groups) {
  Table t;
  t.description = "convergence per (delta, mu) and cycle: loop distance (mean and standard error over the runs that "
                  "reached the cycle), loop area and peak sigma_yy (means)";
  std::vector<double> cd, cm, cy, dm, de, am, pm, cr;
  for (const auto& [key, members] : groups) {
    std::map<double, std::vector<std::vector<double>>> by_cycle;  // cycle -> [distance, area, peak] lists
    for (const std::size_t r : members) {
      const Report& rep = runs[r].report;
      const auto* c = rep.find_column("hysteresis/cycles", "cycle");
      const auto* d = rep.find_column("hysteresis/cycles", "loop_distance");
      const auto* a = rep.find_column("hysteresis/cycles", "loop_area");
      const auto* p = rep.find_column("hysteresis/cycles", "sigma_yy_peak");
      if (!c || !d || !a || !p) continue;
      for (std::size_t i = 0; i < c->size(); ++i) {
        auto& v = by_cycle[(*c)[i]];
        v.resize(3);
        v[0].push_back((*d)[i]);
        v[1].push_back((*a)[i]);
        v[2].push_back((*p)[i]);
      }
    }
    for (const auto& [cycle, v] : by_cycle) {
      const Stats d = stats(v[0]);
      cd.push_back(key.first);
      cm.push_back(key.second);
      cy.push_back(cycle);
      dm.push_back(d.mean);
      de.push_back(d.sem);
      am.push_back(stats(v[1]).mean);
      pm.push_back(stats(v[2]).mean);
      cr.push_back(static_cast<double>(v[1].size()));
    }
  }
  t.add("delta", "1", cd);
  t.add("mu", "1", cm);
  t.add("cycle", "1", cy);
  t.add("loop_distance_mean", "1", dm);
  t.add("loop_distance_sem", "1", de);
  t.add("loop_area_mean", "J/m^3", am);
  t.add("sigma_yy_peak_mean", "Pa", pm);
  t.add("runs", "1", cr);
  return t;
}

}  // namespace

Report aggregate(const std::vector<RunAnalysis>& runs, const EnsembleOptions& o) {
  const double k_stress = resolve_k_stress(runs, o.k_stress);
  const Values values = quantity_values(runs, k_stress);
  const Groups groups = group_by_point(runs);
  Report out;
  out.tables["ensemble/runs"] = runs_table(runs, values);
  out.tables["ensemble/points"] = points_table(runs, groups, values);
  add_trend_tables(runs, values, out);
  out.tables["ensemble/fn_by_length"] = fn_by_length_table(runs, groups, o.length_bin);
  out.tables["ensemble/orientation"] = orientation_table(runs, groups);
  out.tables["ensemble/convergence"] = convergence_table(runs, groups);
  out.scalar("ensemble", "runs", static_cast<double>(runs.size()), "1", "runs analysed");
  out.scalar("ensemble", "points", static_cast<double>(groups.size()), "1", "distinct (delta, mu)");
  out.scalar("ensemble", "k_stress", k_stress, "Pa",
             "sigma_yy at which K_at_stress is read on the loading branch of the analysed cycle");
  out.text("ensemble", "errors", "_std: sample standard deviation over the runs of a (delta, mu); _sem: standard error "
                                 "of the mean = std / sqrt(runs); figures show the standard error");
  return out;
}

}  // namespace gs::analysis
