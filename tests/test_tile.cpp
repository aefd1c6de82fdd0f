// The tiled step loop and the tiled packings. (1) Tiles fix the order of every sum, so any
// thread count gives the same bits, also when pairs cross tiles; (2) the tile size changes
// that order, hence round-off only; (3) `granular-sim tile` repeats a checkpoint's strip: each
// copy feels exactly the forces of the source, across the periodic seam too.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>
#include <variant>

#include "sim/measure.hpp"
#include "sim/parallel.hpp"
#include "app/runner.hpp"
#include "app/snapshot.hpp"
#include "app/tile.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "tests/physics_fixtures.hpp"
#include "tests/run_fixtures.hpp"

namespace gs {
namespace {

// Restores the process-wide knobs the tests turn.
struct Knobs {
  std::size_t tile = tile_grains(), min_iter = parallel_min_iterations();
  ~Knobs() {
    tile_grains() = tile;
    parallel_min_iterations() = min_iter;
    set_threads(1);
  }
};

// 64 disks (delta = 0.3), mu = 0.3, e = 0.7, background drag 2e4 1/s, compressed from a
// loose placement to 22% porosity (walls at 20 m/s each), on tiles of `tile` grains.
System compressed(std::size_t tile, int threads) {
  tile_grains() = tile;
  set_threads(threads);
  const double delta = 0.3, r_min = test::kRav * (1 - delta);
  Model m = test::table_one_model(test::undamped_duration(test::kKn, 0.5 * test::disk_mass(r_min)) / 50.0);
  m.zeta = damping_ratio_for_restitution(0.7);
  m.tfrac = 1.0;
  m.background = 2e4;
  const test::LoosePacking p = test::loose_packing(8, 8, 2.8 * test::kRav, delta, 99);
  System s = test::build(m, p.disks, p.walls, 0.3);
  test::compress_to_porosity(s, 0.22, 20.0, 200000);
  return s;
}

// Every bit of the state and of the per-contact results of two systems is the same.
void expect_same_bits(const System& a, const System& b) {
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.walls.y_top, b.walls.y_top);
  EXPECT_EQ(a.walls.v_top, b.walls.v_top);
  EXPECT_EQ(a.grains.x, b.grains.x);
  EXPECT_EQ(a.grains.y, b.grains.y);
  EXPECT_EQ(a.grains.vx, b.grains.vx);
  EXPECT_EQ(a.grains.vy, b.grains.vy);
  EXPECT_EQ(a.grains.omega, b.grains.omega);
  EXPECT_EQ(a.grains.fx, b.grains.fx);
  EXPECT_EQ(a.grains.fy, b.grains.fy);
  EXPECT_EQ(a.grains.torque, b.grains.torque);
  EXPECT_EQ(a.pairs.i, b.pairs.i);
  EXPECT_EQ(a.pairs.spring, b.pairs.spring);
  EXPECT_EQ(a.pairs.fn, b.pairs.fn);
  EXPECT_EQ(a.pairs.ft, b.pairs.ft);
  EXPECT_EQ(a.pairs.overlap, b.pairs.overlap);
  EXPECT_EQ(a.wall.fn_bottom, b.wall.fn_bottom);
  EXPECT_EQ(a.wall.ft_top, b.wall.ft_top);
  EXPECT_EQ(a.grains.wall_spring_top, b.grains.wall_spring_top);
}

TEST(Tiles, AnyThreadCountGivesTheSameBitsWithPairsAcrossTiles) {
  Knobs knobs;
  parallel_min_iterations() = 1;  // thread even this small system
  const System one = compressed(16, 1);
  const System two = compressed(16, 2);
  ASSERT_GT(one.plan.tiles(), 1u);
  ASSERT_GT(one.plan.cross.size(), 0u) << "no pair crosses a tile: the test would prove nothing";
  ASSERT_GT(contacts_in_force(one), 32);
  ASSERT_GT(one.rebuilds, 1);
  expect_same_bits(one, two);
}

// The schedule of the step loop's two phases (parallel_tile_pipeline): phase B of tile t only
// after phase A of every tile in [first_a[t], t], on any thread count. A tile at the end of
// the first thread's block is slow on purpose, so a phase B of the next block that did not
// wait for the barrier would run before it.
TEST(Tiles, PhaseBOfATileRunsAfterPhaseAOfEveryTileThatComputesItsPairs) {
  Knobs knobs;
  parallel_min_iterations() = 1;
  const std::size_t tiles = 8;
  std::vector<std::int32_t> first_a = {0, 0, 1, 3, 3, 2, 6, 0};  // as StepPlan::first_a
  for (int threads : {1, 2, 3}) {
    set_threads(threads);
    std::atomic<int> clock{0};
    std::vector<int> at_a(tiles, -1), at_b(tiles, -1);
    parallel_tile_pipeline(
        tiles, 1 << 20, first_a,
        [&](std::size_t t) {
          if (t == 3) std::this_thread::sleep_for(std::chrono::milliseconds(50));
          at_a[t] = clock++;
        },
        [&](std::size_t t) { at_b[t] = clock++; });
    for (std::size_t t = 0; t < tiles; ++t) {
      ASSERT_GE(at_b[t], 0) << "phase B of tile " << t << " never ran (" << threads << " threads)";
      for (auto u = static_cast<std::size_t>(first_a[t]); u <= t; ++u)
        EXPECT_GT(at_b[t], at_a[u]) << "tile " << t << "'s phase B before tile " << u << "'s phase A, " << threads
                                    << " threads";
    }
  }
}

TEST(Tiles, TileSizeChangesOnlyRoundOff) {
  Knobs knobs;
  // One compressed state, continued for 500 steps (walls still closing) on one tile and on
  // tiles of 16 grains: only the order of each grain's sum differs, so the states agree to
  // round-off (1e-16 relative per step; 500 steps cannot grow it to 1e-9 of a radius).
  System a = compressed(1024, 1);
  System b = a;
  tile_grains() = 16;
  build_neighbors(b);
  ASSERT_EQ(a.plan.tiles(), 1u);
  ASSERT_GT(b.plan.cross.size(), 0u);
  const double dy = 20.0 * a.model.dt;
  for (int k = 0; k < 500; ++k)
    for (System* s : {&a, &b}) advance(*s, s->walls.y_bottom + dy, s->walls.y_top - dy);
  double dx = 0.0, df = 0.0, fmax = 0.0;
  for (std::size_t k = 0; k < a.grains.size(); ++k) {
    dx = std::max({dx, std::fabs(a.grains.x[k] - b.grains.x[k]), std::fabs(a.grains.y[k] - b.grains.y[k])});
    df = std::max(df, std::fabs(a.grains.fy[k] - b.grains.fy[k]));
    fmax = std::max(fmax, std::fabs(b.grains.fy[k]));
  }
  std::printf("tiles of 16 vs one tile after 500 steps: |dx| %.2e m, |dfy| %.2e of the largest\n", dx, df / fmax);
  EXPECT_GT(df, 0.0) << "the orders of summation should differ somewhere";
  EXPECT_LT(dx, 1e-9 * test::kRav);
  EXPECT_LT(df, 1e-6 * fmax);
}

// The per-grain entries of the step plan in 16 bits (StepPlan::own16) are the same entries as
// the 32-bit ones in the same order: the same bits, step after step and across rebuilds.
TEST(Tiles, SixteenBitEntriesGiveTheBitsOfThirtyTwoBitOnes) {
  Knobs knobs;
  struct Compact {
    bool was = compact_plan_entries();
    ~Compact() { compact_plan_entries() = was; }
  } compact;
  compact_plan_entries() = true;
  System a = compressed(16, 1);
  compact_plan_entries() = false;
  System b = compressed(16, 1);
  ASSERT_FALSE(a.plan.own16.empty());
  ASSERT_TRUE(a.plan.own.empty());
  ASSERT_TRUE(b.plan.own16.empty());
  ASSERT_FALSE(b.plan.own.empty());
  expect_same_bits(a, b);
}

// A tile with 2^15 pairs or more has entries 2q + 1 >= 2^16: its plan keeps the 32-bit form
// (16 bits would wrap and add other pairs' forces). 12 000 disks of a triangular lattice, 3
// listed pairs each, in one tile: ~36 000 pairs. Compressed by 0.2 % and jittered, so every
// grain feels a different force.
TEST(Tiles, ATileOfMoreThan2To15PairsKeepsThirtyTwoBitEntries) {
  Knobs knobs;
  constexpr int kCols = 100, kRows = 120;
  const double d = 2 * test::kRav, h = 0.8660254037844386 * d;
  std::vector<test::Disk> disks;
  Rng rng(5);
  for (int k = 0; k < kRows; ++k)
    for (int c = 0; c < kCols; ++c) {
      test::Disk disk;
      disk.x = (c + 0.25 + 0.5 * (k % 2)) * d + 1e-4 * d * (rng.uniform() - 0.5);
      disk.y = 2 * d + k * h + 1e-4 * d * (rng.uniform() - 0.5);
      disk.r = 1.002 * test::kRav;
      disks.push_back(disk);
    }
  const Walls walls = test::make_walls(kCols * d, 0.0, 2 * d + (kRows - 1) * h + 2 * d);
  const Model m = test::table_one_model(1e-7);
  tile_grains() = std::size_t{1} << 14;
  const System a = test::build(m, disks, walls, 0.3);  // compact_plan_entries() on: the default
  ASSERT_EQ(a.plan.tiles(), 1u);
  ASSERT_GE(a.pairs.size(), std::size_t{1} << 15);
  EXPECT_TRUE(a.plan.own16.empty());
  EXPECT_FALSE(a.plan.own.empty());
  // The forces are those of the pairs: the same as with a tile per 1024 grains up to the order
  // of each grain's sum, i.e. to rounding.
  tile_grains() = 1024;
  const System b = test::build(m, disks, walls, 0.3);
  ASSERT_FALSE(b.plan.own16.empty());
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < a.grains.size(); ++k) {
    worst = std::max(worst, std::fabs(a.grains.fx[k] - b.grains.fx[k]) + std::fabs(a.grains.fy[k] - b.grains.fy[k]));
    scale = std::max(scale, std::fabs(b.grains.fy[k]));
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-12 * scale);
}

