// Packings from files are checked as strictly as configurations (app/packing_input.hpp): every
// number whole, exactly the expected columns, finite values, x wrapped into [0, W), grains
// inside the walls, radii of the configuration, no coincident grains and no overlap above
// packing.max_initial_overlap, the same for a CSV, a LAMMPS data file and a checkpoint; a
// refused packing exits 2 naming the file and the line, and writes nothing. Checkpoints of
// this project's own runs pass.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "run_fixtures.hpp"
#include "shell_fixture.hpp"
#include "sim/generate.hpp"
#include "app/lammps.hpp"
#include "app/packing_file.hpp"
#include "app/packing_input.hpp"
#include "app/runner.hpp"
#include "app/snapshot.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

// A scratch directory of this test process.
fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("gs-packing-input-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path f = scratch() / name;
  std::ofstream(f) << text;
  return f;
}

// The message a CSV packing is refused with ("" if it is accepted), in the box of
// test::small_run_config: W = 20 Rav = 0.4 m, walls at y = 0 and 40 Rav = 0.8 m, radii
// Rav [0.5, 1.5] = [0.01, 0.03] m.
std::string csv_refusal(const std::string& text, const Config& c = test::small_run_config()) {
  const fs::path f = write_file("p.csv", text);
  try {
    read_csv_packing(f.string(), c);
    return "";
  } catch (const PackingError& e) {
    return e.what();
  }
}

// The message with the scratch directory's path cut off, so that cases read as the file does.
std::string local(const std::string& message) {
  const std::string dir = scratch().string() + "/";
  std::string m = message;
  for (auto p = m.find(dir); p != std::string::npos; p = m.find(dir)) m.erase(p, dir.size());
  return m;
}

// The refusal of a CSV's pair: grains a and b on lines la < lb, overlapping by `by`.
std::string overlap_refusal(int a, int la, int b, int lb, const std::string& by, const std::string& limit = "0.25") {
  return "p.csv:" + std::to_string(lb) + ": grains " + std::to_string(a) + " (line " + std::to_string(la) + ") and " +
         std::to_string(b) + " (line " + std::to_string(lb) + ") overlap by " + by +
         " of the smaller radius (packing.max_initial_overlap = " + limit + ")";
}

std::string sim_binary() { return std::string(GS_BINARY_DIR) + "/app/granular-sim"; }

// A configuration file of the small test box whose packing.file is `packing`.
fs::path config_file(const std::string& name, const fs::path& packing) {
  return write_file(name, "[packing]\ngrains = 100\nwidth = 20.0\nheight = 40.0\nfile = \"" + packing.string() +
                              "\"\n");
}

// The largest overlap of a checkpoint's /state/contacts, as a fraction of the pair's smaller
// radius, and of its grain-wall contacts, of the grain's radius.
double largest_relative_overlap(const ckpt::Checkpoint& c) {
  const auto& g = c.group("state/grains");
  const auto& r = g.doubles("radius", "/state/grains");
  const auto& cs = c.group("state/contacts");
  const auto& i = cs.integers("i", "/state/contacts");
  const auto& j = cs.integers("j", "/state/contacts");
  const auto& ov = cs.doubles("overlap", "/state/contacts");
  double worst = 0.0;
  for (std::size_t q = 0; q < ov.size(); ++q) worst = std::max(worst, ov[q] / std::min(r[i[q]], r[j[q]]));
  for (const char* wall : {"wall_overlap_bottom", "wall_overlap_top"}) {
    const auto& w = g.doubles(wall, "/state/grains");
    for (std::size_t k = 0; k < w.size(); ++k) worst = std::max(worst, w[k] / r[k]);
  }
  return worst;
}

class PackingInput : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove_all(scratch()); }
};

}  // namespace

// ---------------------------------------------------------------------------- the cases of the issue

TEST_F(PackingInput, OverlapOfOneAndAHalfRadiiIsRefusedNamingBothGrainsTheirLinesAndTheOverlap) {
  // Two grains of r = 0.02 m, centres 0.01 m apart: overlap 2 r - d = 0.03 m = 1.5 r.
  EXPECT_EQ(local(csv_refusal("x,y,r\n0.1,0.1,0.02\n0.3,0.5,0.02\n0.11,0.1,0.02\n")),
            overlap_refusal(0, 2, 2, 4, "1.5"));
  // Of two unequal grains the smaller radius counts: r = 0.03 and 0.01 m, 0.035 m apart:
  // 0.005 m = 0.5 of 0.01 m.
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.03\n0.135,0.1,0.01\n")),
            overlap_refusal(0, 1, 1, 2, "0.5"));
}

