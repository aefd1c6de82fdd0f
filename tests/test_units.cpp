// Units in the data and one spelling of a missing value per format (docs/CHECKPOINT.md): every
// dataset of a fresh checkpoint carries its unit and every float64 attribute its companion
// NAME_units, all from the one schema (checkpoints/schema.cpp), which is what docs/CHECKPOINT.md
// shows; version-1 files, which carry none, still read and restore. The first cycle's loop
// distance, which does not exist, is NaN in the checkpoint, null in the journal and "-" on
// the console.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/run_directory.hpp"
#include "checkpoints/schema.hpp"
#include "sim/config.hpp"
#include "app/snapshot.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;
namespace ckpt = gs::ckpt;
using gs::test::Result;
using gs::test::shell;

namespace {

const fs::path kSource = GS_SOURCE_DIR;
const std::string kSim = std::string(GS_BINARY_DIR) + "/app/granular-sim";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// One run of the golden configuration to its second cycle, shared by the tests: cycle 1 has no
// loop distance (no earlier loop), cycle 2 has one.
class FreshRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("gs-units-" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    output_ = new Result(shell(kSim + " run " + (kSource / "tests/data/golden.toml").string() + " --out " +
                               (*dir_ / "run").string() + " --max-cycles 2"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete output_;
  }
  static fs::path run() { return *dir_ / "run"; }
  static std::vector<ckpt::Checkpoint> checkpoints() {
    std::vector<ckpt::Checkpoint> out;
    for (const auto& c : ckpt::list_checkpoints(run())) out.push_back(ckpt::read(c.file));
    return out;
  }
  static fs::path* dir_;
  static Result* output_;
};
fs::path* FreshRun::dir_ = nullptr;
Result* FreshRun::output_ = nullptr;

using FieldKey = std::tuple<std::string, std::string, ckpt::FieldKind>;

// Every (group, name, kind) of a checkpoint as read, the units' companions aside.
std::set<FieldKey> fields_of(const ckpt::Checkpoint& c) {
  std::set<FieldKey> out;
  const auto attributes = [&](const std::string& group, const std::map<std::string, ckpt::Attribute>& a) {
    for (const auto& [name, value] : a)
      if (!(ends_with(name, ckpt::kUnitsSuffix) && a.count(name.substr(0, name.size() - std::strlen(ckpt::kUnitsSuffix)))))
        out.insert({group, name, ckpt::FieldKind::Attribute});
  };
  attributes("", c.root);
  for (const auto& [path, g] : c.groups) {
    attributes(path, g.attributes);
    for (const auto& [name, column] : g.columns) out.insert({path, name, ckpt::FieldKind::Column});
  }
  return out;
}

}  // namespace

TEST_F(FreshRun, EveryDatasetHasItsUnitAndEveryFloatAttributeItsCompanion) {
  ASSERT_EQ(output_->code, 0) << output_->output;
  const auto all = checkpoints();
  ASSERT_EQ(all.size(), 3u);
  for (const ckpt::Checkpoint& c : all) {
    EXPECT_EQ(std::get<std::int64_t>(c.root.at("format_version")), ckpt::kFormatVersion);
    const auto check_attributes = [](const std::string& group, const std::map<std::string, ckpt::Attribute>& a) {
      for (const auto& [name, value] : a) {
        if (!std::holds_alternative<double>(value)) continue;
        const auto u = a.find(name + ckpt::kUnitsSuffix);
        ASSERT_NE(u, a.end()) << "attribute /" << group << (group.empty() ? "" : "/") << name << " has no companion";
        EXPECT_EQ(std::get<std::string>(u->second), ckpt::schema_unit(group, name)) << group << "/" << name;
        EXPECT_FALSE(std::get<std::string>(u->second).empty()) << group << "/" << name;
      }
    };
    check_attributes("", c.root);
    for (const auto& [path, g] : c.groups) {
      check_attributes(path, g.attributes);
      for (const auto& [name, column] : g.columns) {
        const auto u = g.units.find(name);
        ASSERT_NE(u, g.units.end()) << "dataset /" << path << "/" << name << " has no units attribute";
        EXPECT_FALSE(u->second.empty()) << path << "/" << name;
        EXPECT_EQ(u->second, ckpt::schema_unit(path, name)) << path << "/" << name;
      }
    }
  }
}

// The schema lists exactly what the engine writes: nothing written is missing from it (the
// writer would have refused), and nothing in it is stale.
TEST_F(FreshRun, TheSchemaListsExactlyTheFieldsOfACheckpoint) {
  ASSERT_EQ(output_->code, 0) << output_->output;
  std::set<FieldKey> written;
  for (const ckpt::Checkpoint& c : checkpoints()) written.merge(fields_of(c));
  std::set<FieldKey> listed;
  for (const ckpt::Field& f : ckpt::checkpoint_schema()) listed.insert({f.group, f.name, f.kind});
  for (const auto& [group, name, kind] : listed)
    EXPECT_TRUE(written.count({group, name, kind})) << "the schema lists /" << group << " " << name << ", never written";
  EXPECT_EQ(written.size(), listed.size());
}

TEST_F(FreshRun, TheXdmfSidecarGivesEveryAttributeItsUnit) {
  ASSERT_EQ(output_->code, 0) << output_->output;
  const std::string xmf = read_text(run() / "checkpoints" / "cycle-0001.xmf");
  const std::regex attribute(R"re(<Attribute Name="([^"]+)"[^>]*>\s*<Information Name="units" Value="([^"]+)"/>)re");
  std::size_t with_unit = 0, attributes = 0;
  for (std::size_t at = xmf.find("<Attribute "); at != std::string::npos; at = xmf.find("<Attribute ", at + 1)) ++attributes;
  for (auto m = std::sregex_iterator(xmf.begin(), xmf.end(), attribute); m != std::sregex_iterator(); ++m) ++with_unit;
  EXPECT_GT(attributes, 0u);
  EXPECT_EQ(with_unit, attributes);
  EXPECT_NE(xmf.find(R"(<Attribute Name="vx" AttributeType="Scalar" Center="Node">
        <Information Name="units" Value="m/s"/>)"),
            std::string::npos)
      << xmf;
}

TEST(Schema, AFieldTheSchemaDoesNotListIsRefusedBeforeItIsWritten) {
  ckpt::Checkpoint c;
  c.groups["state/grains"].columns["x"] = std::vector<double>{1.0};
  ckpt::label_units(c);
  EXPECT_EQ(c.groups["state/grains"].units.at("x"), "m");
  c.groups["state/grains"].columns["colour"] = std::vector<double>{1.0};
  try {
    ckpt::label_units(c);
    ADD_FAILURE() << "an unlisted column was labelled";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("dataset /state/grains/colour is not in the schema"), std::string::npos) << e.what();
  }
  ckpt::Checkpoint t;
  t.groups["state/grains"].columns["id"] = std::vector<double>{1.0};  // int64 in the schema
  try {
    ckpt::label_units(t);
    ADD_FAILURE() << "a column of the wrong type was labelled";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("dataset /state/grains/id is float64, the schema says int64"), std::string::npos)
        << e.what();
  }
}

