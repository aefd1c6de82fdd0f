// granular-analyze end to end: the simulator makes a small run (80 grains, fast loading, three
// cycles: about a second), the analyzer reads it and writes every output; bad input exits 2
// and leaves no output directory behind.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <cereal/archives/json.hpp>
#if __has_include(<cereal/external/rapidjson/document.h>)
#include <cereal/external/rapidjson/document.h>
#else
#include <rapidjson/document.h>
#endif

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::test {
namespace {

namespace fs = std::filesystem;
#if defined(CEREAL_RAPIDJSON_NAMESPACE)
namespace rj = CEREAL_RAPIDJSON_NAMESPACE;
#else
namespace rj = RAPIDJSON_NAMESPACE;
#endif

const std::string kSim = std::string(GS_BINARY_DIR) + "/app/granular-sim";
const std::string kAnalyze = std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze";

// As tests/run_fixtures.hpp's small_run_config (the whole protocol in about a second), with
// 80 grains: fast loading (I = 1e-2) is fine for testing the machinery, not for physics.
constexpr const char* kTinyConfig = R"([packing]
grains = 80
polydispersity = 0.5
width = 20.0
height = 32.0
[compaction]
wall_speed = 10.0
relax_max_time = 0.003
[loading]
inertial_number = 1e-2
samples_per_branch = 20
max_cycles = 3
min_cycles = 3
)";

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int code = -1;
  std::string out, err;
};

// Runs a command line (arguments quoted), capturing stdout and stderr.
Result run(const std::string& args, const fs::path& scratch) {
  const fs::path o = scratch / "stdout.txt", e = scratch / "stderr.txt";
  const std::string cmd = args + " >'" + o.string() + "' 2>'" + e.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = text_of(o);
  r.err = text_of(e);
  return r;
}

std::string q(const fs::path& p) {
  std::string quoted(1, '\'');
  quoted += p.string();
  quoted += '\'';
  return quoted;
}

class AnalyzeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = analysis_dir("cli");
    std::ofstream(root_ / "tiny.toml") << kTinyConfig;
    const Result r = run(kSim + " run " + q(root_ / "tiny.toml") + " --out " + q(root_ / "run"), root_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    scratch_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(scratch_);
  }
  // Nothing named like the output, or a staging directory of it, exists in dir.
  static bool nothing_written(const fs::path& dir, const std::string& name) {
    if (!fs::exists(dir)) return true;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(name, 0) == 0) return false;
    return true;
  }

  static fs::path root_;
  fs::path scratch_;
};
fs::path AnalyzeCli::root_;

