// Initial packings (Sec. II): random non-overlapping placement from a seed, and packings
// brought from elsewhere (CSV of x, y, r; a checkpoint).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "checkpoints/checkpoint.hpp"
#include "run_fixtures.hpp"
#include "sim/generate.hpp"
#include "app/packing_input.hpp"
#include "app/runner.hpp"
#include "app/snapshot.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

bool any_overlap(const Packing& p) {
  const Grains& g = p.grains;
  for (std::size_t a = 0; a < g.size(); ++a)
    for (std::size_t b = a + 1; b < g.size(); ++b) {
      double dx = g.x[a] - g.x[b];
      if (dx > 0.5 * p.walls.width) dx -= p.walls.width;
      if (dx < -0.5 * p.walls.width) dx += p.walls.width;
      const double dy = g.y[a] - g.y[b];
      if (std::hypot(dx, dy) < g.radius[a] + g.radius[b]) return true;
    }
  return false;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path f = fs::temp_directory_path() / ("gs-gen-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(f) << text;
  return f;
}

}  // namespace

TEST(RandomPacking, RadiiAreUniformInTheConfiguredRangeAndNoGrainsOverlap) {
  Config c = test::small_run_config(200);
  c.packing.polydispersity = 0.5;
  Rng rng(7);
  const Packing p = random_packing(c, rng);
  ASSERT_EQ(p.grains.size(), 200u);
  const double Rav = c.packing.mean_radius;
  double mean = 0;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const double r = p.grains.radius[k];
    EXPECT_GE(r, Rav * 0.5);
    EXPECT_LE(r, Rav * 1.5);
    // Inside the box: not through a wall, x in [0, W).
    EXPECT_GE(p.grains.y[k] - r, p.walls.y_bottom);
    EXPECT_LE(p.grains.y[k] + r, p.walls.y_top);
    EXPECT_GE(p.grains.x[k], 0.0);
    EXPECT_LT(p.grains.x[k], p.walls.width);
    mean += r / 200.0;
  }
  // Uniform on [0.5, 1.5] Rav: mean Rav, standard error of the mean Rav / sqrt(12 * 200) = 0.02 Rav.
  EXPECT_NEAR(mean, Rav, 4 * 0.0204 * Rav);
  EXPECT_FALSE(any_overlap(p));
  EXPECT_DOUBLE_EQ(p.walls.width, 20.0 * Rav);
}

TEST(RandomPacking, SameSeedSamePackingOtherSeedOtherPacking) {
  const Config c = test::small_run_config();
  Rng a(3), b(3), d(4);
  const Packing pa = random_packing(c, a), pb = random_packing(c, b), pd = random_packing(c, d);
  EXPECT_EQ(pa.grains.x, pb.grains.x);
  EXPECT_EQ(pa.grains.radius, pb.grains.radius);
  EXPECT_NE(pa.grains.x, pd.grains.x);
  EXPECT_EQ(a.state(), b.state());
}

TEST(RandomPacking, GeneratorStateRoundTripsThroughText) {
  Rng a(11);
  a.uniform();
  Rng b(0);
  b.set_state(a.state());
  EXPECT_EQ(a.uniform(), b.uniform());
  EXPECT_THROW(b.set_state("not a state"), std::invalid_argument);
}

TEST(CsvPacking, ReadsXYRWithHeaderAndComments) {
  const Config c = test::small_run_config();  // box 20 x 40 Rav = 0.4 x 0.8 m
  const fs::path f = write_file("ok.csv", "# two grains\nx,y,r\n0.1, 0.1, 0.02\n0.3,0.5,0.03\n");
  const Packing p = read_csv_packing(f.string(), c);
  ASSERT_EQ(p.grains.size(), 2u);
  EXPECT_DOUBLE_EQ(p.grains.x[1], 0.3);
  EXPECT_DOUBLE_EQ(p.grains.radius[1], 0.03);
  EXPECT_EQ(p.grains.id[1], 1);
  fs::remove(f);
}