TEST(Schema, CompanionsAreAddedOnceAndOnlyForFloatAttributes) {
  ckpt::Checkpoint c;
  c.root["time"] = 1.5;
  c.root["cycle"] = std::int64_t{2};
  c.root["producer"] = std::string("x");
  ckpt::label_units(c);
  ckpt::label_units(c);  // labelling twice changes nothing
  EXPECT_EQ(c.root.size(), 4u);
  EXPECT_EQ(std::get<std::string>(c.root.at("time_units")), "s");
}

// docs/CHECKPOINT.md's schema tables are rendered from checkpoints/schema.cpp: each block
// between "<!-- schema GROUP KIND -->" and "<!-- end schema -->" is the table of that group's
// columns or attributes. GS_UPDATE_DOCS=1 rewrites the blocks from the schema.
namespace {

std::string render(const std::string& group, ckpt::FieldKind kind) {
  static const char* const kTypes[] = {"float64", "int64", "string"};
  std::string out = std::string("| ") + (kind == ckpt::FieldKind::Column ? "Column" : "Attribute") +
                    " | Type | Unit | Meaning |\n|---|---|---|---|\n";
  std::vector<const ckpt::Field*> fields;
  for (const ckpt::Field& f : ckpt::checkpoint_schema())
    if (f.group == group && f.kind == kind) fields.push_back(&f);
  // Neighbouring fields of one type, unit and meaning share a row.
  for (std::size_t k = 0; k < fields.size();) {
    std::size_t e = k + 1;
    const auto same = [&](const ckpt::Field* a, const ckpt::Field* b) {
      return a->type == b->type && std::string(a->unit) == b->unit && std::string(a->meaning) == b->meaning;
    };
    while (e < fields.size() && same(fields[k], fields[e])) ++e;
    std::string names;
    for (std::size_t q = k; q < e; ++q) names += (q > k ? ", `" : "`") + std::string(fields[q]->name) + "`";
    out += "| " + names + " | " + kTypes[static_cast<int>(fields[k]->type)] + " | " + fields[k]->unit + " | " +
           fields[k]->meaning + " |\n";
    k = e;
  }
  return out;
}

}  // namespace

