// Section IV.B: the contact angle from the loading axis, its fold, the histograms of Figs. 7-8
// and the fits of Eqs. (2) and (3) on contact sets with a known orientation law.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analyzer/network.hpp"
#include "analyzer/orientation.hpp"

namespace gs::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

double value(const Report& r, const std::string& name) { return r.scalars.at("orientation").at(name).value; }
double error(const Report& r, const std::string& name) { return r.scalars.at("orientation").at(name).error; }

// A peak made of isolated pairs: pair k has its contact at angle phi_k from +y (towards +x),
// length l_k; `flip` stores it the other way round (i <-> j, n -> -n), as a simulator may.
struct PairSet {
  Peak peak;
  explicit PairSet(double rav) {
    peak.width = 1e9;
    peak.y_bottom = -10;
    peak.y_top = 10;
    peak.mean_radius = rav;
  }
  void add(double phi, double length, double fn, double ft, bool flip) {
    Peak& p = peak;
    const double x0 = 10.0 * static_cast<double>(p.x.size());
    const double nx = std::sin(phi), ny = std::cos(phi);
    // Grain a at the origin of the pair, b at a + l n; contact stored as (i = b, j = a).
    p.x.insert(p.x.end(), {x0, x0 + length * nx});
    p.y.insert(p.y.end(), {0.0, length * ny});
    p.radius.insert(p.radius.end(), {0.5 * length, 0.5 * length});
    p.id.insert(p.id.end(), {static_cast<std::int64_t>(p.id.size()), static_cast<std::int64_t>(p.id.size() + 1)});
    const auto a = static_cast<std::int64_t>(p.x.size() - 2), b = a + 1;
    const double s = flip ? -1.0 : 1.0;
    p.ci.push_back(flip ? a : b);
    p.cj.push_back(flip ? b : a);
    p.branch_x.push_back(s * length * nx);
    p.branch_y.push_back(s * length * ny);
    p.normal_x.push_back(s * nx);
    p.normal_y.push_back(s * ny);
    p.normal_force.push_back(fn);
    // Ft is the force on i along t(n) = (-n_y, n_x); relabelling i <-> j gives
    // F_j . t(-n) = (-F_i) . (-t(n)): the same number, so a flipped pair stores the same ft.
    p.tangential_force.push_back(ft);
    p.overlap.push_back(0);
  }
};

