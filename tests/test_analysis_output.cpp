// Writers: summary.json, CSV tables and results.h5 read back to what the report held, and
// the staged output directory that appears whole or not at all.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <cereal/archives/json.hpp>
#if __has_include(<cereal/external/rapidjson/document.h>)
#include <cereal/external/rapidjson/document.h>
#else
#include <rapidjson/document.h>
#endif

#include "analyzer/output.hpp"
#include "checkpoints/checkpoint.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::analysis {
namespace {

namespace fs = std::filesystem;
#if defined(CEREAL_RAPIDJSON_NAMESPACE)
namespace rj = CEREAL_RAPIDJSON_NAMESPACE;
#else
namespace rj = RAPIDJSON_NAMESPACE;
#endif

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Report sample_report() {
  Report r;
  r.scalar("modulus", "alpha", 0.4123456789012345, "1", "exponent", 0.0123);
  r.scalar("modulus", "K_peak", 1.234e11, "Pa", "K at the peak");
  r.scalar("hysteresis", "limit_cycle", std::numeric_limits<double>::quiet_NaN(), "1", "not reached");
  r.text("run", "run_id", "abc");
  Table t;
  t.description = "a table";
  t.add("x", "m", {0.1, 1.0 / 3.0, -2.5e-300});
  t.add("y", "Pa", {1e10, std::numeric_limits<double>::quiet_NaN(), 3.0});
  r.tables["group/sub"] = t;
  return r;
}

class Output : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::analysis_dir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Plain names in the header, the units in the sidecar; 17 significant digits read back to the
// same double; NaN (a missing value) as an empty field. pandas.read_csv needs nothing more.
TEST_F(Output, CsvHasPlainNamesItsUnitsInTheSidecarAndRoundTripsEveryDouble) {
  const Report r = sample_report();
  write_report(r, dir_);
  std::ifstream in(dir_ / "group" / "sub.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y");
  const Table& t = r.tables.at("group/sub");
  for (std::size_t row = 0; row < 3; ++row) {
    ASSERT_TRUE(std::getline(in, line));
    const auto comma = line.find(',');
    const std::string a = line.substr(0, comma), b = line.substr(comma + 1);
    EXPECT_EQ(std::stod(a), t.columns[0][row]);
    if (row == 1)
      EXPECT_EQ(b, "");
    else
      EXPECT_EQ(std::stod(b), t.columns[1][row]);
  }
  EXPECT_FALSE(std::getline(in, line));
  EXPECT_EQ(text_of(dir_ / "group" / "sub-columns.csv"), "column,unit,description\nx,m,\ny,Pa,\n");
}

// A unit with a comma or a quote is quoted in the sidecar as RFC 4180 says.
TEST_F(Output, SidecarQuotesWhatCsvMustQuote) {
  Report r;
  Table t;
  t.add("a", "Pa^(1-alpha)", {1.0});
  t.add("b", "x,\"y\"", {2.0});
  r.tables["t"] = t;
  write_report(r, dir_);
  EXPECT_EQ(text_of(dir_ / "t-columns.csv"), "column,unit,description\na,Pa^(1-alpha),\nb,\"x,\"\"y\"\"\",\n");
}

TEST_F(Output, SummaryJsonHoldsEverySectionWithValueErrorUnitAndMeaning) {
  write_report(sample_report(), dir_);
  rj::Document d;
  d.Parse(text_of(dir_ / "summary.json").c_str());
  ASSERT_FALSE(d.HasParseError());
  EXPECT_STREQ(d["format"].GetString(), kSummaryFormat);
  const auto& alpha = d["sections"]["modulus"]["alpha"];
  EXPECT_EQ(alpha["value"].GetDouble(), 0.4123456789012345);  // shortest round-trip digits
  EXPECT_EQ(alpha["error"].GetDouble(), 0.0123);
  EXPECT_STREQ(alpha["unit"].GetString(), "1");
  EXPECT_STREQ(alpha["meaning"].GetString(), "exponent");
  EXPECT_TRUE(d["sections"]["modulus"]["K_peak"]["error"].IsNull());        // not applicable
  EXPECT_TRUE(d["sections"]["hysteresis"]["limit_cycle"]["value"].IsNull());  // NaN
  EXPECT_STREQ(d["texts"]["run"]["run_id"].GetString(), "abc");
  const auto& t = d["tables"]["group/sub"];
  EXPECT_EQ(t["rows"].GetUint64(), 3u);
  EXPECT_STREQ(t["csv"].GetString(), "group/sub.csv");
  EXPECT_STREQ(t["csv_columns"].GetString(), "group/sub-columns.csv");
  EXPECT_STREQ(t["columns"][1]["unit"].GetString(), "Pa");
}

// results.h5 is written by ckpt::write_atomic, so ckpt::read verifies it like a checkpoint.
TEST_F(Output, ResultsH5HoldsTablesAsColumnsAndScalarsAsAttributes) {
  const Report r = sample_report();
  write_report(r, dir_);
  const ckpt::Checkpoint c = ckpt::read(dir_ / "results.h5");
  const ckpt::Group& g = c.group("group/sub");
  EXPECT_EQ(g.doubles("x", "/group/sub"), r.tables.at("group/sub").columns[0]);
  EXPECT_TRUE(std::isnan(g.doubles("y", "/group/sub")[1]));
  EXPECT_EQ(g.text("description", "/group/sub"), "a table");
  EXPECT_EQ(g.text("columns", "/group/sub"), "x,y");
  // Each dataset carries its unit; the group no longer lists them.
  EXPECT_EQ(g.units, (std::map<std::string, std::string>{{"x", "m"}, {"y", "Pa"}}));
  EXPECT_EQ(g.attributes.count("units"), 0u);
  // Read back into a report, units and all.
  const Report back = read_results_h5(dir_ / "results.h5");
  EXPECT_EQ(back.tables.at("group/sub").units, (std::vector<std::string>{"m", "Pa"}));
  EXPECT_EQ(c.group("scalars/modulus").real("alpha", "/scalars/modulus"), 0.4123456789012345);
  EXPECT_EQ(c.group("scalars/modulus/error").real("alpha", "/scalars/modulus/error"), 0.0123);
  EXPECT_EQ(c.group("scalars/modulus/unit").text("K_peak", "/scalars/modulus/unit"), "Pa");
  EXPECT_EQ(c.group("texts/run").text("run_id", "/texts/run"), "abc");
}

// Analyses written before the units moved onto the datasets listed them on the group.
TEST_F(Output, AnOlderResultsH5ReadsItsUnitsFromTheGroupList) {
  ckpt::Checkpoint c;
  ckpt::Group& g = c.groups["group/sub"];
  g.columns["x"] = std::vector<double>{1.0};
  g.columns["y"] = std::vector<double>{2.0};
  g.attributes["columns"] = std::string("x,y");
  g.attributes["units"] = std::string("m,Pa");
  ckpt::write_atomic(c, dir_ / "results.h5");
  EXPECT_EQ(read_results_h5(dir_ / "results.h5").tables.at("group/sub").units, (std::vector<std::string>{"m", "Pa"}));
}

TEST_F(Output, TableWithUnequalColumnsIsRefusedBeforeWritingAnything) {
  Report r = sample_report();
  r.tables["group/sub"].columns[1].pop_back();
  EXPECT_THROW(write_report(r, dir_), std::logic_error);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Output, StagedDirectoryLeavesNothingWithoutCommit) {
  const fs::path final_dir = dir_ / "analysis";
  {
    StagedDirectory s(final_dir);
    EXPECT_TRUE(fs::is_directory(s.path()));
    EXPECT_EQ(s.path().parent_path(), dir_);
    std::ofstream(s.path() / "half-written") << "x";
  }
  EXPECT_FALSE(fs::exists(final_dir));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Output, StagedDirectoryReplacesAnEarlierAnalysisWhole) {
  const fs::path final_dir = dir_ / "analysis";
  fs::create_directories(final_dir);
  std::ofstream(final_dir / "old") << "old";
  {
    StagedDirectory s(final_dir);
    std::ofstream(s.path() / "new") << "new";
    s.commit();
  }
  EXPECT_TRUE(fs::exists(final_dir / "new"));
  EXPECT_FALSE(fs::exists(final_dir / "old"));
  // Nothing else is left beside it (no staging or swapped-out directory).
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1u);
}

}  // namespace
}  // namespace gs::analysis
