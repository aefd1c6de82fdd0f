#include "app/frames.hpp"

namespace gs {

ckpt::Frame capture_frame(const System& s, const Sample& m, Phase phase, std::int64_t index) {
  ckpt::Frame f;
  f.index = index;
  f.step = s.step;
  f.phase = phase_name(phase);
  f.time = s.time;
  f.eps_yy = m.eps_yy;
  f.sigma_xx = m.sigma_xx;
  f.sigma_yy = m.sigma_yy;
  f.sigma_xy = m.sigma_xy;
  f.walls = {s.walls.width, s.walls.y_bottom, s.walls.y_top, s.walls.v_bottom, s.walls.v_top,
             m.wall_force_bottom, m.wall_force_top};
  const Grains& g = s.grains;
  f.grains = {to_vector(g.id), to_vector(g.x),     to_vector(g.y),  to_vector(g.radius), to_vector(g.vx),
              to_vector(g.vy), to_vector(g.omega), to_vector(g.fx), to_vector(g.fy)};
  // The listed pairs in force, as the peak's contacts are taken (sim/protocol.cpp,
  // capture_peak): at a sample the per-pair outputs are those of the step just taken.
  const PairList& pl = s.pairs;
  ckpt::Frame::Contacts& c = f.contacts;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.overlap[q] <= 0.0) continue;
    c.i.push_back(pl.i[q]);
    c.j.push_back(pl.j[q]);
    c.normal_force.push_back(pl.fn[q]);
    c.tangential_force.push_back(pl.ft[q]);
    c.overlap.push_back(pl.overlap[q]);
  }
  return f;
}

}  // namespace gs