TEST(Orientation, OppositeNormalsFoldToOneAngleFromTheLoadingAxis) {
  // phi = atan2(n_x, n_y): 0 along y, +90 deg along +x, folded into (-90, 90] deg.
  EXPECT_DOUBLE_EQ(folded_angle(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(folded_angle(0, -1), 0.0);
  EXPECT_DOUBLE_EQ(folded_angle(1, 0), 90 * kDeg);
  EXPECT_DOUBLE_EQ(folded_angle(-1, 0), 90 * kDeg);   // -90 deg is the same line as +90 deg
  for (const double deg : {-89.0, -60.0, -30.0, 0.5, 30.0, 60.0, 89.0}) {
    const double nx = std::sin(deg * kDeg), ny = std::cos(deg * kDeg);
    EXPECT_NEAR(folded_angle(nx, ny), deg * kDeg, 1e-12);
    EXPECT_NEAR(folded_angle(-nx, -ny), deg * kDeg, 1e-12);
  }
  // (sin 120, cos 120) is the line at 120 - 180 = -60 deg.
  EXPECT_NEAR(folded_angle(std::sin(120 * kDeg), std::cos(120 * kDeg)), -60 * kDeg, 1e-12);
}

TEST(Orientation, BinsCoverHalfATurnWithNinetyDegreesInTheFirstBin) {
  // 18 bins of 10 deg centred at -85, ..., 85; phi = +90 deg goes with -90 deg into bin 0.
  const OrientationHistogram h = orientation_histogram({90 * kDeg, -89 * kDeg, 0.0, 89.9 * kDeg},
                                                      {1, 3, 2, 4}, {0, 0, 0, 0});
  ASSERT_EQ(h.centre_deg.size(), 18u);
  EXPECT_DOUBLE_EQ(h.centre_deg.front(), -85.0);
  EXPECT_DOUBLE_EQ(h.centre_deg.back(), 85.0);
  EXPECT_EQ(h.count[0], 2);
  EXPECT_DOUBLE_EQ(h.fn[0], 2.0);
  EXPECT_EQ(h.count[9], 1);
  EXPECT_EQ(h.count[17], 1);
  EXPECT_TRUE(std::isnan(h.fn[5]));   // empty bin
}

TEST(Orientation, KnownNormalLawIsRecoveredFromContactsWithinErrors) {
  // 3600 contacts equally spaced in phi (half stored flipped), Fn = 1 + a cos(2 (phi - phi0)) with
  // a = 0.5, phi0 = 15 deg, times deterministic noise of 2%. <Fn> = 1 (the cosine averages out).
  // A bin of half-width h averages cos(2(phi - phi0)) to cos(2(c - phi0)) sin(2h)/(2h), so the
  // histogram's amplitude is a sin(2h)/(2h) = 0.5 * 0.994931 for h = 5 deg; p and phi0 are kept.
  PairSet s(1.0);
  const double a = 0.5, phi0 = 15 * kDeg;
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    const double phi = -kPi / 2 + (k + 0.5) * kPi / n;
    const double jitter = 1 + 0.02 * std::sin(91.7 * k);
    s.add(phi, k % 3 == 0 ? 2.4 : 1.8, (1 + a * std::cos(2 * (phi - phi0))) * jitter, 0.0, k % 2 == 1);
  }
  Report r;
  add_orientation(s.peak, r);
  const double h = 5 * kDeg, a_bin = a * std::sin(2 * h) / (2 * h);
  for (const std::string c : {"all", "long", "short"}) {
    EXPECT_NEAR(value(r, c + "_a_n"), a_bin, 3 * error(r, c + "_a_n") + 1e-4) << c;
    EXPECT_NEAR(value(r, c + "_p_n"), 2.0, 3 * error(r, c + "_p_n") + 1e-4) << c;
    EXPECT_NEAR(value(r, c + "_phi_n"), 15.0, 3 * error(r, c + "_phi_n") + 1e-3) << c;
    EXPECT_NEAR(value(r, c + "_m_n"), 1.0, 0.01) << c;
    EXPECT_NEAR(value(r, c + "_a_n_p2"), a_bin, 0.01) << c;
    EXPECT_LT(error(r, c + "_a_n"), 0.01) << c;
  }
  EXPECT_DOUBLE_EQ(value(r, "all_contacts"), n);
  EXPECT_DOUBLE_EQ(value(r, "long_contacts"), n / 3);
  EXPECT_DOUBLE_EQ(value(r, "all_bins_fitted"), 18);
  ASSERT_TRUE(r.tables.count("orientation/long_fit"));
  EXPECT_EQ(r.tables.at("orientation/long_fit").rows(), 361u);
}

TEST(Orientation, AffineFrictionGivesPositiveTangentialAmplitudeAtZeroPhase) {
  // Vertical compression with lateral expansion: grain i moves relative to j by
  // v = (e_x b_x, -e_y b_y) (b = branch). The friction on i opposes the tangential slip:
  // Ft = -k_t v . t with t = (-n_y, n_x), so Ft = k_t l (e_x + e_y) sin(phi) cos(phi)
  // = (k_t l (e_x + e_y) / 2) sin(2 phi): Eq. (3) with a_t > 0, p_t = 2, phi_t = 0 whichever grain
  // of a pair is stored as i (b, n and t all flip, v flips: Ft is unchanged).
  PairSet s(1.0);
  const double ex = 0.3, ey = 1.0, kt = 0.2;
  const int n = 1800;
  for (int k = 0; k < n; ++k) {
    const double phi = -kPi / 2 + (k + 0.5) * kPi / n;
    const bool flip = (k * 7) % 3 == 0;
    const double sg = flip ? -1 : 1;
    const double bx = sg * 2 * std::sin(phi), by = sg * 2 * std::cos(phi);
    const double nx = bx / 2, ny = by / 2;
    const double vx = ex * bx, vy = -ey * by;
    const double ft = -kt * (vx * -ny + vy * nx);
    s.add(phi, 2.0, 1.0, ft, flip);
  }
  Report r;
  add_orientation(s.peak, r);
  // Amplitude kt l (ex + ey)/2 = 0.26, times the bin factor sin(10 deg)/(10 deg).
  const double a_bin = kt * 2 * (ex + ey) / 2 * std::sin(10 * kDeg) / (10 * kDeg);
  EXPECT_NEAR(value(r, "all_a_t"), a_bin, 1e-6);
  EXPECT_NEAR(value(r, "all_p_t"), 2.0, 1e-6);
  EXPECT_NEAR(value(r, "all_phi_t"), 0.0, 1e-4);
  EXPECT_NEAR(value(r, "all_a_t_p2"), a_bin, 1e-6);
  // And Ft takes both signs with equal amplitude (the paper's Fig. 8 remark).
  const Table& t = r.tables.at("orientation/all");
  EXPECT_NEAR(t.columns[3].front(), -t.columns[3].back(), 1e-12);
}

TEST(Orientation, EmptyBinsAreLeftOutOfTheFits) {
  // Contacts only within (-60, 60) deg: 12 of 18 bins hold data and the fit uses those 12.
  PairSet s(1.0);
  for (int k = 0; k < 600; ++k) {
    const double phi = (-60 + (k + 0.5) * 0.2) * kDeg;
    s.add(phi, 1.9, 1 + 0.3 * std::cos(2 * phi), 0.1 * std::sin(2 * phi), false);
  }
  Report r;
  add_orientation(s.peak, r);
  EXPECT_DOUBLE_EQ(value(r, "all_bins_fitted"), 12);
  // <Fn> = 1 + 0.3 <cos 2phi> over (-60, 60) = 1 + 0.3 sin(120 deg)/(120 deg in rad) = 1.124;
  // the p = 2 fit still finds the privileged direction 0 deg.
  EXPECT_NEAR(value(r, "all_phi_n_p2"), 0.0, 1e-6);
  const double mean = 1 + 0.3 * std::sin(120 * kDeg) / (120 * kDeg);
  EXPECT_NEAR(value(r, "all_a_n_p2") * mean, 0.3 * std::sin(10 * kDeg) / (10 * kDeg), 1e-3);
}

}  // namespace
}  // namespace gs::analysis