// advance_steps fuses the second half kick of one step with the first half kick and drift of
// the next (one pass over each tile's grains, sim/forces.cpp): it must give the same bits as
// one advance() per step, across rebuilds inside a batch, pairs across tiles, wall contacts,
// the background drag (on in compressed()) and two threads.
TEST(Tiles, BatchedStepsGiveTheBitsOfSingleSteps) {
  Knobs knobs;
  parallel_min_iterations() = 1;
  for (int threads : {1, 2}) {
    System a = compressed(16, threads);
    System b = a;
    ASSERT_GT(a.plan.cross.size(), 0u);
    ASSERT_GT(a.model.background, 0.0);
    const double dy = 20.0 * a.model.dt;  // walls still closing: rebuilds for the walls too
    const std::int64_t rebuilds0 = a.rebuilds;
    for (int batch : {1, 2, 37, 400, 1}) {
      std::vector<WallTarget> targets;
      for (int k = 1; k <= batch; ++k) targets.push_back({b.walls.y_bottom + k * dy, b.walls.y_top - k * dy});
      advance_steps(b, targets);
      for (const WallTarget& w : targets) advance(a, w.y_bottom, w.y_top);
    }
    ASSERT_GT(a.rebuilds, rebuilds0 + 1) << "no rebuild inside a batch: the test would prove less";
    SCOPED_TRACE(threads);
    expect_same_bits(a, b);
  }
}