TEST_F(PackingInput, OverlapsUpToTheLimitPassAndTheLimitIsTheConfigurationKey) {
  // 0.02 m grains 0.036 m apart: overlap 0.004 m = 0.2 r, under the default 0.25.
  EXPECT_EQ(csv_refusal("0.1,0.1,0.02\n0.136,0.1,0.02\n"), "");
  Config strict = test::small_run_config();
  strict.packing.max_initial_overlap = 0.1;
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02\n0.136,0.1,0.02\n", strict)),
            overlap_refusal(0, 1, 1, 2, "0.2", "0.1"));
}

TEST_F(PackingInput, ManyOverlapsAreCountedAndTheLargestNamed) {
  // Three pairs above 0.25: 0.3 r, 1.0 r and 0.5 r; the first in file order is named.
  const std::string m = local(csv_refusal("0.05,0.1,0.02\n0.084,0.1,0.02\n"       // 0.006 m = 0.3 r
                                          "0.2,0.3,0.02\n0.22,0.3,0.02\n"         // 0.02 m = 1.0 r
                                          "0.3,0.6,0.02\n0.33,0.6,0.02\n"));      // 0.01 m = 0.5 r
  EXPECT_EQ(m, overlap_refusal(0, 1, 1, 2, "0.3") + "; 3 pairs exceed it, the most grains 2 (line 3) and 3 (line 4) by 1");
}

TEST_F(PackingInput, CoincidentGrainsAreRefusedWhateverTheLimit) {
  // At one centre the contact normal is undefined (the engine would divide by d = 0: NaN).
  Config lax = test::small_run_config();
  lax.safety.max_overlap = 2.0;
  lax.packing.max_initial_overlap = 2.0;  // equal radii at d = 0 overlap by exactly 2
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02\n0.3,0.3,0.02\n0.1,0.1,0.02\n", lax)),
            "p.csv:3: grains 0 (line 1) and 2 (line 3) coincide: both centres at (0.1, 0.1) m, where no "
            "contact normal exists");
}

TEST_F(PackingInput, AFourthColumnIsRefused) {
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02\n0.3,0.3,0.02,7\n")), "p.csv:2: 4 columns, expected 3: x, y, r [m]");
  EXPECT_EQ(local(csv_refusal("0.1 0.1 0.02 7\n")), "p.csv:1: 4 columns, expected 3: x, y, r [m]");
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02,\n")), "p.csv:1: 4 columns, expected 3: x, y, r [m]");
  EXPECT_EQ(local(csv_refusal("0.1,,0.02\n")), "p.csv:1: column 2 (y) is empty");
  EXPECT_EQ(local(csv_refusal("x,y,r,id\n")), "p.csv:1: 4 column names, expected 3: x, y, r [m]");
}

TEST_F(PackingInput, ANumberWithTrailingCharactersIsRefusedNamingTheColumn) {
  EXPECT_EQ(local(csv_refusal("# x, y, r [m]\nx,y,r\n0.1,0.1,0.02\n\n0.2,0.3,0.02\n0.3,0.5,0.02\n0.1,0.02abc,0.02\n")),
            "p.csv:7: column 2 (y): '0.02abc' is not a number");
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02x\n")), "p.csv:1: column 3 (r): '0.02x' is not a number");
  EXPECT_EQ(local(csv_refusal("0x1p-3,0.1,0.02\n")), "p.csv:1: column 1 (x): '0x1p-3' is not a number");
  // A number after a header is not a header: the first line only, and only names.
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02\nx,y,r\n")), "p.csv:2: column 1 (x): 'x' is not a number");
  // A comment may follow the numbers.
  EXPECT_EQ(csv_refusal("0.1,0.1,0.02  # the first grain\n"), "");
}

TEST_F(PackingInput, NonFiniteValuesAreRefusedSayingWhich) {
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.02\nnan,0.3,0.02\n")), "p.csv:2: column 1 (x): 'nan' is not a finite number");
  EXPECT_EQ(local(csv_refusal("0.1,inf,0.02\n")), "p.csv:1: column 2 (y): 'inf' is not a finite number");
  EXPECT_EQ(local(csv_refusal("0.1,0.1,1e999\n")), "p.csv:1: column 3 (r): '1e999' is not a finite number");
}

