// Section IV.A: long/short and strong/weak splits, <Fn>_l (Fig. 3), force distributions.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "analyzer/network.hpp"

namespace gs::analysis {
namespace {

// A box periodic in x (period width) between walls at y_bottom and y_top.
Peak make_box(double width, double y_bottom, double y_top, double rav) {
  Peak p;
  p.width = width;
  p.y_bottom = y_bottom;
  p.y_top = y_top;
  p.mean_radius = rav;
  return p;
}
std::size_t add_grain(Peak& p, double x, double y, double r) {
  p.id.push_back(static_cast<std::int64_t>(p.x.size()));
  p.x.push_back(x);
  p.y.push_back(y);
  p.radius.push_back(r);
  return p.x.size() - 1;
}
// Contact i-j with branch = x_i - x_j (minimum image in x), normal from j to i.
void add_contact(Peak& p, std::size_t i, std::size_t j, double fn, double ft = 0) {
  double bx = p.x[i] - p.x[j];
  bx -= p.width * std::round(bx / p.width);
  const double by = p.y[i] - p.y[j], l = std::hypot(bx, by);
  p.ci.push_back(static_cast<std::int64_t>(i));
  p.cj.push_back(static_cast<std::int64_t>(j));
  p.branch_x.push_back(bx);
  p.branch_y.push_back(by);
  p.normal_x.push_back(bx / l);
  p.normal_y.push_back(by / l);
  p.normal_force.push_back(fn);
  p.tangential_force.push_back(ft);
  p.overlap.push_back(p.radius[i] + p.radius[j] - l);
}
double value(const Report& r, const std::string& sec, const std::string& name) {
  return r.scalars.at(sec).at(name).value;
}

TEST(Network, LongShortAndStrongWeakFractionsOfAHandMadeSet) {
  // Rav = 1, four vertical contacts of length l = 2.5, 2.1, 2.0, 1.8 with Fn = 4, 3, 2, 1:
  // <Fn> = 2.5; long (l > 2): the first two (l = 2.0 is short: the threshold is l <= 2 Rav);
  // strong (Fn > 2.5): the first two too. Fractions: contacts 2/4; load (4 + 3)/10 = 0.7.
  Peak p = make_box(100, 0, 100, 1.0);
  const double ls[] = {2.5, 2.1, 2.0, 1.8}, fs[] = {4, 3, 2, 1};
  for (int k = 0; k < 4; ++k) {
    const auto a = add_grain(p, 10.0 * k + 5, 10, 1.25);
    const auto b = add_grain(p, 10.0 * k + 5, 10 + ls[k], 1.25);
    add_contact(p, b, a, fs[k]);
  }
  const ContactClasses c = classify_contacts(p);
  EXPECT_DOUBLE_EQ(c.mean_normal_force, 2.5);
  EXPECT_EQ(c.is_long, (std::vector<char>{1, 1, 0, 0}));
  EXPECT_EQ(c.is_strong, (std::vector<char>{1, 1, 0, 0}));
  Report r;
  add_network(p, r);
  EXPECT_DOUBLE_EQ(value(r, "network", "long_fraction"), 0.5);
  EXPECT_DOUBLE_EQ(value(r, "network", "short_fraction"), 0.5);
  EXPECT_DOUBLE_EQ(value(r, "network", "long_load_fraction"), 0.7);
  EXPECT_DOUBLE_EQ(value(r, "network", "short_load_fraction"), 0.3);
  EXPECT_DOUBLE_EQ(value(r, "network", "strong_fraction"), 0.5);
  EXPECT_DOUBLE_EQ(value(r, "network", "strong_load_fraction"), 0.7);
  EXPECT_DOUBLE_EQ(value(r, "network", "strong_among_long"), 1.0);
  EXPECT_DOUBLE_EQ(value(r, "network", "long_among_strong"), 1.0);
  // <Fn>_long / <Fn> = 3.5 / 2.5, <Fn>_short / <Fn> = 1.5 / 2.5.
  EXPECT_DOUBLE_EQ(value(r, "network", "mean_fn_long"), 1.4);
  EXPECT_DOUBLE_EQ(value(r, "network", "mean_fn_short"), 0.6);
}

TEST(Network, AffineMonodisperseLatticeHasLinearForceLengthLawVanishingAtTwoRav) {
  // Monodisperse triangular lattice (R = 1) compressed and jiggled so every bond is shorter than
  // 2R: with the linear contact law Fn = k (2R - l) (the affine regime of Fig. 3) the mean of each
  // bin is exactly k (2R - 2R <l/2R>_bin) (the mean of a linear function), and the per-contact
  // line Fn/<Fn> = c0 + c1 l/2R meets zero at l/2R = 1 with slope -2Rk/<Fn>.
  const double r = 1.0, k = 1e6;
  const int cols = 16, rows = 12;
  const double dx = 2 * r * 0.97, dy = 2 * r * 0.95 * std::sqrt(3.0) / 2;
  Peak p = make_box(cols * dx, 0, rows * dy + 2 * r, r);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double jig = 0.01 * r * std::sin(12.9898 * (i + 31 * j));   // deterministic disorder
      add_grain(p, (i + 0.5 * (j % 2)) * dx + jig, r + j * dy + 0.7 * jig, r);
    }
  auto row = [&](int i, int j) { return static_cast<std::size_t>(j * cols + ((i % cols) + cols) % cols); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      // Right neighbour (across the periodic boundary for the last column) and the two above.
      std::vector<std::size_t> nb = {row(i + 1, j)};
      if (j + 1 < rows) {
        nb.push_back(row(i + (j % 2), j + 1));
        nb.push_back(row(i + (j % 2) - 1, j + 1));
      }
      for (const std::size_t b : nb) {
        const std::size_t a = row(i, j);
        double bx = p.x[b] - p.x[a];
        bx -= p.width * std::round(bx / p.width);
        const double l = std::hypot(bx, p.y[b] - p.y[a]);
        ASSERT_LT(l, 2 * r);
        add_contact(p, b, a, k * (2 * r - l));
      }
    }
  const ContactClasses c = classify_contacts(p);
  std::vector<double> lr, fr;
  for (std::size_t q = 0; q < p.contacts(); ++q) {
    lr.push_back(c.length[q] / (2 * r));
    fr.push_back(p.normal_force[q] / c.mean_normal_force);
  }
  const LengthBins b = fn_by_length(lr, fr, 10);
  int filled = 0;
  for (std::size_t q = 0; q < b.centre.size(); ++q) {
    if (b.count[q] == 0) continue;
    ++filled;
    EXPECT_NEAR(b.mean_fn[q], k * 2 * r * (1 - b.mean_length[q]) / c.mean_normal_force, 1e-9);
  }
  EXPECT_GE(filled, 5);
  Report rep;
  add_network(p, rep);
  EXPECT_NEAR(value(rep, "network", "fn_zero_length"), 1.0, 1e-9);
  EXPECT_NEAR(value(rep, "network", "fn_length_slope"), -2 * r * k / c.mean_normal_force, 1e-6);
  EXPECT_DOUBLE_EQ(value(rep, "network", "long_fraction"), 0.0);   // all contacts short, as in Fig. 3
  // Aligned on l/2Rav = 1, every bin is left of it here: 20 bins, or 21 when shifted.
  const Table& t = rep.tables.at("network/fn_by_length");
  EXPECT_GE(t.rows(), 20u);
  EXPECT_LE(t.rows(), 21u);
  EXPECT_LE(t.columns[0].back() + 0.5 * (t.columns[0][1] - t.columns[0][0]), 1.0 + 1e-12);
}

TEST(Network, LengthBinsAlignedOnTwoRavNeverMixLongAndShort) {
  // l/2Rav = 0.93 ... 1.07 in steps of 0.01 (15 contacts) in 4 bins aligned on 1: width 0.035,
  // edges ... 0.93, 0.965, 1.0, 1.035, 1.07; the contact at exactly 1 (short) is in the bin that
  // ends at 1 (right-closed bins), so the bins below 1 hold 8 contacts and those above 7.
  std::vector<double> l, f;
  for (int k = 0; k <= 14; ++k) {
    l.push_back((93 + k) / 100.0);   // exact 1.0 at k = 7
    f.push_back(1.0);
  }
  const LengthBins b = fn_by_length(l, f, 4, 1.0);
  double below = 0, above = 0;
  for (std::size_t q = 0; q < b.centre.size(); ++q) {
    (b.centre[q] < 1 ? below : above) += b.count[q];
    if (b.count[q] > 0) {
      EXPECT_EQ(b.mean_length[q] > 1, b.centre[q] > 1);
    }
  }
  EXPECT_DOUBLE_EQ(below, 8);
  EXPECT_DOUBLE_EQ(above, 7);
}

TEST(Network, ForceDistributionIsANormalisedDensity) {
  // sum(density) * bin width = 1 whatever the data; counts add up to the contacts.
  std::vector<double> f;
  for (int k = 0; k < 1000; ++k) f.push_back(-std::log(1 - (k + 0.5) / 1000.0));
  for (const double w : {0.05, 0.1, 0.37}) {
    const ForceDistribution d = force_distribution(f, w);
    const double s = std::accumulate(d.density.begin(), d.density.end(), 0.0) * w;
    EXPECT_NEAR(s, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(std::accumulate(d.count.begin(), d.count.end(), 0.0), 1000.0);
    EXPECT_GE(d.centre.back() + w / 2, *std::max_element(f.begin(), f.end()));
  }
}

TEST(Network, ExponentialForcesGiveTailExponentOne) {
  // Fn quantiles of P(f) = exp(-f) (mean 1): the tail fit over f > 1 returns beta = 1 (the
  // binned density of an exponential is exactly exponential in the bin centre, up to the factor
  // sinh(w/2)/(w/2) which does not change the slope; quantile midpoints make it near exact).
  const int n = 20000;
  Peak p = make_box(1e6, -10, 10, 1.0);
  for (int k = 0; k < n; ++k) {
    const auto a = add_grain(p, 3.0 * k, 0, 1);
    const auto b = add_grain(p, 3.0 * k, 2, 1);
    add_contact(p, b, a, -std::log(1 - (k + 0.5) / n));
  }
  Report r;
  add_network(p, r);
  EXPECT_NEAR(value(r, "forces", "tail_beta"), 1.0, 0.03);
  const Table& t = r.tables.at("forces/distribution");
  double s = 0;
  for (const double v : t.columns[1]) s += v * 0.1;
  EXPECT_NEAR(s, 1.0, 1e-9);
}

TEST(Network, ContactTableDrawsPeriodicCrossingsFromTheBranchVector) {
  // Grains at x = 0.5 and x = 9.5 in a box of width 10 touch across the boundary: the branch
  // x_i - x_j is +1 (minimum image), not -9, and x_j + branch_x - x_i = width.
  Peak p = make_box(10, 0, 10, 0.5);
  const auto a = add_grain(p, 9.5, 5, 0.55), b = add_grain(p, 0.5, 5, 0.55);
  add_contact(p, b, a, 1.0);
  Report r;
  add_network(p, r);
  const Table& t = r.tables.at("network/contacts");
  auto col = [&](const std::string& n) {
    return t.columns[std::find(t.names.begin(), t.names.end(), n) - t.names.begin()][0];
  };
  EXPECT_DOUBLE_EQ(col("branch_x"), 1.0);
  EXPECT_DOUBLE_EQ(col("x_j") + col("branch_x") - col("x_i"), 10.0);
  EXPECT_DOUBLE_EQ(col("is_long"), 0.0);        // l = 1 = 2 Rav: short
  EXPECT_DOUBLE_EQ(col("phi_deg"), 90.0);      // horizontal contact
}

TEST(Network, NonPositiveMeanRadiusIsRejected) {
  Peak p = make_box(10, 0, 10, 0.0);
  EXPECT_THROW(classify_contacts(p), std::invalid_argument);
}

}  // namespace
}  // namespace gs::analysis