TEST(CsvPacking, BadLinesAreRefusedNamingFileAndLine) {
  const Config c = test::small_run_config();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"x,y,r\n0.1,0.1\n", ":2: 2 columns, expected 3: x, y, r [m]"},
      {"0.1,0.1,-0.02\n", ":1: grain 0: radius = -0.02 m is not positive"},
      {"0.1,0.01,0.02\n", ":1: grain 0 crosses the bottom wall y = 0 m by 0.5 of its radius"},  // y - r < 0
  };
  for (const auto& [text, expected] : cases) {
    const fs::path f = write_file("bad.csv", text);
    try {
      read_csv_packing(f.string(), c);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const PackingError& e) {
      EXPECT_NE(std::string(e.what()).find(f.string() + expected), std::string::npos) << e.what();
    }
    fs::remove(f);
  }
  EXPECT_THROW(read_csv_packing("/nonexistent.csv", c), PackingError);
}

TEST(CheckpointPacking, ARunStartsFromAnotherRunsCheckpoint) {
  // A run compacted by the simulator is handed to a new run as its packing: the grains and
  // the box come across as they were.
  const fs::path first = test::fresh_dir("source");
  RunOptions o;
  o.progress = false;
  o.stop_after_cycle = 0;
  ASSERT_EQ(run_new(test::small_run_config(), first, o), 0);
  const fs::path cp = first / "checkpoints" / "cycle-0000.h5";
  const ckpt::Checkpoint c = ckpt::read(cp);
  const Packing p = packing_from_checkpoint(c, cp.string());
  const auto& x = c.group("state/grains").doubles("x", "/state/grains");
  EXPECT_EQ(to_vector(p.grains.x), x);
  EXPECT_DOUBLE_EQ(p.walls.y_top, c.group("state/walls").real("y_top", "/state/walls"));

  Config second = test::small_run_config();
  second.packing.file = cp.string();
  const fs::path run = test::fresh_dir("from-checkpoint");
  ASSERT_EQ(run_new(second, run, o), 0);
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0000.h5"));
  fs::remove_all(first);
  fs::remove_all(run);
}

// Z order: on a 32 x 32 lattice of grains (one per cell, ids in scrambled order), rows
// 256 q .. 256 q + 255 are exactly the grains of one 16 x 16 quadrant (the first level of the
// Morton curve), and within it the first 64 rows one 8 x 8 sub-quadrant: the tiles of
// consecutive rows are compact patches. Every column moves with its row (a permutation).
TEST(SpatialSort, RowsFollowTheZCurveAndColumnsMoveTogether) {
  Grains g;
  const int side = 32;
  const double cell = 1.0;
  g.resize(side * side);
  for (int k = 0; k < side * side; ++k) {
    const int scrambled = (k * 389) % (side * side);  // 389 is prime: a permutation of 0..1023
    g.id[k] = scrambled;
    g.x[k] = (scrambled % side + 0.5) * cell;
    g.y[k] = (scrambled / side + 0.5) * cell;
    g.radius[k] = 0.4 + 1e-4 * scrambled;  // a column that must move with its row
  }
  Walls w;
  w.width = side * cell;
  w.y_bottom = 0.0;
  w.y_top = side * cell;
  sort_spatially(g, w, cell);
  std::vector<bool> seen(side * side, false);
  for (int r = 0; r < side * side; ++r) {
    const auto id = g.id[r];
    ASSERT_FALSE(seen[id]) << "id " << id << " twice";
    seen[id] = true;
    EXPECT_DOUBLE_EQ(g.x[r], (id % side + 0.5) * cell);
    EXPECT_DOUBLE_EQ(g.y[r], (id / side + 0.5) * cell);
    EXPECT_DOUBLE_EQ(g.radius[r], 0.4 + 1e-4 * id);
    const int cx = static_cast<int>(id % side), cy = static_cast<int>(id / side);
    // Quadrant q = 0..3 in Z order: (x low, y low), (x high, y low), (x low, y high), (x high, y high).
    const int q = (cx >= 16 ? 1 : 0) + (cy >= 16 ? 2 : 0);
    EXPECT_EQ(r / 256, q) << "row " << r << " cell (" << cx << ", " << cy << ")";
    if (r < 64) {
      EXPECT_TRUE(cx < 8 && cy < 8) << "row " << r;
    }
  }
}
