#pragma once
// Beyond the paper: clusters of the sub-networks of Fig. 4 (long / short contacts, strong / weak
// contacts), turning the visual claim "short contacts sit in isolated pockets, long ones form one
// connected network" into numbers. Union-find over grains linked by the contacts of one class;
// the box is periodic in x, so contacts across the boundary link like any other.
// Spanning rule: docs/ANALYSIS_SECTION4.md.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

struct ClusterStats {
  std::size_t network_grains = 0;   // grains with at least one contact of the class
  std::size_t clusters = 0;         // connected components among those grains
  std::size_t largest = 0;          // grains in the largest cluster
  double largest_fraction_network = 0;   // largest / network_grains
  double largest_fraction_all = 0;       // largest / all grains
  bool spans_y = false;    // the largest cluster touches both walls
  bool wraps_x = false;    // the largest cluster closes on itself across the periodic x boundary
  std::size_t spanning_clusters = 0;     // clusters touching both walls
  double largest_y_extent = 0;      // (max(y + r) - min(y - r)) / (y_top - y_bottom) of the largest
};

// A grain touches a wall when y - r <= y_bottom or y + r >= y_top or it has a wall contact.
std::vector<char> touches_bottom(const Peak& peak);
std::vector<char> touches_top(const Peak& peak);

// Cluster label per grain (-1 for grains with no contact of the class; labels 0.. by size,
// largest first, ties by smallest grain row). edge: one entry per contact, nonzero = in the class.
std::vector<std::int64_t> cluster_labels(const Peak& peak, const std::vector<char>& edge);

ClusterStats cluster_network(const Peak& peak, const std::vector<char>& edge);

// Null model: the same number of class contacts, placed on randomly chosen contacts of the same
// packing (labels shuffled by a Fisher-Yates shuffle driven by splitmix64, so the result is the
// same on every platform). Says whether a class is more (or less) connected than random labels.
struct ClusterNull {
  int shuffles = 0;
  double largest_fraction_network_mean = 0, largest_fraction_network_std = 0;
  double spans_y_probability = 0;   // fraction of shuffles whose largest cluster spans in y
};
ClusterNull shuffled_labels_null(const Peak& peak, const std::vector<char>& edge, int shuffles = 32,
                                 std::uint64_t seed = 0x5eed);

// Section "clusters": the stats above for "long", "short", "strong", "weak" (and "all")
// networks, with the shuffled-label null model beside each class.
void add_clusters(const Peak& peak, Report& report);

}  // namespace gs::analysis
