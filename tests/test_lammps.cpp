// Packings moved to and from LAMMPS (app/lammps.hpp, docs/LAMMPS.md): the exported data file
// parses back to the same grains, the script carries this project's model in LAMMPS's units,
// and a bad data file is refused naming the file and the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "run_fixtures.hpp"
#include "sim/generate.hpp"
#include "app/lammps.hpp"
#include "sim/model.hpp"
#include "app/runner.hpp"
#include "sim/verlet.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path f = fs::temp_directory_path() / ("gs-lammps-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(f) << text;
  return f;
}

// A small packing as a system, with some motion so that the Velocities section is not zeros.
System small_system(const Config& c) {
  Rng rng(c.packing.seed);
  Packing p = random_packing(c, rng);
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    p.grains.vx[k] = 0.01 * static_cast<double>(k % 7) - 0.03;
    p.grains.vy[k] = -0.002 * static_cast<double>(k % 5);
    p.grains.omega[k] = 0.1 * static_cast<double>(k % 3) - 0.1;
  }
  const double r_min = *std::min_element(p.grains.radius.begin(), p.grains.radius.end());
  System s = make_system(make_model(c, r_min), std::move(p.grains), p.walls);
  // Walls somewhere else than y = 0, as after compaction.
  return s;
}

// Lines of a section of a data file: the entries after "NAME" up to the next blank line pair.
std::vector<std::vector<std::string>> section(const std::string& data, const std::string& name) {
  std::istringstream in(data);
  std::string line;
  while (std::getline(in, line) && line.rfind(name, 0) != 0) {}
  std::vector<std::vector<std::string>> rows;
  std::getline(in, line);  // the blank line after the keyword
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream ls(line);
    std::vector<std::string> w;
    for (std::string t; ls >> t;) w.push_back(t);
    rows.push_back(w);
  }
  return rows;
}

}  // namespace

TEST(LammpsExport, DataFileHoldsEveryGrainExactly) {
  const Config c = test::small_run_config();
  const System s = small_system(c);
  const LammpsFiles f = lammps_export(s, c, {}, "test");
  const auto atoms = section(f.data, "Atoms # sphere");
  const auto vel = section(f.data, "Velocities");
  ASSERT_EQ(atoms.size(), s.grains.size());
  ASSERT_EQ(vel.size(), s.grains.size());
  EXPECT_NE(f.data.find(std::to_string(s.grains.size()) + " atoms\n"), std::string::npos);
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    // id type diameter density x y z, printed with 17 digits: strtod gives the same doubles.
    ASSERT_EQ(atoms[k].size(), 7u);
    EXPECT_EQ(std::stoll(atoms[k][0]), static_cast<long long>(k + 1));
    EXPECT_EQ(std::strtod(atoms[k][2].c_str(), nullptr), 2.0 * s.grains.radius[k]);
    EXPECT_EQ(std::strtod(atoms[k][4].c_str(), nullptr), s.grains.x[k]);
    EXPECT_EQ(std::strtod(atoms[k][5].c_str(), nullptr), s.grains.y[k]);
    EXPECT_EQ(atoms[k][6], "0");
    // id vx vy vz wx wy wz: the disk spins about z.
    ASSERT_EQ(vel[k].size(), 7u);
    EXPECT_EQ(std::strtod(vel[k][1].c_str(), nullptr), s.grains.vx[k]);
    EXPECT_EQ(std::strtod(vel[k][2].c_str(), nullptr), s.grains.vy[k]);
    EXPECT_EQ(std::strtod(vel[k][6].c_str(), nullptr), s.grains.omega[k]);
  }
}

