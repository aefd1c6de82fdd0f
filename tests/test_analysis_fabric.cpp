// The contact-fabric tensor and its anisotropy a_c against sets with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analyzer/fabric.hpp"

namespace gs::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

// Normals n = (sin phi, cos phi) at angles phi from +y.
void normals(const std::vector<double>& phi, std::vector<double>& nx, std::vector<double>& ny) {
  nx.clear();
  ny.clear();
  for (const double p : phi) {
    nx.push_back(std::sin(p));
    ny.push_back(std::cos(p));
  }
}

TEST(Fabric, EquallySpacedContactsAreIsotropic) {
  // N angles k pi / N: sum exp(2 i phi_k) = sum exp(2 pi i k / N) = 0 for N >= 2, so
  // F = I/2 and a_c = 0.
  for (const int n : {2, 3, 12, 101}) {
    std::vector<double> phi, nx, ny;
    for (int k = 0; k < n; ++k) phi.push_back(k * kPi / n);
    normals(phi, nx, ny);
    const Fabric f = fabric_tensor(nx, ny);
    EXPECT_NEAR(f.a_c, 0.0, 1e-12) << n;
    EXPECT_NEAR(f.xx, 0.5, 1e-12);
    EXPECT_NEAR(f.yy, 0.5, 1e-12);
    EXPECT_NEAR(f.xy, 0.0, 1e-12);
  }
}

TEST(Fabric, ThreeVerticalContactsAndOneHorizontalGiveUnitAnisotropy) {
  // F_yy = 3/4, F_xx = 1/4: a_c = 2 (3/4 - 1/4) = 1, major direction along y (phi_c = 0).
  const Fabric f = fabric_tensor({0, 0, 0, 1}, {1, -1, 1, 0});
  EXPECT_DOUBLE_EQ(f.yy, 0.75);
  EXPECT_DOUBLE_EQ(f.xx, 0.25);
  EXPECT_DOUBLE_EQ(f.a_c, 1.0);
  EXPECT_DOUBLE_EQ(f.phi_c, 0.0);
  EXPECT_EQ(f.contacts, 4u);
}

TEST(Fabric, RothenburgBathurstDensityGivesItsAnisotropyAndDirection) {
  // Contacts at the quantiles of P(phi) = (1 + a cos 2(phi - phi_c)) / pi on (-90, 90] deg with
  // a = 0.4, phi_c = 20 deg: <cos 2(phi - phi_c)> = a/2, so lambda_1 - lambda_2 = a/2 and a_c = a.
  const double a = 0.4, pc = 20 * kDeg;
  auto cdf = [&](double p) {
    return (p + kPi / 2 + 0.5 * a * (std::sin(2 * (p - pc)) - std::sin(2 * (-kPi / 2 - pc)))) / kPi;
  };
  std::vector<double> phi, nx, ny;
  const int n = 3600;
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;
    double lo = -kPi / 2, hi = kPi / 2;   // bisection: the CDF is increasing for a < 1
    for (int it = 0; it < 60; ++it) (cdf(0.5 * (lo + hi)) < u ? lo : hi) = 0.5 * (lo + hi);
    phi.push_back(0.5 * (lo + hi));
  }
  normals(phi, nx, ny);
  const Fabric f = fabric_tensor(nx, ny);
  EXPECT_NEAR(f.a_c, a, 1e-4);
  EXPECT_NEAR(f.phi_c, pc, 1e-4);
  // The rose of the same set follows 1 + a cos 2(phi - phi_c), attenuated by the bin average
  // sin(2h)/(2h) (h = 5 deg half-width), to the quantile granularity.
  const Rose r = contact_rose(nx, ny);
  const double att = std::sin(10 * kDeg) / (10 * kDeg);
  for (std::size_t q = 0; q < r.centre_deg.size(); ++q)
    EXPECT_NEAR(r.density[q], 1 + a * att * std::cos(2 * (r.centre_deg[q] * kDeg - pc)), 0.01);
}

TEST(Fabric, SignOfTheNormalDoesNotMatter) {
  const Fabric f1 = fabric_tensor({0.6, -0.8}, {0.8, 0.6});
  const Fabric f2 = fabric_tensor({-0.6, -0.8}, {-0.8, 0.6});
  EXPECT_DOUBLE_EQ(f1.xx, f2.xx);
  EXPECT_DOUBLE_EQ(f1.xy, f2.xy);
  EXPECT_DOUBLE_EQ(f1.a_c, f2.a_c);
}

TEST(Fabric, IsotropicRoseIsOneInEveryBin) {
  // 180 normals 1 deg apart, centred in the bins: 10 per bin of 10 deg, density 1.
  std::vector<double> phi, nx, ny;
  for (int k = 0; k < 180; ++k) phi.push_back((-89.5 + k) * kDeg);
  normals(phi, nx, ny);
  const Rose r = contact_rose(nx, ny, 18);
  for (std::size_t q = 0; q < 18; ++q) {
    EXPECT_DOUBLE_EQ(r.count[q], 10);
    EXPECT_NEAR(r.density[q], 1.0, 1e-12);
  }
}

TEST(Fabric, ReportHoldsEveryClassAndTheRose) {
  // Two vertical contacts, one long (l = 3 > 2 Rav = 2) and one short (l = 1).
  Peak p;
  p.width = 100;
  p.y_bottom = 0;
  p.y_top = 10;
  p.mean_radius = 1;
  p.x = {1, 1, 5, 5};
  p.y = {1, 4, 1, 2};
  p.radius = {1.5, 1.5, 0.5, 0.5};
  p.id = {0, 1, 2, 3};
  p.ci = {1, 3};
  p.cj = {0, 2};
  p.branch_x = {0, 0};
  p.branch_y = {3, 1};
  p.normal_x = {0, 0};
  p.normal_y = {1, 1};
  p.normal_force = {2, 1};
  p.tangential_force = {0, 0};
  p.overlap = {0, 0};
  Report r;
  add_fabric(p, r);
  for (const std::string c : {"all", "long", "short", "strong", "weak"})
    EXPECT_DOUBLE_EQ(r.scalars.at("fabric").at(c + "_a_c").value, 2.0) << c;   // all along y
  EXPECT_EQ(r.tables.at("fabric/rose").rows(), 18u);
  EXPECT_EQ(r.tables.at("fabric/tensor").rows(), 5u);
}

}  // namespace
}  // namespace gs::analysis