TEST_F(AnalyzeCli, AnalysesASimulatorRunEndToEnd) {
  const fs::path out = scratch_ / "analysis";
  const Result r = run(kAnalyze + " " + q(root_ / "run") + " --out " + q(out), scratch_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "limit cycle:")) << r.out;
  EXPECT_TRUE(contains(r.out, "K at the peak")) << r.out;
  EXPECT_TRUE(contains(r.out, "Z = ")) << r.out;

  // summary.json parses and holds the headline numbers.
  rj::Document d;
  d.Parse(text_of(out / "summary.json").c_str());
  ASSERT_FALSE(d.HasParseError());
  const auto& s = d["sections"];
  EXPECT_GT(s["modulus"]["K_peak"]["value"].GetDouble(), 0.0);
  EXPECT_TRUE(s["modulus"]["alpha"]["value"].IsNumber());
  EXPECT_TRUE(s["modulus"]["alpha"]["error"].IsNumber());
  EXPECT_EQ(s["run"]["analysed_cycle"]["value"].GetDouble(), 3.0);
  const double Z = s["packing"]["Z"]["value"].GetDouble();
  EXPECT_GT(Z, 2.0);
  EXPECT_LT(Z, 6.0);
  EXPECT_GE(s["packing"]["Z_without_rattlers"]["value"].GetDouble(), Z);
  // The recomputed porosity is the simulator's sample at the peak (same definition).
  EXPECT_NEAR(s["packing"]["porosity"]["value"].GetDouble(), s["packing"]["porosity_sample"]["value"].GetDouble(), 1e-9);

  // Every table has its CSV (plain column names, a missing value as an empty field) with the
  // units in its sidecar, and results.h5 verifies and holds them, each column with its units
  // attribute: the units summary.json gives.
  const ckpt::Checkpoint h5 = ckpt::read(out / "results.h5");
  for (const auto& t : d["tables"].GetObject()) {
    const std::string name = t.name.GetString();
    const fs::path csv = out / t.value["csv"].GetString();
    const fs::path sidecar = out / t.value["csv_columns"].GetString();
    ASSERT_TRUE(fs::exists(csv)) << csv;
    ASSERT_TRUE(fs::exists(sidecar)) << sidecar;
    EXPECT_EQ(sidecar, out / (name + "-columns.csv"));
    std::string names, units = "column,unit,description\n";
    for (const auto& c : t.value["columns"].GetArray()) {
      if (!names.empty()) names += ',';
      names += c["name"].GetString();
      units += std::string(c["name"].GetString()) + "," + c["unit"].GetString() + ",\n";
      EXPECT_EQ(h5.group(name).unit(c["name"].GetString()), c["unit"].GetString()) << name << " " << c["name"].GetString();
      EXPECT_FALSE(h5.group(name).unit(c["name"].GetString()).empty()) << name << " " << c["name"].GetString();
    }
    const std::string text = text_of(csv);
    EXPECT_EQ(text.substr(0, text.find('\n')), names) << csv;
    EXPECT_FALSE(contains(text, "nan")) << csv;
    EXPECT_EQ(text_of(sidecar), units) << sidecar;
  }
  // Every dataset of results.h5 has its unit.
  for (const auto& [path, g] : h5.groups)
    for (const auto& [column, values] : g.columns) EXPECT_FALSE(g.unit(column).empty()) << path << "/" << column;
  // The first cycle's loop distance does not exist: an empty field in the CSV, NaN in HDF5.
  EXPECT_TRUE(std::isnan(h5.group("hysteresis/cycles").doubles("loop_distance", "").front()));
  {
    std::istringstream cycles(text_of(out / "hysteresis" / "cycles.csv"));
    std::string header, first;
    std::getline(cycles, header);
    std::getline(cycles, first);
    std::vector<std::string> h, f;
    for (std::istringstream hs(header); std::getline(hs, header, ',');) h.push_back(header);
    for (std::istringstream fs_(first + ","); std::getline(fs_, first, ',');) f.push_back(first);
    ASSERT_EQ(h.size(), f.size()) << first;
    for (std::size_t k = 0; k < h.size(); ++k)
      if (h[k] == "loop_distance") {
        EXPECT_EQ(f[k], "") << "loop_distance of cycle 1";
      }
  }
  EXPECT_EQ(h5.group("hysteresis/cycles").doubles("cycle", "").size(), 3u);

  // Figures, unless this machine lacks matplotlib (then the analyzer says so and still exits 0).
  if (!contains(r.err, "figures not drawn")) {
    for (const char* png : {"loops.png", "modulus.png", "convergence.png"})
      EXPECT_TRUE(fs::exists(out / "figures" / png)) << png << "\n" << r.err;
  } else {
    std::cerr << "note: " << r.err;
  }
  EXPECT_TRUE(nothing_written(scratch_, "analysis.tmp-"));
}

// pandas.read_csv(TABLE.csv) with no options gives numeric columns, NaN where a value is
// missing, and the sidecar names the same columns: the form docs/ANALYSIS.md promises.
TEST_F(AnalyzeCli, PandasReadsEveryCsvTableAsNumbersWithoutOptions) {
  const fs::path out = scratch_ / "analysis";
  ASSERT_EQ(run(kAnalyze + " " + q(root_ / "run") + " --no-figures --out " + q(out), scratch_).code, 0);
  const std::string python = GS_PYTHON;
  if (run(python + " -c 'import pandas'", scratch_).code != 0)
    GTEST_SKIP() << python << " has no pandas (Debian: python3-pandas)";
  std::ofstream(scratch_ / "check.py") << R"(import glob, os, sys
import pandas as pd
bad, missing = [], 0
for f in sorted(glob.glob(os.path.join(sys.argv[1], "**", "*.csv"), recursive=True)):
    if f.endswith("-columns.csv"):
        continue
    t = pd.read_csv(f)
    side = pd.read_csv(f[:-4] + "-columns.csv")
    if list(side["column"]) != list(t.columns):
        bad.append(f + ": the sidecar names other columns")
    bad += [f"{f}: column {c} is {t[c].dtype}" for c in t.columns if t[c].dtype.kind not in "fi"]
    missing += int(t.isna().sum().sum())
print("\n".join(bad) if bad else f"ok, {missing} missing values")
sys.exit(1 if bad or missing == 0 else 0)
)";
  const Result r = run(python + " " + q(scratch_ / "check.py") + " " + q(out), scratch_);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