TEST_F(PackingInput, APeriodicLatticeWithItsLastDiskAtXEqualWWrapsToZero) {
  // Ten touching disks of r = 0.02 m along x at x = 0.04 k, k = 1..10, in W = 0.4 m: the last
  // sits at x = W, which is x = 0, touching the first (at 0.04) and the ninth (at 0.36) across
  // the periodic seam.
  std::string text;
  for (int k = 1; k <= 10; ++k) text += std::to_string(0.04 * k) + ",0.1,0.02\n";
  const fs::path f = write_file("lattice.csv", text);
  const Packing p = read_csv_packing(f.string(), test::small_run_config());
  ASSERT_EQ(p.grains.size(), 10u);
  EXPECT_EQ(p.grains.x[9], 0.0);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_GE(p.grains.x[k], 0.0);
    EXPECT_LT(p.grains.x[k], p.walls.width);
  }
  // Any x is a place of the periodic box: one period further is the same place.
  const fs::path g = write_file("shifted.csv", "-0.3,0.1,0.02\n0.5,0.3,0.02\n");
  const Packing q = read_csv_packing(g.string(), test::small_run_config());
  EXPECT_NEAR(q.grains.x[0], 0.1, 1e-15);
  EXPECT_NEAR(q.grains.x[1], 0.1, 1e-15);
}

TEST_F(PackingInput, OverlapsAcrossThePeriodicSeamAreFound) {
  // x = 0.005 and x = W - 0.005 are 0.01 m apart through the seam: overlap 1.5 r. One of
  // them was given beyond W and wrapped; the message says so, as it may be a wrong box.
  EXPECT_EQ(local(csv_refusal("0.005,0.1,0.02\n0.395,0.1,0.02\n")),
            overlap_refusal(0, 1, 1, 2, "1.5"));
  EXPECT_EQ(local(csv_refusal("0.005,0.1,0.02\n0.795,0.1,0.02\n")),
            overlap_refusal(0, 1, 1, 2, "1.5") + "; grain 1's x = 0.795 m was outside [0, W) = [0, 0.4) m "
                                                 "and wrapped into it (the configured box: packing.width x "
                                                 "packing.height Rav)");
}

TEST_F(PackingInput, GrainsOutsideTheWallsAreRefused) {
  // The wall overlap as the engine measures it: (y_bottom - (y - r)) / r, here 0.2 under 0.25.
  EXPECT_EQ(csv_refusal("0.1,0.016,0.02\n"), "");  // 0.004 m = 0.2 r into the bottom wall
  const std::string box = "the configured box: packing.width x packing.height Rav";
  const std::pair<std::string, std::string> cases[] = {
      {"0.1,0.1,0.02\n0.1,0.01,0.02\n", "p.csv:2: grain 1 crosses the bottom wall y = 0 m by 0.5 of its radius "
                                       "(y = 0.01 m, r = 0.02 m; packing.max_initial_overlap = 0.25; " + box + ")"},
      {"0.1,0.79,0.02\n", "p.csv:1: grain 0 crosses the top wall y = 0.8 m by 0.5 of its radius (y = 0.79 m, "
                          "r = 0.02 m; packing.max_initial_overlap = 0.25; " + box + ")"},
      {"0.1,0.9,0.02\n", "p.csv:1: grain 0: its centre y = 0.9 m is not between the walls y = 0 and 0.8 m (" + box + ")"},
      {"0.1,-0.1,0.02\n", "p.csv:1: grain 0: its centre y = -0.1 m is not between the walls y = 0 and 0.8 m (" + box +
                              ")"},
  };
  for (const auto& [text, expected] : cases) EXPECT_EQ(local(csv_refusal(text)), expected) << text;
}

TEST_F(PackingInput, RadiiOutsideTheConfigurationAreRefusedNamingTheKeysToChange) {
  // Radii Rav [1 - delta, 1 + delta] = [0.01, 0.03] m; a file of radii 0.04 and 0.06 m (a
  // packing of Rav = 0.05 m, delta = 0.2) is named with the keys that would fit it.
  EXPECT_EQ(local(csv_refusal("0.1,0.1,0.04\n0.25,0.3,0.06\n")),
            "p.csv:1: grain 0: radius 0.04 m is outside the configuration's radii Rav [1 - delta, 1 + delta] = "
            "[0.01, 0.03] m (packing.mean_radius = 0.02 m, packing.polydispersity = 0.5); the file's radii "
            "span [0.04, 0.06] m: set packing.mean_radius = 0.05 and packing.polydispersity = 0.2 to match it");
  EXPECT_EQ(local(csv_refusal("0.1,0.1,-0.02\n")), "p.csv:1: grain 0: radius = -0.02 m is not positive");
  // The rounding of six printed digits passes: 0.0300000 + 1e-7 is 0.03 to 3e-6 relative.
  EXPECT_EQ(csv_refusal("0.1,0.1,0.0300001\n0.2,0.1,0.00999999\n"), "");
}

