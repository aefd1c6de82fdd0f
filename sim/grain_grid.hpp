#pragma once
// A uniform grid of grain centres over a box periodic in x and bounded in y, for the pair
// look-ups of the random placement (sim/generate.cpp) and of the packing check
// (app/packing_input.cpp): with cells of side >= d, every centre within d of a point lies in
// the 3 x 3 cells around it, so a look-up costs O(1) and a packing O(N).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/state.hpp"

namespace gs {

class GrainGrid {
 public:
  // Box [0, width) periodic in x, [y0, y0 + height] in y; cells of side at least `cell` [m].
  GrainGrid(double width, double y0, double height, double cell)
      : nx_(std::max(1, static_cast<int>(width / cell))), ny_(std::max(1, static_cast<int>(height / cell))),
        cw_(width / nx_), ch_(height / ny_), y0_(y0), width_(width),
        cells_(static_cast<std::size_t>(nx_) * ny_) {}

  void insert(std::int32_t k, double x, double y) { cells_[cell_x(x) + nx_ * cell_y(y)].push_back(k); }

  // f(k, dx, dy) for each inserted grain k in the 3 x 3 cells around (x, y), once each (with
  // nx < 3 the periodic stencil repeats a column; it is visited once), where (dx, dy) is
  // (x, y) minus grain k's centre in the periodic minimum image. f returns false to stop;
  // the result is whether every call returned true.
  template <class F>
  bool for_each_near(const Grains& g, double x, double y, F&& f) const {
    const int cx = cell_x(x), cy = cell_y(y);
    int columns[3], nc = 0;
    for (int d = -1; d <= 1; ++d) {
      const int c = ((cx + d) % nx_ + nx_) % nx_;
      if (std::find(columns, columns + nc, c) == columns + nc) columns[nc++] = c;
    }
    for (int q = 0; q < nc; ++q)
      for (int yy = std::max(0, cy - 1); yy <= std::min(ny_ - 1, cy + 1); ++yy)
        for (std::int32_t k : cells_[columns[q] + nx_ * yy]) {
          if (!f(k, periodic_dx(x - g.x[k], width_), y - g.y[k])) return false;
        }
    return true;
  }

 private:
  int cell_x(double x) const { return std::clamp(static_cast<int>(x / cw_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>((y - y0_) / ch_), 0, ny_ - 1); }
  int nx_, ny_;
  double cw_, ch_, y0_, width_;
  std::vector<std::vector<std::int32_t>> cells_;
};

}  // namespace gs
