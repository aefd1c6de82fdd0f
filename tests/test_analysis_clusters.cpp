// Clusters of the long / short (and strong / weak) networks: spanning in y, not in x.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analyzer/clusters.hpp"

namespace gs::analysis {
namespace {

// A box of width 10 between walls at y = 0 and y = 10, Rav = 1.
Peak make_box() {
  Peak p;
  p.width = 10;
  p.y_bottom = 0;
  p.y_top = 10;
  p.mean_radius = 1;
  return p;
}
std::size_t add_grain(Peak& p, double x, double y, double r) {
  p.id.push_back(static_cast<std::int64_t>(p.x.size()));
  p.x.push_back(x);
  p.y.push_back(y);
  p.radius.push_back(r);
  return p.x.size() - 1;
}
void add_contact(Peak& p, std::size_t i, std::size_t j, double fn = 1) {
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
  p.tangential_force.push_back(0);
  p.overlap.push_back(p.radius[i] + p.radius[j] - l);
}
std::vector<char> all_edges(const Peak& p) { return std::vector<char>(p.contacts(), 1); }

// Five grains of radius 1 stacked at x = 5, y = 1, 3, 5, 7, 9: the bottom one touches y = 0
// (y - r = 0 <= y_bottom), the top one y = 10 (y + r = 10 >= y_top).
Peak column(bool broken) {
  Peak p = make_box();
  for (int k = 0; k < 5; ++k) add_grain(p, 5, 1 + 2 * k, 1);
  for (int k = 0; k < 4; ++k)
    if (!(broken && k == 2)) add_contact(p, k + 1, k);
  return p;
}

TEST(Clusters, WallToWallChainSpansTheSample) {
  const Peak p = column(false);
  const ClusterStats s = cluster_network(p, all_edges(p));
  EXPECT_EQ(s.network_grains, 5u);
  EXPECT_EQ(s.clusters, 1u);
  EXPECT_EQ(s.largest, 5u);
  EXPECT_DOUBLE_EQ(s.largest_fraction_network, 1.0);
  EXPECT_TRUE(s.spans_y);
  EXPECT_FALSE(s.wraps_x);
  EXPECT_EQ(s.spanning_clusters, 1u);
  EXPECT_DOUBLE_EQ(s.largest_y_extent, 1.0);
}

TEST(Clusters, BrokenChainDoesNotSpan) {
  // Contact 3-2 removed: clusters {0, 1, 2} (touches the bottom) and {3, 4} (touches the top).
  const Peak p = column(true);
  const ClusterStats s = cluster_network(p, all_edges(p));
  EXPECT_EQ(s.clusters, 2u);
  EXPECT_EQ(s.largest, 3u);
  EXPECT_DOUBLE_EQ(s.largest_fraction_network, 0.6);
  EXPECT_FALSE(s.spans_y);
  EXPECT_EQ(s.spanning_clusters, 0u);
  EXPECT_EQ(cluster_labels(p, all_edges(p)), (std::vector<std::int64_t>{0, 0, 0, 1, 1}));
}

TEST(Clusters, RingThroughThePeriodicBoundaryWrapsInXButDoesNotSpanInY) {
  // A row at y = 5 (x = 1, 3, 5, 7, 9) closed across the x boundary by the contact 9 -> 1
  // (branch +2 by minimum image): one cluster that winds around x and touches neither wall.
  Peak p = make_box();
  for (int k = 0; k < 5; ++k) add_grain(p, 1 + 2 * k, 5, 1);
  for (int k = 0; k < 4; ++k) add_contact(p, k + 1, k);
  add_contact(p, 0, 4);
  const ClusterStats s = cluster_network(p, all_edges(p));
  EXPECT_EQ(s.clusters, 1u);
  EXPECT_EQ(s.largest, 5u);
  EXPECT_TRUE(s.wraps_x);
  EXPECT_FALSE(s.spans_y);
  // Without the closing contact the row still crosses no boundary loop: no winding.
  std::vector<char> open = all_edges(p);
  open.back() = 0;
  EXPECT_FALSE(cluster_network(p, open).wraps_x);
}

TEST(Clusters, ChainCrossingThePeriodicBoundarySpansWhenItTouchesBothWalls) {
  // A slanted chain from (8, 1) to the top that leaves through x = 10 and re-enters at x = 0:
  // x = 8, 9.6, 1.2, 2.8, 4.4 at y = 1, 2.2, 3.4, ..., so the segments are (1.6, 1.2), length 2.
  // It touches the bottom wall (y - r = 0) and the top (the last grain is raised to y = 9).
  Peak p = make_box();
  const double xs[] = {8.0, 9.6, 1.2, 2.8, 4.4, 6.0, 7.6};
  for (int k = 0; k < 7; ++k) add_grain(p, xs[k], 1 + 1.2 * k + (k == 6 ? 0.8 : 0), 1);
  for (int k = 0; k < 6; ++k) add_contact(p, k + 1, k);
  const ClusterStats s = cluster_network(p, all_edges(p));
  EXPECT_TRUE(s.spans_y);
  EXPECT_FALSE(s.wraps_x);   // it crosses the boundary once but makes no closed loop
  EXPECT_EQ(s.largest, 7u);
}

TEST(Clusters, WallContactCountsAsTouchingTheWall) {
  // A chain from y = 2 to y = 8 touches no wall geometrically (y - r = 1 > 0, y + r = 9 < 10),
  // until the wall contact list says its end grains press on the walls.
  Peak p = make_box();
  for (int k = 0; k < 4; ++k) add_grain(p, 5, 2 + 2 * k, 1);
  for (int k = 0; k < 3; ++k) add_contact(p, k + 1, k);
  EXPECT_FALSE(cluster_network(p, all_edges(p)).spans_y);
  p.wall_grain = {0, 3};
  p.wall_side = {0, 1};
  p.wall_normal_force = {1, 1};
  p.wall_tangential_force = {0, 0};
  p.wall_overlap = {0, 0};
  EXPECT_TRUE(cluster_network(p, all_edges(p)).spans_y);
}

TEST(Clusters, ShortContactsInPocketsDoNotPercolateWhileLongOnesDo) {
  // Fig. 4's picture in miniature: a wall-to-wall column of big grains (r = 1.25, contacts of
  // length 2.5 > 2 Rav: long) and two isolated pairs of small grains (r = 0.5, length 1: short).
  // Long network: 1 cluster of 4 grains spanning; short: 2 clusters of 2, neither spanning.
  Peak p = make_box();
  for (int k = 0; k < 4; ++k) add_grain(p, 5, 1.25 + 2.5 * k, 1.25);
  for (int k = 0; k < 3; ++k) add_contact(p, k + 1, k, 3.0);
  const auto a = add_grain(p, 1, 4, 0.5), b = add_grain(p, 2, 4, 0.5);
  const auto c = add_grain(p, 8, 6, 0.5), d = add_grain(p, 8, 7, 0.5);
  add_contact(p, b, a, 0.5);
  add_contact(p, d, c, 0.5);
  Report r;
  add_clusters(p, r);
  auto v = [&](const std::string& n) { return r.scalars.at("clusters").at(n).value; };
  EXPECT_DOUBLE_EQ(v("long_clusters"), 1);
  EXPECT_DOUBLE_EQ(v("long_spans_y"), 1);
  EXPECT_DOUBLE_EQ(v("long_largest_fraction_network"), 1.0);
  EXPECT_DOUBLE_EQ(v("long_largest_fraction_all"), 0.5);   // 4 of 8 grains
  EXPECT_DOUBLE_EQ(v("short_clusters"), 2);
  EXPECT_DOUBLE_EQ(v("short_spans_y"), 0);
  EXPECT_DOUBLE_EQ(v("short_largest_fraction_network"), 0.5);
  EXPECT_DOUBLE_EQ(v("short_largest_fraction_all"), 0.25);
  // <Fn> = (9 + 1)/5 = 2: the long contacts are the strong ones here.
  EXPECT_DOUBLE_EQ(v("strong_spans_y"), 1);
  EXPECT_DOUBLE_EQ(v("weak_spans_y"), 0);
  EXPECT_EQ(r.tables.at("clusters/labels").rows(), 8u);
}

TEST(Clusters, ShuffledLabelNullKeepsTheClassSizeAndIsReproducible) {
  // A 10-grain wall-to-wall column whose 9 contacts are all in the class: any shuffle of an
  // all-ones mask is the same mask, so the null equals the data (fraction 1, always spanning).
  // With 3 of 9 contacts in the class the null is reproducible for a given seed.
  Peak p = make_box();
  p.y_top = 20;
  for (int k = 0; k < 10; ++k) add_grain(p, 5, 1 + 2 * k, 1);
  for (int k = 0; k < 9; ++k) add_contact(p, k + 1, k);
  const ClusterNull all = shuffled_labels_null(p, all_edges(p), 16);
  EXPECT_DOUBLE_EQ(all.largest_fraction_network_mean, 1.0);
  EXPECT_DOUBLE_EQ(all.largest_fraction_network_std, 0.0);
  EXPECT_DOUBLE_EQ(all.spans_y_probability, 1.0);
  std::vector<char> some(9, 0);
  some[0] = some[4] = some[8] = 1;
  const ClusterNull a = shuffled_labels_null(p, some, 16, 7), b = shuffled_labels_null(p, some, 16, 7);
  EXPECT_DOUBLE_EQ(a.largest_fraction_network_mean, b.largest_fraction_network_mean);
  EXPECT_DOUBLE_EQ(a.spans_y_probability, 0.0);   // 3 of 9 links never join wall to wall
  EXPECT_GE(a.largest_fraction_network_mean, 1.0 / 3);   // at least one pair of the <= 6 grains
  EXPECT_LE(a.largest_fraction_network_mean, 1.0);
}

}  // namespace
}  // namespace gs::analysis