TEST(Schema, DocsCheckpointMdShowsTheSchema) {
  const fs::path docs = kSource / "docs" / "CHECKPOINT.md";
  std::istringstream in(read_text(docs));
  const std::regex begin(R"(<!-- schema (/[^ ]*) (columns|attributes) -->)");
  std::string out, line, expected_block, found_block, where;
  std::set<std::pair<std::string, ckpt::FieldKind>> shown;
  bool inside = false;
  ckpt::FieldKind kind = ckpt::FieldKind::Column;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!inside) {
      out += line + "\n";
      if (!std::regex_search(line, m, begin)) continue;
      where = m[1].str().substr(1);
      kind = m[2].str() == "columns" ? ckpt::FieldKind::Column : ckpt::FieldKind::Attribute;
      shown.insert({where, kind});
      expected_block = render(where, kind);
      found_block.clear();
      inside = true;
    } else if (line.find("<!-- end schema -->") != std::string::npos) {
      EXPECT_EQ(found_block, expected_block) << "docs/CHECKPOINT.md's table of /" << where
                                             << " differs from checkpoints/schema.cpp; GS_UPDATE_DOCS=1 "
                                             << "build/tests/test_units --gtest_filter=Schema.* rewrites it";
      out += expected_block + line + "\n";
      inside = false;
    } else {
      found_block += line + "\n";
    }
  }
  EXPECT_FALSE(inside) << "docs/CHECKPOINT.md: a schema block without its end";
  for (const ckpt::Field& f : ckpt::checkpoint_schema())
    EXPECT_TRUE(shown.count({f.group, f.kind})) << "docs/CHECKPOINT.md has no schema block for /" << f.group << " ("
                                                << (f.kind == ckpt::FieldKind::Column ? "columns" : "attributes") << ")";
  if (const char* update = std::getenv("GS_UPDATE_DOCS"); update && std::string(update) == "1")
    std::ofstream(docs, std::ios::binary | std::ios::trunc) << out;
}

// Version 1 files carry no units and spelt the missing loop distance -1: they read as they are
// (their digest is of what they hold), the schema gives their units, and the engine restores
// them with NaN for the missing value.
TEST(VersionOne, AGoldenCheckpointReadsWithoutUnitsAndRestoresWithNaNForTheMissingLoopDistance) {
  const fs::path file = kSource / "tests/data/format-1/run/checkpoints/cycle-0001.h5";
  const ckpt::Checkpoint c = ckpt::read(file);
  EXPECT_EQ(std::get<std::int64_t>(c.root.at("format_version")), 1);
  for (const auto& [path, g] : c.groups) {
    EXPECT_TRUE(g.units.empty()) << path;
    for (const auto& [name, column] : g.columns) EXPECT_NE(ckpt::schema_unit(path, name), "") << path << "/" << name;
  }
  EXPECT_EQ(c.group("state/protocol").real("last_loop_distance", "/state/protocol"), -1.0);
  const gs::Config cfg = gs::parse_config(std::get<std::string>(c.root.at("config")), file.string());
  const gs::Restored r = gs::restore(c, cfg, file.string());
  EXPECT_TRUE(std::isnan(r.protocol.last_loop_distance));
}

TEST_F(FreshRun, TheFirstLoopDistanceIsNaNInTheCheckpointNullInTheJournalAndADashOnTheConsole) {
  ASSERT_EQ(output_->code, 0) << output_->output;
  const auto all = checkpoints();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_TRUE(std::isnan(all[1].group("state/protocol").real("last_loop_distance", "/state/protocol")));
  EXPECT_GT(all[2].group("state/protocol").real("last_loop_distance", "/state/protocol"), 0.0);

  // The journal's text: null, never -1.
  std::istringstream journal(read_text(run() / ckpt::kJournalFile));
  std::vector<std::string> completed;
  for (std::string line; std::getline(journal, line);)
    if (line.find("\"event\":\"cycle_completed\"") != std::string::npos) completed.push_back(line);
  ASSERT_EQ(completed.size(), 2u);
  EXPECT_NE(completed[0].find("\"loop_distance\":null"), std::string::npos) << completed[0];
  EXPECT_EQ(completed[1].find("\"loop_distance\":null"), std::string::npos) << completed[1];
  for (const std::string& line : completed) EXPECT_EQ(line.find(":-1.0"), std::string::npos) << line;
  // Read back: NaN.
  for (const auto& e : ckpt::read_journal(run() / ckpt::kJournalFile).events)
    if (e.type == "cycle_completed" && std::get<std::int64_t>(*e.find("cycle")) == 1) {
      EXPECT_TRUE(std::isnan(std::get<double>(*e.find("loop_distance"))));
    }

  // The console's cycle line: "-" in the loop-distance column (the third).
  std::istringstream console(output_->output);
  bool seen = false;
  for (std::string line; std::getline(console, line);) {
    std::istringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; cells >> cell;) c.push_back(cell);
    if (c.size() < 7 || c[0] != "1" || c.back().find("cycle-0001.h5") == std::string::npos) continue;
    seen = true;
    EXPECT_EQ(c[2], "-") << line;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    EXPECT_EQ(line.find("-1.000e+00"), std::string::npos) << line;
  }
  EXPECT_TRUE(seen) << output_->output;
}
