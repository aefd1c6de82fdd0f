#include "analyzer/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "analyzer/network.hpp"

namespace gs::analysis {
namespace {

// Union-find over grains that also carries each grain's unwrapped x offset to its root, so a
// contact closing a loop around the periodic x boundary is seen (the loop's branch vectors sum to
// a multiple of the width instead of 0).
struct UnionFind {
  std::vector<std::size_t> parent, size;
  std::vector<double> dx;      // X(grain) - X(parent) along the unwrapped tree [m]
  std::vector<char> wraps;     // per root: the component winds around x

  explicit UnionFind(std::size_t n) : parent(n), size(n, 1), dx(n, 0), wraps(n, 0) {
    std::iota(parent.begin(), parent.end(), std::size_t{0});
  }
  // Root of g; offset = X(g) - X(root). Path compression keeps offsets consistent.
  std::size_t find(std::size_t g, double& offset) {
    std::size_t r = g;
    double total = 0;
    while (parent[r] != r) { total += dx[r]; r = parent[r]; }
    // Compress: point every grain on the path straight at r with its full offset.
    double rest = total;
    std::size_t k = g;
    while (parent[k] != k) {
      const std::size_t next = parent[k];
      const double step = dx[k];
      parent[k] = r;
      dx[k] = rest;
      rest -= step;
      k = next;
    }
    offset = total;
    return r;
  }
  // Contact i-j with unwrapped x_i - x_j = bx; width: the period.
  void unite(std::size_t i, std::size_t j, double bx, double width) {
    double oi = 0, oj = 0;
    std::size_t ri = find(i, oi), rj = find(j, oj);
    if (ri == rj) {
      // A loop: the tree says X_i - X_j = oi - oj; the contact says bx. They differ by n width.
      if (width > 0 && std::abs(oi - oj - bx) > 0.5 * width) wraps[ri] = 1;
      return;
    }
    // X(ri) - X(rj) = (X_i - oi) - (X_j - oj) = bx - oi + oj.
    double d = bx - oi + oj;
    if (size[ri] < size[rj]) { std::swap(ri, rj); d = -d; }
    parent[rj] = ri;
    dx[rj] = -d;   // X(rj) - X(ri)
    size[ri] += size[rj];
    wraps[ri] = wraps[ri] || wraps[rj];
  }
};

}  // namespace

std::vector<char> touches_bottom(const Peak& peak) {
  std::vector<char> t(peak.grains(), 0);
  for (std::size_t g = 0; g < peak.grains(); ++g) t[g] = peak.y[g] - peak.radius[g] <= peak.y_bottom;
  for (std::size_t k = 0; k < peak.wall_grain.size(); ++k)
    if (peak.wall_side.at(k) == 0) t.at(static_cast<std::size_t>(peak.wall_grain[k])) = 1;
  return t;
}

std::vector<char> touches_top(const Peak& peak) {
  std::vector<char> t(peak.grains(), 0);
  for (std::size_t g = 0; g < peak.grains(); ++g) t[g] = peak.y[g] + peak.radius[g] >= peak.y_top;
  for (std::size_t k = 0; k < peak.wall_grain.size(); ++k)
    if (peak.wall_side.at(k) == 1) t.at(static_cast<std::size_t>(peak.wall_grain[k])) = 1;
  return t;
}

namespace {

struct Components {
  std::vector<std::int64_t> label;          // per grain, -1 outside the network
  std::vector<std::size_t> sizes;           // per label
  std::vector<char> wraps;                  // per label
};

Components components(const Peak& peak, const std::vector<char>& edge) {
  const std::size_t ng = peak.grains(), nc = peak.contacts();
  if (edge.size() != nc)
    throw std::invalid_argument("clusters: " + std::to_string(edge.size()) + " edge flags for " +
                                std::to_string(nc) + " contacts");
  UnionFind uf(ng);
  std::vector<char> in(ng, 0);
  for (std::size_t k = 0; k < nc; ++k) {
    if (!edge[k]) continue;
    const auto i = static_cast<std::size_t>(peak.ci[k]), j = static_cast<std::size_t>(peak.cj[k]);
    if (i >= ng || j >= ng) throw std::out_of_range("clusters: contact row " + std::to_string(k) +
                                                    " names a grain row beyond /peak/grains");
    in[i] = in[j] = 1;
    uf.unite(i, j, peak.branch_x[k], peak.width);
  }
  // Roots of the network grains, ordered by size (largest first), ties by the smallest member row.
  std::vector<std::size_t> root(ng), first(ng, ng);
  std::vector<std::size_t> roots;
  for (std::size_t g = 0; g < ng; ++g) {
    if (!in[g]) continue;
    double o = 0;
    root[g] = uf.find(g, o);
    if (first[root[g]] == ng) { first[root[g]] = g; roots.push_back(root[g]); }
  }
  std::stable_sort(roots.begin(), roots.end(), [&](std::size_t a, std::size_t b) {
    return uf.size[a] != uf.size[b] ? uf.size[a] > uf.size[b] : first[a] < first[b];
  });
  std::vector<std::int64_t> label_of_root(ng, -1);
  Components c;
  for (std::size_t l = 0; l < roots.size(); ++l) {
    label_of_root[roots[l]] = static_cast<std::int64_t>(l);
    c.sizes.push_back(uf.size[roots[l]]);
    c.wraps.push_back(uf.wraps[roots[l]]);
  }
  c.label.assign(ng, -1);
  for (std::size_t g = 0; g < ng; ++g)
    if (in[g]) c.label[g] = label_of_root[root[g]];
  return c;
}

}  // namespace

std::vector<std::int64_t> cluster_labels(const Peak& peak, const std::vector<char>& edge) {
  return components(peak, edge).label;
}

ClusterStats cluster_network(const Peak& peak, const std::vector<char>& edge) {
  const Components c = components(peak, edge);
  ClusterStats s;
  const std::size_t ng = peak.grains();
  s.clusters = c.sizes.size();
  for (const std::size_t z : c.sizes) s.network_grains += z;
  if (s.clusters == 0) return s;
  s.largest = c.sizes[0];
  s.largest_fraction_network = static_cast<double>(s.largest) / static_cast<double>(s.network_grains);
  s.largest_fraction_all = ng > 0 ? static_cast<double>(s.largest) / static_cast<double>(ng) : 0.0;
  s.wraps_x = c.wraps[0];
  // Spanning in y: a cluster with a member touching the bottom wall and one touching the top wall.
  const std::vector<char> bottom = touches_bottom(peak), top = touches_top(peak);
  std::vector<char> has_bottom(s.clusters, 0), has_top(s.clusters, 0);
  double lo = peak.y_top, hi = peak.y_bottom;
  for (std::size_t g = 0; g < ng; ++g) {
    const std::int64_t l = c.label[g];
    if (l < 0) continue;
    has_bottom[l] = has_bottom[l] || bottom[g];
    has_top[l] = has_top[l] || top[g];
    if (l == 0) {
      lo = std::min(lo, peak.y[g] - peak.radius[g]);
      hi = std::max(hi, peak.y[g] + peak.radius[g]);
    }
  }
  for (std::size_t l = 0; l < s.clusters; ++l) s.spanning_clusters += has_bottom[l] && has_top[l];
  s.spans_y = has_bottom[0] && has_top[0];
  const double h = peak.y_top - peak.y_bottom;
  s.largest_y_extent = h > 0 ? std::min(1.0, (hi - lo) / h) : 0.0;
  return s;
}

ClusterNull shuffled_labels_null(const Peak& peak, const std::vector<char>& edge, int shuffles,
                                 std::uint64_t seed) {
  ClusterNull out;
  out.shuffles = std::max(0, shuffles);
  if (out.shuffles == 0) return out;
  std::uint64_t state = seed;
  auto next = [&state]() {   // splitmix64
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  std::vector<char> e = edge;
  double s = 0, ss = 0, spans = 0;
  for (int k = 0; k < out.shuffles; ++k) {
    for (std::size_t i = e.size(); i > 1; --i) std::swap(e[i - 1], e[next() % i]);   // Fisher-Yates
    const ClusterStats st = cluster_network(peak, e);
    s += st.largest_fraction_network;
    ss += st.largest_fraction_network * st.largest_fraction_network;
    spans += st.spans_y;
  }
  const double n = out.shuffles;
  out.largest_fraction_network_mean = s / n;
  out.largest_fraction_network_std = n > 1 ? std::sqrt(std::max(0.0, (ss - s * s / n) / (n - 1))) : 0.0;
  out.spans_y_probability = spans / n;
  return out;
}

void add_clusters(const Peak& peak, Report& report) {
  const ContactClasses cls = classify_contacts(peak);
  const std::size_t nc = peak.contacts();
  std::vector<char> edge[5];
  for (auto& e : edge) e.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    edge[0][k] = cls.is_long[k];
    edge[1][k] = !cls.is_long[k];
    edge[2][k] = cls.is_strong[k];
    edge[3][k] = !cls.is_strong[k];
    edge[4][k] = 1;
  }
  const char* names[5] = {"long", "short", "strong", "weak", "all"};
  const char* whats[5] = {"long contacts, l > 2 Rav", "short contacts, l <= 2 Rav", "strong contacts, Fn > <Fn>",
                          "weak contacts, Fn <= <Fn>", "all contacts"};
  Table labels;
  labels.description = "cluster label per grain (-1: no contact of the class; 0 = the largest cluster)";
  for (int s = 0; s < 5; ++s) {
    const ClusterStats st = cluster_network(peak, edge[s]);
    const std::string n = names[s];
    const std::string w = std::string(" (") + whats[s] + ")";
    report.scalar("clusters", n + "_network_grains", static_cast<double>(st.network_grains), "1",
                  "grains with at least one contact of the class" + w);
    report.scalar("clusters", n + "_clusters", static_cast<double>(st.clusters), "1",
                  "connected clusters of the network" + w);
    report.scalar("clusters", n + "_largest", static_cast<double>(st.largest), "1", "grains in the largest cluster" + w);
    report.scalar("clusters", n + "_largest_fraction_network", st.largest_fraction_network, "1",
                  "largest cluster / grains of the network" + w);
    report.scalar("clusters", n + "_largest_fraction_all", st.largest_fraction_all, "1",
                  "largest cluster / all grains" + w);
    report.scalar("clusters", n + "_spans_y", st.spans_y ? 1 : 0, "1",
                  "1 if the largest cluster touches both walls (spans the sample in y)" + w);
    report.scalar("clusters", n + "_spanning_clusters", static_cast<double>(st.spanning_clusters), "1",
                  "clusters touching both walls" + w);
    report.scalar("clusters", n + "_wraps_x", st.wraps_x ? 1 : 0, "1",
                  "1 if the largest cluster closes a loop around the periodic x direction" + w);
    report.scalar("clusters", n + "_largest_y_extent", st.largest_y_extent, "1",
                  "height of the largest cluster / box height" + w);
    if (s < 4) {
      // The same count of class contacts on random contacts: is the class more clustered than chance?
      const ClusterNull null = shuffled_labels_null(peak, edge[s]);
      report.scalar("clusters", n + "_null_largest_fraction_network", null.largest_fraction_network_mean, "1",
                    "largest cluster / network grains with the class labels shuffled over the contacts "
                    "(mean of " + std::to_string(null.shuffles) + " shuffles; error = their std)" + w,
                    null.largest_fraction_network_std);
      report.scalar("clusters", n + "_null_spans_y_probability", null.spans_y_probability, "1",
                    "fraction of those shuffles whose largest cluster spans in y" + w);
      const std::vector<std::int64_t> l = cluster_labels(peak, edge[s]);
      labels.add(n, "1", std::vector<double>(l.begin(), l.end()));
    }
  }
  report.tables["clusters/labels"] = std::move(labels);
}

}  // namespace gs::analysis