TEST(LammpsExport, ScriptCarriesTheModelInLammpsUnits) {
  const Config c;  // the paper packing: Rav = 0.02 m, rho = 2650, kn = 191.30e9, e = 0.7
  System s = small_system(test::small_run_config());
  s.model = make_model(c, 0.01);
  const LammpsModel l = lammps_model(s, c, {});
  // Two average grains: m_av = rho pi Rav^2 = 2650 pi 4e-4 = 3.3301 kg/m, m_eff = 1.6650 kg/m;
  // zeta(e = 0.7) = 0.1222 (docs/MODEL.md), so LAMMPS's gamma_n = 2 zeta sqrt(kn / m_eff)
  // = 0.2444 sqrt(1.913e11 / 1.6650) = 0.2444 x 3.3897e5 = 8.28e4 1/s, and m_eff gamma_n is
  // this project's dashpot 2 zeta sqrt(kn m_eff) of that pair.
  EXPECT_NEAR(l.gamma_n, 8.28e4, 0.01e4);
  const double m_eff = 0.5 * 2650.0 * std::numbers::pi * 0.02 * 0.02;
  EXPECT_NEAR(m_eff * l.gamma_n, 2.0 * s.model.zeta * std::sqrt(c.contact.normal_stiffness * m_eff), 1e-9 * m_eff * l.gamma_n);
  EXPECT_DOUBLE_EQ(l.gamma_t, 0.5 * l.gamma_n);  // damping.tangential_fraction
  // A wall takes the whole grain mass: gamma per mass of an average grain, smaller by sqrt(2).
  EXPECT_NEAR(l.wall_gamma_n, l.gamma_n / std::sqrt(2.0), 1e-9 * l.gamma_n);
  EXPECT_EQ(l.mu, 0.3);
  LammpsOptions o;
  o.wall_speed = 0.05;
  const LammpsModel moving = lammps_model(s, c, o);
  EXPECT_EQ(moving.v_bottom, 0.05);
  EXPECT_EQ(moving.v_top, -0.05);
  const std::string in = lammps_export(s, c, o, "test").input;
  for (const char* needle : {"pair_style gran/hooke/history 191300000000 183320000000 ", "limit_damping",
                             "fix integrate all nve/sphere disc", "fix plane all enforce2d", "set group all density/disc",
                             "neigh_modify every 1 delay 0 check yes", "neighbor 0.0040000000000000001 bin",
                             "wall/gran/region hooke/history", "variable vb index 0.050000000000000003",
                             "read_data granular.data"})
    EXPECT_NE(in.find(needle), std::string::npos) << needle;
}

TEST(LammpsImport, ExportThenImportGivesTheSamePositionsAndRadii) {
  const Config c = test::small_run_config();
  System s = small_system(c);
  s.walls.y_bottom = -0.01;  // walls away from y = 0, as after compaction
  const LammpsFiles f = lammps_export(s, c, {}, "test");
  const fs::path file = write_file("round.data", f.data);
  const Packing p = read_lammps_packing(file.string(), c);
  EXPECT_EQ(p.grains.x, s.grains.x);
  EXPECT_EQ(p.grains.y, s.grains.y);
  EXPECT_EQ(p.grains.radius, s.grains.radius);
  EXPECT_EQ(p.walls.width, s.walls.width);
  EXPECT_EQ(p.walls.y_bottom, -0.01);
  EXPECT_EQ(p.walls.y_top, s.walls.y_top);
  EXPECT_EQ(p.grains.id[5], 5);
  fs::remove(file);
}

TEST(LammpsImport, AtomsInAnyOrderComeBackSortedById) {
  const Config c = test::small_run_config();
  const fs::path f = write_file("order.data",
                                "title\n\n2 atoms\n1 atom types\n0 0.4 xlo xhi\n0 0.8 ylo yhi\n-0.1 0.1 zlo zhi\n\n"
                                "Masses\n\n1 1.0\n\nAtoms # sphere\n\n"
                                "7 1 0.06 2650 0.3 0.5 0.0 0 0 0\n3 1 0.04 2650 0.1 0.1 0\n");
  const Packing p = read_lammps_packing(f.string(), c);
  ASSERT_EQ(p.grains.size(), 2u);
  EXPECT_EQ(p.grains.radius[0], 0.02);
  EXPECT_EQ(p.grains.x[1], 0.3);
  fs::remove(f);
}