TEST_F(PackingInput, AnInitialOverlapAboveTheRunsFailureBoundIsAConfigurationError) {
  EXPECT_THROW(parse_config("[packing]\nmax_initial_overlap = 1.5\n", "c.toml"), ConfigError);
  EXPECT_NO_THROW(parse_config("[packing]\nmax_initial_overlap = 1.5\n[safety]\nmax_overlap = 1.5\n", "c.toml"));
  EXPECT_THROW(parse_config("[packing]\nmax_initial_overlap = -0.1\n", "c.toml"), ConfigError);
  EXPECT_EQ(Config{}.packing.max_initial_overlap, 0.25);
}

// ---------------------------------------------------------------------------- the same rules, every format

TEST_F(PackingInput, LammpsDataFilesAreCheckedByTheSameRulesNamingAtomsAndLines) {
  const std::string head = "title\n3 atoms\n0 0.4 xlo xhi\n0 0.8 ylo yhi\n-0.1 0.1 zlo zhi\n\nAtoms # sphere\n\n";
  const auto refusal = [&](const std::string& atoms) {
    const fs::path f = write_file("p.data", head + atoms);
    try {
      read_lammps_packing(f.string(), test::small_run_config());
      return std::string();
    } catch (const PackingError& e) {
      return local(e.what());
    }
  };
  // Atom IDs 5, 9, 2 on lines 9, 10, 11; atoms 9 and 2 overlap by 1.5 r.
  EXPECT_EQ(refusal("5 1 0.04 2650 0.3 0.5 0\n9 1 0.04 2650 0.1 0.1 0\n2 1 0.04 2650 0.11 0.1 0\n"),
            "p.data:11: atoms 9 (line 10) and 2 (line 11) overlap by 1.5 of the smaller radius "
            "(packing.max_initial_overlap = 0.25)");
  EXPECT_EQ(refusal("5 1 0.04 2650 0.3 0.5 0\n9 1 0.04 2650 0.1 0.1 0\n2 1 0.04 2650 0.1 0.1 0\n"),
            "p.data:11: atoms 9 (line 10) and 2 (line 11) coincide: both centres at (0.1, 0.1) m, where no "
            "contact normal exists");
  EXPECT_EQ(refusal("5 1 0.04 2650 0.3 0.5 0\n9 1 0.04 2650 0.1 0.1 0\n2 1 0.04 2650 0.2 nan 0\n"),
            "p.data:11: column 6 (y): 'nan' is not a finite number");
  EXPECT_EQ(refusal("5 1 0.04 2650 0.3 0.5 0\n9 1 0.12 2650 0.1 0.3 0\n2 1 0.04 2650 0.2 0.1 0\n"),
            "p.data:10: atom 9: radius 0.06 m is outside the configuration's radii Rav [1 - delta, 1 + delta] = "
            "[0.01, 0.03] m (packing.mean_radius = 0.02 m, packing.polydispersity = 0.5); the file's radii "
            "span [0.02, 0.06] m: set packing.mean_radius = 0.04 and packing.polydispersity = 0.5 to match it");
  // x = xhi is xlo: wrapped, as LAMMPS's read_data remaps a periodic coordinate.
  EXPECT_EQ(refusal("5 1 0.04 2650 0.3 0.5 0\n9 1 0.04 2650 0.4 0.1 0\n2 1 0.04 2650 0.2 0.1 0\n"), "");
}

TEST_F(PackingInput, CheckpointsAreCheckedByTheSameRulesNamingRows) {
  // A packing written as a checkpoint's /state by a run, then spoilt in memory.
  const fs::path run = scratch() / "run";
  ASSERT_EQ(run_new(test::small_run_config(), run, test::quiet(1, 0)), 0);
  const fs::path cp = run / "checkpoints" / "cycle-0000.h5";
  const ckpt::Checkpoint good = ckpt::read(cp);
  const Config cfg = test::small_run_config();
  EXPECT_NO_THROW(packing_from_checkpoint(good, cp.string(), cfg));
  const auto refusal = [&](auto spoil) {
    ckpt::Checkpoint c = good;
    spoil([&](const char* name) -> std::vector<double>& {
      return std::get<std::vector<double>>(c.groups.at("state/grains").columns.at(name));
    });
    try {
      packing_from_checkpoint(c, "cp.h5", cfg);
      return std::string();
    } catch (const PackingError& e) {
      return std::string(e.what());
    }
  };
  const auto& g = good.group("state/grains");
  const auto& id = g.integers("id", "/state/grains");
  const std::string id3 = std::to_string(id[3]), id4 = std::to_string(id[4]);
  EXPECT_EQ(refusal([](auto column) { column("x")[3] = NAN; }),
            "cp.h5:/state/grains/x row 3: grain " + id3 + ": x = nan is not a finite number");
  char centre[64];
  std::snprintf(centre, sizeof centre, "(%.6g, %.6g)", g.doubles("x", "/state/grains")[3],
                g.doubles("y", "/state/grains")[3]);
  EXPECT_EQ(refusal([](auto column) {
              column("x")[4] = column("x")[3];
              column("y")[4] = column("y")[3];
            }),
            "cp.h5:/state/grains: grains " + id3 + " (row 3) and " + id4 + " (row 4) coincide: both centres at " +
                centre + " m, where no contact normal exists");
  EXPECT_NE(refusal([](auto column) { column("radius")[3] = 0.1; })
                .find("cp.h5:/state/grains/radius row 3: grain " + id3 + ": radius 0.1 m is outside"),
            std::string::npos);
}