// The simulator journals each cycle's loop area and loop distance; the analyzer, reading only
// the checkpoints, finds the same numbers (same definitions on the same grid).
TEST_F(AnalyzeCli, LoopAreasAndDistancesMatchTheSimulatorsJournal) {
  const fs::path out = scratch_ / "analysis";
  const Result r = run(kAnalyze + " " + q(root_ / "run") + " --no-figures --out " + q(out), scratch_);
  ASSERT_EQ(r.code, 0) << r.err;
  const ckpt::Checkpoint h5 = ckpt::read(out / "results.h5");
  const ckpt::Group& t = h5.group("hysteresis/cycles");
  const auto& area = t.doubles("loop_area", ""), &distance = t.doubles("loop_distance", "");
  const ckpt::JournalRead j = ckpt::read_journal(root_ / "run" / "journal.jsonl");
  std::size_t n = 0;
  for (const ckpt::Event& e : j.events) {
    if (e.type != "cycle_completed") continue;
    const double a = std::get<double>(*e.find("loop_area")), dist = std::get<double>(*e.find("loop_distance"));
    ASSERT_LT(n, area.size());
    EXPECT_NEAR(area[n], a, 1e-9 * std::fabs(a));
    if (dist >= 0)
      EXPECT_NEAR(distance[n], dist, 1e-9 * dist);
    else  // the first loop has no predecessor: null (NaN), -1 in journals before format 2
      EXPECT_TRUE(std::isnan(distance[n]));
    ++n;
  }
  EXPECT_EQ(n, 3u);
}

TEST_F(AnalyzeCli, ChosenCycleIsAnalysedAndAnEarlierAnalysisIsReplaced) {
  const fs::path out = scratch_ / "analysis";
  ASSERT_EQ(run(kAnalyze + " " + q(root_ / "run") + " --no-figures --out " + q(out), scratch_).code, 0);
  const Result r = run(kAnalyze + " " + q(root_ / "run") + " --cycle 2 --no-figures --out " + q(out), scratch_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "analysed cycle 2")) << r.out;
  EXPECT_TRUE(contains(text_of(out / "summary.json"), "cycle-0002.h5"));
  EXPECT_TRUE(nothing_written(scratch_, "analysis.tmp-"));
}

TEST_F(AnalyzeCli, CycleThatDoesNotExistExitsTwoWritingNothing) {
  const fs::path out = scratch_ / "analysis";
  const Result r = run(kAnalyze + " " + q(root_ / "run") + " --cycle 9 --out " + q(out), scratch_);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "cycle-0009.h5")) << r.err;
  EXPECT_TRUE(nothing_written(scratch_, "analysis"));
}

TEST_F(AnalyzeCli, MissingOrNonRunDirectoryExitsTwoWritingNothing) {
  const Result missing = run(kAnalyze + " " + q(scratch_ / "nope"), scratch_);
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(contains(missing.err, (scratch_ / "nope").string())) << missing.err;
  EXPECT_FALSE(fs::exists(scratch_ / "nope"));

  fs::create_directories(scratch_ / "empty");
  const Result empty = run(kAnalyze + " " + q(scratch_ / "empty"), scratch_);
  EXPECT_EQ(empty.code, 2);
  EXPECT_TRUE(contains(empty.err, "not a run")) << empty.err;
  EXPECT_TRUE(fs::is_empty(scratch_ / "empty"));
}

// A damaged copy of the run: one byte flipped in the data of /samples/sigma_yy of
// cycle-0002.h5. HDF5 still reads it; the content no longer matches its digest.
TEST_F(AnalyzeCli, DamagedCheckpointExitsTwoNamingTheFileAndWritingNothing) {
  const fs::path copy = scratch_ / "run";
  fs::copy(root_ / "run", copy, fs::copy_options::recursive);
  fs::remove_all(copy / "analysis");
  const fs::path file = copy / "checkpoints" / "cycle-0002.h5";
  haddr_t offset = HADDR_UNDEF;
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/samples/sigma_yy", H5P_DEFAULT);
    offset = H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(offset, HADDR_UNDEF);
  std::string bytes = text_of(file);
  bytes[offset + 8 * 5 + 2] ^= 0x20;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;

  const Result r = run(kAnalyze + " " + q(copy), scratch_);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, file.string())) << r.err;
  EXPECT_TRUE(contains(r.err, "do not match the seal")) << r.err;
  EXPECT_TRUE(nothing_written(copy, "analysis"));
}

TEST_F(AnalyzeCli, HelpExitsZeroAndBadUsageExitsTwo) {
  const Result help = run(kAnalyze + " --help", scratch_);
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(contains(help.out, "--cycle")) << help.out;
  EXPECT_EQ(run(kAnalyze, scratch_).code, 2);
  EXPECT_EQ(run(kAnalyze + " " + q(root_ / "run") + " --bogus", scratch_).code, 2);
  EXPECT_EQ(run(kAnalyze + " " + q(root_ / "run") + " --cycle x --out " + q(scratch_ / "a"), scratch_).code, 2);
  EXPECT_TRUE(nothing_written(scratch_, "a"));
}

}  // namespace
}  // namespace gs::test