TEST(LammpsImport, BadFilesAreRefusedNamingFileAndLine) {
  const Config c = test::small_run_config();  // skin 0.2 Rav = 0.004 m
  const std::string head = "title\n2 atoms\n0 0.4 xlo xhi\n0 0.8 ylo yhi\n-0.1 0.1 zlo zhi\n\n";
  const std::string ok1 = "1 1 0.04 2650 0.1 0.1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "Atoms # atomic\n\n1 1 0.1 0.1 0\n2 1 0.2 0.2 0\n", ":7: atom style 'atomic'"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2\n", ":10: 5 columns, expected an atom of atom_style sphere"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2 0.2 0 0\n", ":10: 8 columns, expected"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2x 0.2 0\n", ":10: column 5 (x): '0.2x' is not a number"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2 inf 0\n", ":10: column 6 (y): 'inf' is not a finite number"},
      {head + "Atoms\n\n" + ok1 + "2.0 1 0.04 2650 0.2 0.2 0\n", ":10: column 1 (id): '2.0' is not an integer"},
      {head + "Atoms\n\n" + ok1 + "2 1 -0.04 2650 0.2 0.2 0\n", ":10: atom 2: radius = -0.02 m is not positive"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2 0.9 0\n", ":10: atom 2: its centre y = 0.9 m is not between"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.5 0.1 0\n",  // x = 0.5 wraps to 0.1, onto atom 1
       ":10: atoms 1 (line 9) and 2 (line 10) overlap by 2 of the smaller radius (packing.max_initial_overlap = "
       "0.25); atom 2's x = 0.5 m was outside [0, W) = [0, 0.4) m and wrapped into it"},
      {head + "Atoms\n\n" + ok1 + "2 1 0.04 2650 0.2 0.2 0.3\n", ":10: z = 0.3: a 2D packing needs z = 0"},
      {head + "Atoms\n\n" + ok1 + "1 1 0.04 2650 0.2 0.2 0\n", ":10: atom ID 1 repeats line 9"},
      {head + "Atoms\n\n" + ok1, ": Atoms (line 7) has 1 entries, the header says 2 atoms"},
      {head + "Bonds\n\n1 1 1 2\n", ":7: section Bonds is not part of a packing"},
      {"title\n2 atoms\n0.4 0 xlo xhi\n", ":3: xlo must be below xhi"},
      {"title\n2 atoms\n0 0.4 xlo xhi\n0 0.8 ylo yhi\n0 0 0 xy xz yz\n", ":5: a triclinic box"},
      {"title\n2 atoms\n0 0.4 xlo xhi\nnonsense here\n", ":4: unrecognised header line"},
      {"title\n0 0.4 xlo xhi\n0 0.8 ylo yhi\n\nAtoms\n\n", ": header has no 'N atoms' line"},
      {"title\n1 atoms\n0 0.1 xlo xhi\n0 0.8 ylo yhi\n\nAtoms\n\n1 1 0.06 2650 0.05 0.2 0\n",
       ": the box width W = 0.1 m (the file's box: xlo xhi, ylo yhi) is too narrow"},
  };
  for (const auto& [text, expected] : cases) {
    const fs::path f = write_file("bad.data", text);
    try {
      read_lammps_packing(f.string(), c);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const PackingError& e) {
      EXPECT_NE(std::string(e.what()).find(f.string() + expected), std::string::npos) << e.what();
    }
    fs::remove(f);
  }
  EXPECT_THROW(read_lammps_packing("/nonexistent.data", c), PackingError);
  EXPECT_TRUE(is_lammps_data_file("a/b.data"));
  EXPECT_TRUE(is_lammps_data_file("b.lmp"));
  EXPECT_FALSE(is_lammps_data_file("b.csv"));
}

TEST(LammpsImport, ARunStartsFromAnExportedPacking) {
  // Checkpoint -> LAMMPS data file -> a new run's packing: the grains arrive as they left.
  const fs::path first = test::fresh_dir("lammps-source");
  RunOptions o;
  o.progress = false;
  o.stop_after_cycle = 0;
  ASSERT_EQ(run_new(test::small_run_config(), first, o), 0);
  const fs::path out = test::fresh_dir("lammps-export");
  export_lammps((first / "checkpoints" / "cycle-0000.h5").string(), out.string(), {});
  ASSERT_TRUE(fs::exists(out / "granular.data"));
  ASSERT_TRUE(fs::exists(out / "in.granular"));
  Config second = test::small_run_config();
  second.packing.file = (out / "granular.data").string();
  const fs::path run = test::fresh_dir("lammps-import");
  ASSERT_EQ(run_new(second, run, o), 0);
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0000.h5"));
  fs::remove_all(first);
  fs::remove_all(out);
  fs::remove_all(run);
}