// ---------------------------------------------------------------------------- this project's own runs

TEST_F(PackingInput, CheckpointsOfALoadedRunAreAcceptedAsPackings) {
  // A run of 100 grains compacted and cycled three times: its checkpoints hold the overlaps of
  // a loaded packing (a few percent of a radius; up to 0.09 in runs of 1000 grains at delta 0
  // to 0.7), under packing.max_initial_overlap = 0.25, so each is a packing of the same
  // configuration, read and checked as a run and `check` read it.
  const Config cfg = test::small_run_config(100);
  const fs::path run = scratch() / "loaded";
  ASSERT_EQ(run_new(cfg, run, test::quiet()), 0);
  int checked = 0;
  double worst = 0.0;
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) {
    if (e.path().extension() != ".h5") continue;
    const ckpt::Checkpoint c = ckpt::read(e.path());
    worst = std::max(worst, largest_relative_overlap(c));
    Config from = cfg;
    from.packing.file = e.path().string();
    const Packing p = read_packing_file(from);
    EXPECT_EQ(p.grains.size(), 100u) << e.path();
    ++checked;
  }
  EXPECT_EQ(checked, 4);  // cycles 0 to 3
  EXPECT_GT(worst, 0.01) << "the checkpoints hold a loaded packing's overlaps";
  EXPECT_LT(worst, cfg.packing.max_initial_overlap);
  // And the command line agrees.
  const fs::path last = run / "checkpoints" / "cycle-0003.h5";
  const test::Result r = test::shell(sim_binary() + " check " + config_file("loaded.toml", last).string());
  EXPECT_EQ(r.code, 0) << r.output;
}

// ---------------------------------------------------------------------------- the command line

TEST_F(PackingInput, ARefusedPackingExitsTwoNamingFileAndLineAndWritesNoRunDirectory) {
  const fs::path csv = write_file("bad.csv", "x,y,r\n0.1,0.1,0.02\n0.11,0.1,0.02\n");
  const fs::path config = config_file("bad.toml", csv);
  const fs::path out = scratch() / "never";
  // stderr alone (stdout to /dev/null): the message is the error stream's.
  const test::Result r =
      test::shell("{ " + sim_binary() + " run " + config.string() + " --out " + out.string() + " --quiet 2>&1 >/dev/null; }");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(csv.string() + ":3: grains 0 (line 2) and 1 (line 3) overlap by 1.5 of the smaller radius"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  // `check` refuses it the same way, and prints no configuration.
  const test::Result c = test::shell(sim_binary() + " check " + config.string());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.output.find(csv.string() + ":3: grains 0 (line 2) and 1 (line 3)"), std::string::npos) << c.output;
  EXPECT_EQ(c.output.find("[packing]"), std::string::npos) << c.output;
}

TEST_F(PackingInput, CheckRefusesAConfigurationWhosePackingFileDoesNotExist) {
  const fs::path missing = scratch() / "missing.csv";
  const test::Result r = test::shell(sim_binary() + " check " + config_file("missing.toml", missing).string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(missing.string() + ": no such file (packing.file = \"" + missing.string() + "\""),
            std::string::npos)
      << r.output;
  // A packing that passes: the resolved configuration is printed as before.
  const fs::path ok = write_file("ok.csv", "0.1,0.1,0.02\n0.3,0.5,0.03\n");
  const test::Result g = test::shell(sim_binary() + " check " + config_file("ok.toml", ok).string());
  EXPECT_EQ(g.code, 0) << g.output;
  EXPECT_NE(g.output.find("max_initial_overlap = 0.25"), std::string::npos) << g.output;
}
