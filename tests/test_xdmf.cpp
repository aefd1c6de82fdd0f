// XDMF sidecars: every reference points at a dataset that exists with the stated size, and
// the grids are the ones ParaView should show (grains as points, contacts as segments).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <unistd.h>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/persist.hpp"
#include "checkpoints/xdmf.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

std::vector<double> ramp(std::size_t n, double scale) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = scale * static_cast<double>(k);
  return v;
}

std::vector<std::int64_t> iota(std::size_t n) {
  std::vector<std::int64_t> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int64_t>(k);
  return v;
}

// A chain of n grains with a contact between neighbours, in the schema of docs/CHECKPOINT.md.
Checkpoint chain(std::size_t n, bool with_peak) {
  Checkpoint c;
  c.root["cycle"] = std::int64_t{with_peak ? 3 : 0};
  c.root["step"] = std::int64_t{120'000};
  c.root["time"] = 0.3;
  Group& g = c.groups["state/grains"];
  g.columns["id"] = iota(n);
  g.columns["x"] = ramp(n, 2e-3);
  g.columns["y"] = std::vector<double>(n, 1e-3);
  for (const char* name : {"vx", "vy", "omega", "fx", "fy", "torque", "wall_spring_bottom",
                           "wall_spring_top"})
    g.columns[name] = std::vector<double>(n, 0.0);
  g.columns["radius"] = std::vector<double>(n, 1e-3);
  g.columns["mass"] = std::vector<double>(n, 3e-3);
  g.columns["inertia"] = std::vector<double>(n, 1.5e-9);
  std::vector<std::int64_t> i = iota(n - 1), j(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) j[k] = i[k] + 1;
  c.groups["state/contacts"].columns = {{"i", i}, {"j", j}, {"spring", ramp(n - 1, 1e-7)}};
  c.groups["state/walls"].attributes["width"] = 2e-3 * static_cast<double>(n);
  c.groups["samples"].columns["step"] = iota(5);
  if (with_peak) {
    c.groups["peak"].attributes["time"] = 0.25;
    c.groups["peak/grains"].columns = {
        {"id", iota(n)}, {"x", ramp(n, 2e-3)}, {"y", ramp(n, 1e-4)}, {"radius", ramp(n, 1e-5)}};
    c.groups["peak/contacts"].columns = {{"i", i},
                                         {"j", j},
                                         {"normal_force", ramp(n - 1, 10.0)},
                                         {"tangential_force", ramp(n - 1, 1.0)},
                                         {"overlap", ramp(n - 1, 1e-6)},
                                         {"branch_x", std::vector<double>(n - 1, 2e-3)},
                                         {"branch_y", std::vector<double>(n - 1, 0.0)},
                                         {"normal_x", std::vector<double>(n - 1, 1.0)},
                                         {"normal_y", std::vector<double>(n - 1, 0.0)}};
    c.groups["peak/wall_contacts"].columns = {{"grain", std::vector<std::int64_t>{0}},
                                              {"wall", std::vector<std::int64_t>{0}},
                                              {"normal_force", std::vector<double>{1.0}}};
  }
  return c;
}

class XdmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gs-xdmf-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "checkpoints");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the pair as the engine does and returns the XMF text.
  std::string write_pair(const Checkpoint& c, const std::string& stem = "cycle-0003") {
    h5_ = dir_ / "checkpoints" / (stem + ".h5");
    xmf_ = dir_ / "checkpoints" / (stem + ".xmf");
    write_atomic(c, h5_);
    write_xdmf(c, h5_, xmf_);
    std::ifstream in(xmf_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_, h5_, xmf_;
};

struct Reference {
  std::size_t dimensions;
  std::string number_type, file, dataset;
};

std::vector<Reference> references(const std::string& xmf) {
  static const std::regex item(
      R"re(<DataItem Dimensions="(\d+)" NumberType="(\w+)" Precision="8" Format="HDF">([^:<]+):([^<]+)</DataItem>)re");
  std::vector<Reference> out;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator(); ++it)
    out.push_back({std::stoul((*it)[1]), (*it)[2], (*it)[3], (*it)[4]});
  return out;
}