TEST(TiledPacking, EveryCopyFeelsTheForcesOfTheSourceAcrossTheSeam) {
  Knobs knobs;
  const auto dir = test::fresh_dir("tile");
  RunOptions opt;
  opt.progress = false;
  opt.stop_after_cycle = 0;  // the compacted packing only
  ASSERT_EQ(run_new(test::small_run_config(), dir, opt), 0);
  const auto file = dir / "checkpoints" / "cycle-0000.h5";
  const ckpt::Checkpoint src = ckpt::read(file);
  const int K = 3;
  const ckpt::Checkpoint tiled = tile_checkpoint(src, K, file.string());

  const Config cfg = parse_config(std::get<std::string>(src.root.at("config")), "src");
  const Config tcfg = parse_config(std::get<std::string>(tiled.root.at("config")), "tiled");
  EXPECT_EQ(tcfg.packing.grains, K * cfg.packing.grains);
  EXPECT_DOUBLE_EQ(tcfg.packing.width, K * cfg.packing.width);
  System a = restore(src, cfg, "src").system;
  System b = restore(tiled, tcfg, "tiled").system;
  const std::size_t n = a.grains.size();
  ASSERT_EQ(b.grains.size(), K * n);
  EXPECT_DOUBLE_EQ(b.walls.width, K * a.walls.width);
  EXPECT_EQ(contact_history(b).i.size(), K * contact_history(a).i.size());

  // Some contact of the source crosses the seam, so the seam's mapping is exercised.
  bool seam = false;
  for (std::size_t p = 0; p < a.pairs.size(); ++p)
    seam = seam || (a.pairs.overlap[p] > 0.0 &&
                    std::fabs(a.grains.x[a.pairs.i[p]] - a.grains.x[a.pairs.j[p]]) > 0.5 * a.walls.width);
  ASSERT_TRUE(seam);

  // One step of both, walls closing: copy q of source grain id n has id q * stride + n.
  for (System* s : {&a, &b}) advance(*s, s->walls.y_bottom + 1e-9, s->walls.y_top - 1e-9);
  std::map<std::int64_t, std::size_t> row;
  std::int64_t stride = 0;
  for (std::size_t k = 0; k < n; ++k) {
    row[a.grains.id[k]] = k;
    stride = std::max(stride, a.grains.id[k] + 1);
  }
  double fmax = 0.0, df = 0.0, dx = 0.0;
  for (std::size_t k = 0; k < b.grains.size(); ++k) {
    const std::int64_t q = b.grains.id[k] / stride;
    const std::size_t r = row.at(b.grains.id[k] % stride);
    fmax = std::max(fmax, std::hypot(a.grains.fx[r], a.grains.fy[r]));
    df = std::max({df, std::fabs(a.grains.fx[r] - b.grains.fx[k]), std::fabs(a.grains.fy[r] - b.grains.fy[k])});
    dx = std::max(dx, std::fabs(a.grains.x[r] + static_cast<double>(q) * a.walls.width - b.grains.x[k]));
  }
  // The copies differ from the source by the round-off of x + q W (1e-16 relative).
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(df, 1e-6 * fmax);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gs
