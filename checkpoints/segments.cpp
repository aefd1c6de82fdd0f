#include "checkpoints/segments.hpp"

namespace gs::ckpt {

Segments contact_segments(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<std::int64_t>& ci, const std::vector<std::int64_t>& cj, double W) {
  Segments s;
  const auto add = [&](std::size_t c, double x0, double y0, double x1, double y1) {
    s.points.insert(s.points.end(), {x0, y0, 0.0, x1, y1, 0.0});
    s.contact.push_back(static_cast<std::int64_t>(c));
  };
  for (std::size_t c = 0; c < ci.size(); ++c) {
    const auto i = static_cast<std::size_t>(ci[c]), j = static_cast<std::size_t>(cj[c]);
    if (i >= x.size() || j >= x.size() || i >= y.size() || j >= y.size()) continue;  // not a pair of these grains
    const double xi = x[i], yi = y[i], xj = x[j], yj = y[j];
    // The minimum image, as the engine's contact sees it: a difference beyond half the period
    // is a contact across the seam.
    const double raw = xi - xj;
    const double dx = raw > 0.5 * W ? raw - W : raw < -0.5 * W ? raw + W : raw;
    if (dx == raw) {
      add(c, xj, yj, xi, yi);
      continue;
    }
    // j's centre towards i's image leaves the box at x = W (dx > 0) or x = 0 (dx < 0), at the
    // height where the branch meets the seam; i's part comes in from the other side.
    const double seam_j = dx > 0 ? W : 0.0, seam_i = W - seam_j;
    const double y = yj + (yi - yj) * (seam_j - xj) / dx;
    add(c, xj, yj, seam_j, y);
    add(c, seam_i, y, xi, yi);
  }
  return s;
}

}  // namespace gs::ckpt
