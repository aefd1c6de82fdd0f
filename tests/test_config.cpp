// The configuration: one parameter table drives parsing, validation, run.toml, JSON and the
// reference page; these tests hold each of them to it.
#include "app/config_file.hpp"
#include "sim/config.hpp"
#include "sim/material.hpp"

#include <gtest/gtest.h>
#include <rapidjson/document.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

namespace gs {
namespace {

constexpr const char* kFile = "run.toml";

// The message of the ConfigError that parsing `text` throws ("" when it does not throw).
std::string error_of(const std::string& text) {
  try {
    parse_config(text, kFile);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every message names the file and the key it is about.
void expect_names(const std::string& message, const std::string& key) {
  EXPECT_NE(message.find(kFile), std::string::npos) << message;
  EXPECT_NE(message.find(key), std::string::npos) << message;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A configuration in which no value is a default, with reals that have no short decimal
// form, so that any lossy formatting shows.
Config unusual_config() {
  Config c;
  c.packing.grains = 777;
  c.packing.polydispersity = 0.1 + 0.2;  // 0.30000000000000004
  c.packing.mean_radius = 1.0 / 3.0;
  c.packing.width = 64.0;
  c.packing.height = 1e3;
  c.packing.density = 2650.5;
  c.packing.seed = 4'611'686'018'427'387'905ULL;  // 2^62 + 1: not representable as a double
  c.packing.file = "dir with spaces/\"quoted\"\\back\tslash.csv";
  c.contact.normal_stiffness = 1.2345678901234567e11;
  c.contact.tangential_stiffness = 183.32e9;
  c.contact.friction = 0.5;
  c.contact.poisson_ratio = -0.25;
  c.damping.mode = DampingMode::Coefficient;
  c.damping.restitution = 0.9;
  c.damping.normal_coefficient = 2e-7;
  c.damping.tangential_coefficient = 0.0;
  c.damping.tangential_fraction = 1.0;
  c.damping.background = 1e-300;
  c.time.step_fraction = 0.05;
  c.time.step = 1e-7;
  c.neighbors.skin = 0.25;
  c.compaction.wall_speed = 2.5;
  c.compaction.target_porosity = 0.16;
  c.compaction.friction = 0.1;
  c.compaction.relax_energy_fraction = 1e-6;
  c.compaction.relax_max_time = 0.5;
  c.loading.max_strain = 0.12;
  c.loading.inertial_number = 5e-4;
  c.loading.reference_pressure = 2e8;
  c.loading.samples_per_branch = 250;
  c.loading.max_cycles = 30;
  c.loading.min_cycles = 30;
  c.loading.stationarity = "loop_distance";
  c.loading.stationarity_window = 8;
  c.loading.stationarity_tolerance = 2e-3;
  c.loading.loop_tolerance = 0.005;
  c.safety.max_overlap = 0.25;
  c.safety.check_interval = 50;
  return c;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ---------------------------------------------------------------------------- the table

TEST(Config, EveryKeyHasAUnitRangeAndMeaning) {
  const std::set<std::string> types{"integer", "real", "string", "boolean"};
  for (const ParameterInfo& p : parameter_table()) {
    EXPECT_EQ(p.key.find('.'), p.key.rfind('.')) << p.key << ": one section, one field";
    EXPECT_NE(p.key.find('.'), std::string::npos) << p.key;
    EXPECT_TRUE(types.count(p.type)) << p.key << ": " << p.type;
    EXPECT_FALSE(p.unit.empty()) << p.key;
    EXPECT_FALSE(p.default_text.empty()) << p.key;
    EXPECT_FALSE(p.range.empty()) << p.key;
    EXPECT_FALSE(p.meaning.empty()) << p.key;
  }
}

TEST(Config, TableCoversEveryFieldOfConfig) {
  // Config has 50 fields (10 sections); a field without a row would never be read or written.
  EXPECT_EQ(parameter_table().size(), 51u);
  std::set<std::string> keys;
  for (const ParameterInfo& p : parameter_table()) keys.insert(p.key);
  EXPECT_EQ(keys.size(), parameter_table().size()) << "duplicate keys";
  for (const char* key : {"packing.grains", "packing.polydispersity", "packing.seed",
                          "packing.file", "contact.law", "damping.mode", "time.step",
                          "neighbors.skin", "compaction.relax_max_time", "loading.min_cycles",
                          "loading.stationarity", "loading.stationarity_window", "safety.check_interval"})
    EXPECT_TRUE(keys.count(key)) << key;
}

TEST(Config, DefaultsInTheTableAreTheDefaultConfig) {
  const std::string toml = to_toml(Config{});
  for (const ParameterInfo& p : parameter_table()) {
    const std::string field = p.key.substr(p.key.find('.') + 1);
    EXPECT_TRUE(contains(toml, "\n" + field + " = " + p.default_text + " "))
        << p.key << " = " << p.default_text;
  }
}

TEST(Config, RangesFollowTheBrief) {
  auto range_of = [](const std::string& key) {
    for (const ParameterInfo& p : parameter_table())
      if (p.key == key) return p.range;
    return std::string("missing");
  };
  EXPECT_EQ(range_of("packing.polydispersity"), "[0, 1)");
  EXPECT_EQ(range_of("packing.mean_radius"), "(0, inf)");
  EXPECT_EQ(range_of("contact.poisson_ratio"), "[-1, 0.5)");
  EXPECT_EQ(range_of("time.step_fraction"), "(0, 0.1]");
  EXPECT_EQ(range_of("damping.mode"), "one of \"restitution\", \"coefficient\"");
  EXPECT_TRUE(range_of("contact.law").starts_with("one of \"linear\", \"linear_scaled\", \"hertz_mindlin\"")) << range_of("contact.law");
  EXPECT_TRUE(range_of("packing.grains").starts_with("[1, 10000000]"));
  EXPECT_TRUE(range_of("loading.min_cycles").find("loading.max_cycles") != std::string::npos);
}

// ---------------------------------------------------------------------------- round trips

TEST(Config, EmptyFileGivesTheDefaults) { EXPECT_EQ(parse_config("", kFile), Config{}); }

TEST(Config, DefaultsRoundTripThroughToml) {
  EXPECT_EQ(parse_config(to_toml(Config{}), kFile), Config{});
}

TEST(Config, UnusualValuesRoundTripThroughTomlExactly) {
  const Config c = unusual_config();
  const Config back = parse_config(to_toml(c), kFile);
  EXPECT_EQ(back, c) << to_toml(c);
  EXPECT_EQ(back.packing.polydispersity, 0.1 + 0.2);
  EXPECT_EQ(back.packing.seed, 4'611'686'018'427'387'905ULL);
  EXPECT_EQ(back.packing.file, c.packing.file);
  EXPECT_EQ(back.damping.mode, DampingMode::Coefficient);
}

TEST(Config, WholeRealsAreWrittenAsTomlFloats) {
  const std::string toml = to_toml(Config{});
  EXPECT_TRUE(contains(toml, "\nwidth = 50.0 ")) << toml;
  EXPECT_TRUE(contains(toml, "\ngrains = 1000 ")) << toml;
  EXPECT_TRUE(contains(toml, "\nnormal_coefficient = 2e-07 ")) << toml;
}

TEST(Config, TomlLinesCarryUnitAndMeaning) {
  const std::string toml = to_toml(Config{});
  EXPECT_TRUE(contains(toml, "[packing]\n")) << toml;
  EXPECT_TRUE(contains(toml, "# [m] mean grain radius Rav")) << toml;
}

TEST(Config, JsonHoldsEveryKeyInItsSection) {
  const Config c = unusual_config();
  const std::string json = to_json(c);
  EXPECT_EQ(json.find('\n'), std::string::npos) << "one journal line";
  rapidjson::Document d;
  d.Parse<rapidjson::kParseFullPrecisionFlag>(json.c_str());  // exact doubles
  ASSERT_FALSE(d.HasParseError()) << json;
  for (const ParameterInfo& p : parameter_table()) {
    const std::string section = p.key.substr(0, p.key.find('.'));
    const std::string field = p.key.substr(p.key.find('.') + 1);
    ASSERT_TRUE(d.HasMember(section.c_str())) << section;
    EXPECT_TRUE(d[section.c_str()].HasMember(field.c_str())) << p.key;
  }
  EXPECT_EQ(d["packing"]["grains"].GetInt64(), 777);
  EXPECT_EQ(d["packing"]["seed"].GetUint64(), c.packing.seed);
  EXPECT_EQ(d["packing"]["polydispersity"].GetDouble(), 0.1 + 0.2);
  EXPECT_EQ(std::string(d["packing"]["file"].GetString()), c.packing.file);
  EXPECT_EQ(std::string(d["damping"]["mode"].GetString()), "coefficient");
}

// ---------------------------------------------------------------------------- reading

TEST(Config, IntegerAcceptedForReal) {
  const Config c = parse_config("[packing]\nmean_radius = 1\n", kFile);
  EXPECT_EQ(c.packing.mean_radius, 1.0);
}

TEST(Config, KeysSetInTheFileOverrideDefaultsAndOnlyThem) {
  const Config c = parse_config(
      "[contact]\nfriction = 0.1\n[damping]\nmode = \"coefficient\"\n"
      "[packing]\nseed = 42\nfile = \"p.csv\"\n",
      kFile);
  Config expected;
  expected.contact.friction = 0.1;
  expected.damping.mode = DampingMode::Coefficient;
  expected.packing.seed = 42;
  expected.packing.file = "p.csv";
  EXPECT_EQ(c, expected);
}

TEST(Config, DottedKeysAndInlineTablesAreSections) {
  EXPECT_EQ(parse_config("packing.grains = 10\n", kFile).packing.grains, 10);
  EXPECT_EQ(parse_config("loading = { max_cycles = 7 }\n", kFile).loading.max_cycles, 7);
}

TEST(Config, LoadConfigReadsTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "gs_test_config_load.toml";
  { std::ofstream(path) << "[loading]\nmax_cycles = 12\n"; }
  EXPECT_EQ(load_config(path.string()).loading.max_cycles, 12);
  std::filesystem::remove(path);
}

// ---------------------------------------------------------------------------- errors

TEST(Config, MissingFileIsReportedWithItsPath) {
  try {
    load_config("/nonexistent/dir/run.toml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/dir/run.toml")) << e.what();
  }
}

TEST(Config, SyntaxErrorReportsLineAndColumn) {
  const std::string m = error_of("[packing]\ngrains = = 3\n");
  EXPECT_TRUE(m.starts_with("run.toml:2:")) << m;
  EXPECT_TRUE(contains(m, "TOML syntax error")) << m;
}

TEST(Config, UnknownKeySuggestsClosestKey) {
  const std::string m = error_of("[packing]\ngrain = 5\n");
  expect_names(m, "packing.grain");
  EXPECT_TRUE(contains(m, "unknown key 'packing.grain' (did you mean 'packing.grains'?)")) << m;
}

TEST(Config, KeyOutsideItsSectionSuggestsTheFullKey) {
  const std::string m = error_of("grains = 5\n");
  EXPECT_TRUE(contains(m, "unknown key 'grains' (did you mean 'packing.grains'?)")) << m;
  const std::string misplaced = error_of("[loading]\nskin = 0.3\n");
  EXPECT_TRUE(contains(misplaced, "did you mean 'neighbors.skin'?")) << misplaced;
}

TEST(Config, MisspeltSectionSuggestsTheKeyInTheRightSection) {
  const std::string m = error_of("[neighbours]\nskin = 0.3\n");
  expect_names(m, "neighbours.skin");
  EXPECT_TRUE(contains(m, "did you mean 'neighbors.skin'?")) << m;
}

TEST(Config, EmptyUnknownSectionIsRejected) {
  const std::string m = error_of("[neighbours]\n");
  expect_names(m, "neighbours");
  EXPECT_TRUE(contains(m, "unknown section 'neighbours' (did you mean 'neighbors'?)")) << m;
}

TEST(Config, UnrelatedUnknownKeyGetsNoSuggestion) {
  const std::string m = error_of("[packing]\nzzzzzzzz = 1\n");
  expect_names(m, "packing.zzzzzzzz");
  EXPECT_FALSE(contains(m, "did you mean")) << m;
}

TEST(Config, SectionThatIsNotATableIsRejected) {
  const std::string m = error_of("packing = 5\n");
  expect_names(m, "packing");
  EXPECT_TRUE(contains(m, "must be a table")) << m;
}

TEST(Config, WrongTypeNamesKeyAndExpectedType) {
  const std::string m = error_of("[packing]\ngrains = \"abc\"\n");
  expect_names(m, "packing.grains");
  EXPECT_TRUE(contains(m, "key 'packing.grains' must be an integer, got string \"abc\"")) << m;
  const std::string t = error_of("[packing.grains]\n");
  EXPECT_TRUE(contains(t, "key 'packing.grains' must be an integer, got table")) << t;
}

TEST(Config, FloatIsRejectedForInteger) {
  const std::string m = error_of("[packing]\ngrains = 1000.0\n");
  expect_names(m, "packing.grains");
  EXPECT_TRUE(contains(m, "must be an integer, got float 1000.0")) << m;
}

TEST(Config, StringIsRejectedForReal) {
  const std::string m = error_of("[contact]\nfriction = \"0.3\"\n");
  expect_names(m, "contact.friction");
  EXPECT_TRUE(contains(m, "must be a real number, got string \"0.3\"")) << m;
}

TEST(Config, PolydispersityOfOneIsRejected) {
  const std::string m = error_of("[packing]\npolydispersity = 1.0\n");
  expect_names(m, "packing.polydispersity");
  EXPECT_TRUE(contains(m, "= 1 is out of range: expected [0, 1) (polydispersity delta")) << m;
  EXPECT_EQ(error_of("[packing]\npolydispersity = 0.0\n"), "");
}

TEST(Config, NonPositiveRadiusIsRejected) {
  for (const char* value : {"0", "0.0", "-0.02"}) {
    const std::string m = error_of(std::string("[packing]\nmean_radius = ") + value + "\n");
    expect_names(m, "packing.mean_radius");
    EXPECT_TRUE(contains(m, "expected (0, inf)")) << m;
  }
}

TEST(Config, NonFiniteRealIsRejected) {
  for (const char* value : {"nan", "inf", "-inf"}) {
    const std::string m = error_of(std::string("[contact]\nfriction = ") + value + "\n");
    expect_names(m, "contact.friction");
    EXPECT_TRUE(contains(m, "must be a finite number")) << m;
  }
}

TEST(Config, NegativeSeedIsRejected) {
  const std::string m = error_of("[packing]\nseed = -1\n");
  expect_names(m, "packing.seed");
  EXPECT_TRUE(contains(m, "out of range")) << m;
}

TEST(Config, IntegerOutOfRangeShowsItsClosedRange) {
  const std::string m = error_of("[loading]\nsamples_per_branch = 1\n");
  expect_names(m, "loading.samples_per_branch");
  EXPECT_TRUE(contains(m, "= 1 is out of range: expected [2, 1000000]")) << m;
}

TEST(Config, UnknownDampingModeListsTheChoices) {
  const std::string m = error_of("[damping]\nmode = \"restitutoin\"\n");
  expect_names(m, "damping.mode");
  EXPECT_TRUE(contains(m, "is not one of \"restitution\", \"coefficient\"")) << m;
  EXPECT_TRUE(contains(m, "did you mean \"restitution\"?")) << m;
}

TEST(Config, UnknownContactLawIsRejected) {
  const std::string m = error_of("[contact]\nlaw = \"hertz\"\n");
  expect_names(m, "contact.law");
  EXPECT_TRUE(contains(m, "\"linear\"")) << m;
}

TEST(Config, RestitutionBelowTheUnderdampedLimitIsRejected) {
  // exp(-2) ~ 0.135 is the least restitution of an underdamped clamped linear contact.
  const std::string m = error_of("[damping]\nrestitution = 0.1\n");
  expect_names(m, "damping.restitution");
  EXPECT_EQ(error_of("[damping]\nrestitution = 1\n"), "");
}

TEST(Config, FirstErrorInTheFileIsReported) {
  // Two errors; toml++ iterates keys alphabetically, the file order puts height first.
  const std::string m = error_of("[packing]\nheight = -1.0\ndensity = -1.0\n");
  expect_names(m, "packing.height");
  EXPECT_FALSE(contains(m, "density")) << m;
}

// ---------------------------------------------------------------------------- across keys

TEST(Config, TooManyGrainsForTheBoxIsRejectedWithFraction) {
  // 5000 pi (1 + 0.25/3) / (50 x 150) = 2.27 > 0.5.
  const std::string m = error_of("[packing]\ngrains = 5000\n");
  expect_names(m, "packing.grains");
  EXPECT_TRUE(contains(m, "packing.grains = 5000 do not fit: expected area fraction 2.3 in a "
                          "50 x 150 Rav box"))
      << m;
  EXPECT_TRUE(contains(m, "packing.width")) << m;
}

TEST(Config, ThePaperPackingsFitTheBox) {
  // 1000 grains in 50 x 150 Rav at delta = 0.7: 1000 pi (1 + 0.49/3) / 7500 = 0.487.
  EXPECT_EQ(error_of("[packing]\npolydispersity = 0.7\n"), "");
}

TEST(Config, ManyGrainsAreAcceptedFromAPackingFile) {
  EXPECT_EQ(error_of("[packing]\ngrains = 5000\nfile = \"packing.csv\"\n"), "");
}

TEST(Config, NarrowPeriodicBoxIsRejected) {
  // 2 (2 (1 + 0.5) + 0.2) = 6.4 Rav; grains = 10 keeps the area fraction small.
  const std::string m = error_of("[packing]\ngrains = 10\nwidth = 6\n");
  expect_names(m, "packing.width");
  EXPECT_TRUE(contains(m, "= 6.4 Rav")) << m;
  EXPECT_TRUE(contains(m, "neighbors.skin")) << m;
  EXPECT_EQ(error_of("[packing]\ngrains = 10\nwidth = 6.4\n"), "");
}

TEST(Config, TimeStepAboveStabilityLimitIsRejected) {
  const std::string m = error_of("[time]\nstep = 1e-5\n");
  expect_names(m, "time.step");
  EXPECT_TRUE(contains(m, "time.step = 1e-05 s exceeds the stability limit 0.1 t_c = 4.6e-07 s"))
      << m;
}

TEST(Config, TimeStepBelowStabilityLimitIsAccepted) {
  EXPECT_EQ(parse_config("[time]\nstep = 4e-7\n", kFile).time.step, 4e-7);
}

TEST(Config, MinCyclesAboveMaxCyclesIsRejected) {
  const std::string m = error_of("[loading]\nmin_cycles = 5\nmax_cycles = 3\n");
  expect_names(m, "loading.min_cycles");
  EXPECT_TRUE(contains(m, "loading.min_cycles = 5 exceeds loading.max_cycles = 3")) << m;
}

// ---------------------------------------------------------------------------- physics

TEST(Config, ContactTimeOfPaperGrains) {
  // delta = 0.5, Rav = 0.02 m -> r_min = 0.01 m; m_min = 2650 pi 1e-4 = 0.8325 kg/m;
  // m_eff = m_min / 2 = 0.4163 kg/m; t_c = pi sqrt(0.4163 / 1.913e11) = 4.634e-6 s.
  const double tc = contact_time_min(Config{});
  EXPECT_NEAR(tc, 4.634e-6, 1e-3 * 4.634e-6);
}

TEST(Config, ContactTimeScalesWithTheSmallestRadius) {
  // t_c ~ r_min at fixed density and stiffness: monodisperse grains are twice the smallest.
  Config mono;
  mono.packing.polydispersity = 0.0;
  EXPECT_NEAR(contact_time_min(mono) / contact_time_min(Config{}), 2.0, 1e-12);
}

// ---------------------------------------------------------------------------- documents

TEST(Config, DocsConfigMdMatchesTable) {
  const auto path = std::filesystem::path(GS_SOURCE_DIR) / "docs" / "CONFIG.md";
  EXPECT_EQ(read_file(path), parameter_table_markdown())
      << path << " is out of date with the parameter table in sim/config.cpp; regenerate it:\n"
      << "  build/app/granular-sim check --defaults --markdown > docs/CONFIG.md";
}

TEST(Config, MarkdownHasOneTablePerSection) {
  const std::string md = parameter_table_markdown();
  EXPECT_TRUE(md.starts_with("# Configuration reference\n")) << md;
  for (const char* section : {"packing", "contact", "damping", "time", "integrator", "neighbors",
                              "compaction", "loading", "safety"})
    EXPECT_TRUE(contains(md, std::string("\n## [") + section + "]\n")) << section;
  for (const ParameterInfo& p : parameter_table())
    EXPECT_TRUE(contains(md, "| `" + p.key + "` |")) << p.key;
}

TEST(Config, TextTableHasOneAlignedLinePerKey) {
  const std::string text = parameter_table_text();
  std::istringstream lines(text);
  std::string line;
  std::size_t count = 0, type_column = std::string::npos;
  while (std::getline(lines, line)) {
    const std::size_t column = line.find(count == 0 ? "TYPE" : "  ");
    if (count == 0) type_column = column;
    ++count;
  }
  EXPECT_EQ(count, parameter_table().size() + 1);
  for (const ParameterInfo& p : parameter_table()) {
    const std::size_t at = text.find("\n" + p.key + " ");
    ASSERT_NE(at, std::string::npos) << p.key;
    EXPECT_EQ(text.compare(at + 1 + type_column, p.type.size(), p.type), 0) << p.key;
  }
}

}  // namespace
}  // namespace gs