std::vector<std::string> grid_names(const std::string& xmf) {
  static const std::regex grid(R"re(<Grid Name="([^"]+)")re");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), grid); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

// The text of one grid, from its opening tag to its closing tag.
std::string grid_text(const std::string& xmf, const std::string& name) {
  const std::size_t begin = xmf.find("<Grid Name=\"" + name + "\"");
  if (begin == std::string::npos) return {};
  return xmf.substr(begin, xmf.find("</Grid>", begin) - begin);
}

std::set<std::string> attribute_names(const std::string& grid, const std::string& center) {
  const std::regex attr("<Attribute Name=\"([^\"]+)\" AttributeType=\"Scalar\" Center=\"" + center + "\">");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(grid.begin(), grid.end(), attr); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1]);
  return out;
}

TEST_F(XdmfTest, XdmfReferencesExistingDatasets) {
  const std::string xmf = write_pair(chain(20, true));
  const Checkpoint stored = read(h5_);
  const auto refs = references(xmf);
  ASSERT_GT(refs.size(), 20u);
  for (const Reference& r : refs) {
    EXPECT_EQ(r.file, "cycle-0003.h5");
    const std::size_t slash = r.dataset.rfind('/');
    const Group& g = stored.group(r.dataset.substr(1, slash - 1));
    const auto column = g.columns.find(r.dataset.substr(slash + 1));
    ASSERT_NE(column, g.columns.end()) << r.dataset;
    const bool is_double = std::holds_alternative<std::vector<double>>(column->second);
    EXPECT_EQ(r.number_type, is_double ? "Float" : "Int") << r.dataset;
    EXPECT_EQ(r.dimensions, std::visit([](const auto& v) { return v.size(); }, column->second))
        << r.dataset;
  }
}

TEST_F(XdmfTest, XdmfDescribesStateAndPeakAsGrainAndContactGrids) {
  const std::string xmf = write_pair(chain(20, true));
  EXPECT_NE(xmf.find("<Xdmf Version=\"2.0\">"), std::string::npos);
  EXPECT_EQ(grid_names(xmf), (std::vector<std::string>{"state/grains", "state/contacts",
                                                       "peak/grains", "peak/contacts"}));
  EXPECT_NE(grid_text(xmf, "state/grains").find("<Time Value=\"0.3\"/>"), std::string::npos);
  // One time per file (the checkpoint's), so that a cycle-*.xmf series plays in order.
  EXPECT_NE(grid_text(xmf, "peak/grains").find("<Time Value=\"0.3\"/>"), std::string::npos);
}

TEST_F(XdmfTest, XdmfWithoutPeakDescribesOnlyTheState) {
  const std::string xmf = write_pair(chain(20, false), "cycle-0000");
  EXPECT_EQ(grid_names(xmf), (std::vector<std::string>{"state/grains", "state/contacts"}));
}

TEST_F(XdmfTest, GrainsArePointsWithEveryOtherColumnAsNodeAttribute) {
  const Checkpoint c = chain(20, true);
  const std::string grid = grid_text(write_pair(c), "state/grains");
  EXPECT_NE(grid.find("TopologyType=\"Polyvertex\" NumberOfElements=\"20\" NodesPerElement=\"1\""),
            std::string::npos);
  EXPECT_NE(grid.find("GeometryType=\"X_Y\""), std::string::npos);
  std::set<std::string> expected;
  for (const auto& [name, column] : c.group("state/grains").columns)
    if (name != "x" && name != "y") expected.insert(name);
  EXPECT_EQ(attribute_names(grid, "Node"), expected);
}

TEST_F(XdmfTest, ContactsAreSegmentsJoiningIAndJWithCellAttributes) {
  const std::string grid = grid_text(write_pair(chain(20, true)), "peak/contacts");
  EXPECT_NE(grid.find("TopologyType=\"Polyline\" NumberOfElements=\"19\" NodesPerElement=\"2\""),
            std::string::npos);
  EXPECT_NE(grid.find("Function=\"JOIN($0, $1)\" Dimensions=\"19 2\""), std::string::npos);
  EXPECT_LT(grid.find(":/peak/contacts/i<"), grid.find(":/peak/contacts/j<"));
  EXPECT_NE(grid.find(":/peak/grains/x<"), std::string::npos);  // points are the peak grains
  EXPECT_EQ(attribute_names(grid, "Cell"),
            (std::set<std::string>{"branch_x", "branch_y", "normal_force", "normal_x", "normal_y",
                                   "overlap", "tangential_force"}));
}

TEST_F(XdmfTest, EmptyContactTableIsLeftOut) {
  Checkpoint c = chain(20, false);
  c.groups["state/contacts"].columns = {{"i", std::vector<std::int64_t>{}},
                                        {"j", std::vector<std::int64_t>{}},
                                        {"spring", std::vector<double>{}}};
  EXPECT_EQ(grid_names(write_pair(c)), (std::vector<std::string>{"state/grains"}));
}

TEST_F(XdmfTest, XdmfReferencesTheCheckpointRelativeToItself) {
  const Checkpoint c = chain(5, false);
  const fs::path h5 = dir_ / "checkpoints" / "cycle-0001.h5";
  write_atomic(c, h5);
  fs::create_directories(dir_ / "views");
  write_xdmf(c, h5, dir_ / "views" / "cycle-0001.xmf");
  std::ifstream in(dir_ / "views" / "cycle-0001.xmf");
  const std::string xmf{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (const Reference& r : references(xmf)) EXPECT_EQ(r.file, "../checkpoints/cycle-0001.h5");
}

TEST_F(XdmfTest, XdmfLeavesNoTemporaryFileAndEscapesNames) {
  Checkpoint c = chain(5, false);
  c.groups["state/grains"].columns["a<b&c"] = std::vector<double>(5, 1.0);
  const std::string xmf = write_pair(c);
  EXPECT_FALSE(fs::exists(xmf_.string() + ".tmp"));
  EXPECT_NE(xmf.find("Name=\"a&lt;b&amp;c\""), std::string::npos);
}

// Each attribute's unit, where the checkpoint gives one, as an Information element before its
// data (escaped like any XML text); columns without a unit get none.
TEST_F(XdmfTest, EveryAttributeWithAUnitCarriesItAsInformation) {
  Checkpoint c = chain(5, false);
  c.groups["state/grains"].units = {{"vx", "m/s"}, {"mass", "kg/m"}, {"torque", "a<b"}};
  const std::string grid = grid_text(write_pair(c), "state/grains");
  EXPECT_NE(grid.find("<Attribute Name=\"vx\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                      "        <Information Name=\"units\" Value=\"m/s\"/>\n        <DataItem"),
            std::string::npos)
      << grid;
  EXPECT_NE(grid.find("<Information Name=\"units\" Value=\"kg/m\"/>"), std::string::npos);
  EXPECT_NE(grid.find("<Information Name=\"units\" Value=\"a&lt;b\"/>"), std::string::npos);
  std::size_t n = 0;
  for (std::size_t at = grid.find("<Information"); at != std::string::npos; at = grid.find("<Information", at + 1)) ++n;
  EXPECT_EQ(n, 3u);
}

TEST_F(XdmfTest, FailedWriteNamesTheFile) {
  const Checkpoint c = chain(5, false);
  const fs::path xmf = dir_ / "missing" / "cycle-0001.xmf";
  try {
    write_xdmf(c, dir_ / "cycle-0001.h5", xmf);
    FAIL() << "expected a std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(xmf.string() + ": cannot create", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(xmf));
}

}  // namespace
}  // namespace gs::ckpt
