#pragma once
// What the benchmark programs share: the dense packing (from a checkpoint, optionally tiled
// K times along x in memory, as `granular-sim tile` does on disk) and the bytes it holds.
#include <sys/resource.h>

#include <iostream>
#include <string>
#include <variant>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "sim/protocol.hpp"
#include "app/snapshot.hpp"
#include "app/tile.hpp"
#include "sim/verlet.hpp"

namespace gs::bench {

// The packing of `checkpoint` replicated `copies` times (1: as it is). Without a checkpoint
// the paper packing is made first (generation and compaction, about a minute).
inline System dense_packing(const std::string& checkpoint, std::int64_t copies) {
  if (checkpoint.empty()) {
    std::cerr << "bench: making the dense packing (generation and compaction)...\n";
    Config cfg;  // the paper packing
    Rng rng(cfg.packing.seed);
    Packing p = random_packing(cfg, rng);
    double r_min = p.grains.radius[0];
    for (double r : p.grains.radius) r_min = std::min(r_min, r);
    System s = make_system(make_model(cfg, r_min), std::move(p.grains), p.walls);
    Protocol proto(cfg, s);
    proto.advance(s, nullptr);  // to the end of compaction and relaxation
    if (copies == 1) return s;
    ProtocolState st = proto.state();
    const std::string toml = to_toml(cfg);
    const ckpt::Checkpoint c = make_checkpoint(s, st, CycleRecord{}, RunInfo{toml, run_id_of(toml)});
    const ckpt::Checkpoint t = tile_checkpoint(c, copies, "(made in memory)");
    const Config tiled = parse_config(std::get<std::string>(t.root.at(ckpt::names::root::config)), "(tiled)");
    return restore(t, tiled, "(tiled)").system;
  }
  ckpt::Checkpoint c = ckpt::read(checkpoint);
  if (copies != 1) c = tile_checkpoint(c, copies, checkpoint);
  const char* config = ckpt::names::root::config;
  const Config cfg = parse_config(std::get<std::string>(c.root.at(config)), checkpoint + ":/" + config);
  return restore(c, cfg, checkpoint).system;
}

template <class T, class A>
std::size_t bytes(const std::vector<T, A>& v) {
  return v.capacity() * sizeof(T);
}

// Heap bytes the step loop's state and derived data hold (vector capacities).
inline std::size_t bytes_held(const System& s) {
  const Grains& g = s.grains;
  std::size_t b = bytes(g.id);
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.radius, &g.mass, &g.inertia, &g.fx, &g.fy,
                        &g.torque, &g.wall_spring_bottom, &g.wall_spring_top, &s.wall.fn_bottom, &s.wall.ft_bottom,
                        &s.wall.overlap_bottom, &s.wall.fn_top, &s.wall.ft_top, &s.wall.overlap_top, &s.x_ref,
                        &s.y_ref, &s.r_omega, &s.pairs.spring, &s.pairs.crit, &s.pairs.rsum, &s.pairs.fn, &s.pairs.ft,
                        &s.pairs.overlap, &s.cross_force})
    b += bytes(*v);
  for (const auto* v : {&s.pairs.i, &s.pairs.j, &s.plan.pair_start, &s.plan.cross_start, &s.plan.cross,
                        &s.plan.cross_slot, &s.plan.cross_slot_start, &s.plan.own_start, &s.plan.own, &s.plan.cross_q,
                        &s.plan.wall_grains, &s.plan.wall_start})
    b += bytes(*v);
  return b + bytes(s.wall_records.rec) + bytes(s.plan.own16) + bytes(s.plan.first_a);
}

// Peak resident memory of the process so far [bytes] (Linux: ru_maxrss in KiB).
inline double max_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

}  // namespace gs::bench
