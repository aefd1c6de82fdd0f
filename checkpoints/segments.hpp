#pragma once
// Contacts drawn as line segments for the viewers (the frames, the checkpoints' VTK sidecar):
// one from grain j's centre to grain i's, or, for a contact across the periodic seam in x, two,
// each from a centre to the seam on its own side, so that no segment crosses the box.
#include <cstdint>
#include <vector>

namespace gs::ckpt {

// points: x y z (z = 0) of both ends, segment after segment; contact: the contact each draws.
struct Segments {
  std::vector<double> points;
  std::vector<std::int64_t> contact;
  std::size_t size() const { return contact.size(); }
};

// Contacts (i[c], j[c]) of grains at (x, y), rows of those columns, in a box of period `width`;
// a pair that is not of these rows is left out.
Segments contact_segments(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<std::int64_t>& i, const std::vector<std::int64_t>& j, double width);

}  // namespace gs::ckpt
