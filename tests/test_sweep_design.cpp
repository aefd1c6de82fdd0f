// The sweep design (sweep/design.hpp): expansion into points with stable names, seed-major
// order, overrides of any configuration key, the points' identity digests (sweep/identity.hpp),
// the manifest, and bad sweep files refused with a message naming the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analyzer/results_table.hpp"
#include "app/snapshot.hpp"
#include "sweep/design.hpp"
#include "sweep/identity.hpp"
#include "sweep/manifest.hpp"

namespace fs = std::filesystem;
using namespace gs::sweep;

namespace {

const char* kBase =
    "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
    "[loading]\nmax_cycles = 3\nmin_cycles = 3\n";

Design parse(const std::string& sweep_part) { return parse_design(sweep_part + kBase, "my-sweep.toml"); }

std::string error_of(const std::string& text) {
  try {
    parse_design(text, "my-sweep.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The run.toml of a granular-sim whose parameter table lacked the key `field` (at its default
// here): today's text without the key's line.
std::string without_key(const std::string& toml, const std::string& field) {
  std::istringstream in(toml);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(field + " = ", 0) != 0) out += line + "\n";
  return out;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

}  // namespace

TEST(SweepDesign, ExpandsSeedMajorWithReadableNamesAndOverrides) {
  const Design d = parse(
      "[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.1, 0.5]\n"
      "\"packing.polydispersity\" = [0.0, 0.3, 0.7]\n");
  // 3 delta x 2 mu x 2 packings; delta is named first whatever the file's order.
  ASSERT_EQ(d.points.size(), 12u);
  ASSERT_EQ(d.axes.size(), 2u);
  EXPECT_EQ(d.axes[0].label, "delta");
  EXPECT_EQ(d.axes[1].label, "mu");
  EXPECT_EQ(d.points[0].name, "delta0_mu0.1_seed1");
  EXPECT_EQ(d.points[1].name, "delta0_mu0.5_seed1");
  EXPECT_EQ(d.points[5].name, "delta0.7_mu0.5_seed1");
  EXPECT_EQ(d.points[6].name, "delta0_mu0.1_seed2");  // the second packing after the whole grid
  EXPECT_EQ(d.points[11].index, 11);
  EXPECT_DOUBLE_EQ(d.points[5].config.packing.polydispersity, 0.7);
  EXPECT_DOUBLE_EQ(d.points[5].config.contact.friction, 0.5);
  EXPECT_EQ(d.points[6].config.packing.seed, 2u);
  EXPECT_EQ(d.points[6].config.packing.grains, 60);  // the base is kept
  EXPECT_NE(d.points[6].config_toml.find("grains = 60"), std::string::npos);
}

TEST(SweepDesign, AnyConfigurationKeyCanBeAnAxisAndSeedsCanBeListed) {
  const Design d = parse("[sweep]\nseeds = [7, 11]\n[sweep.parameters]\n\"damping.restitution\" = [0.5, 0.9]\n");
  ASSERT_EQ(d.points.size(), 4u);
  EXPECT_EQ(d.points[0].name, "restitution0.5_seed07");
  EXPECT_EQ(d.points[3].name, "restitution0.9_seed11");
  EXPECT_DOUBLE_EQ(d.points[3].config.damping.restitution, 0.9);
  EXPECT_EQ(d.points[3].config.packing.seed, 11u);
}

TEST(SweepDesign, DigestDependsOnTheDesignOnly) {
  const std::string s = "[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.1, 0.5]\n";
  EXPECT_EQ(parse(s).digest, parse("# a comment\n" + s).digest);
  EXPECT_NE(parse(s).digest, parse("[sweep]\npackings = 3\n[sweep.parameters]\n\"contact.friction\" = [0.1, 0.5]\n").digest);
}

TEST(SweepDesign, IdentityNamesTheKeysThatDifferFromTheirReferenceValues) {
  const Design d = parse("[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.5]\n");
  EXPECT_EQ(identity_text(gs::Config{}), "");
  // The base's keys and the point's values, in key order; min_cycles = 3 and seed 1 are the
  // reference values and left out.
  EXPECT_EQ(identity_text(d.points[1].config),
            "contact.friction = 0.5\nloading.max_cycles = 3\npacking.grains = 60\npacking.height = 30.0\n"
            "packing.seed = 2\npacking.width = 15.0\n");
  EXPECT_EQ(identity_text(d.points[0].config).find("packing.seed"), std::string::npos);
  EXPECT_EQ(d.points[1].config_digest, gs::analysis::text_digest(identity_text(d.points[1].config)));
  EXPECT_EQ(d.points[1].config_digest, config_digest(d.points[1].config));
  // The same configuration written otherwise (keys in another order, a key at its default): the
  // same digests.
  const Design same = parse_design(
      "[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.5]\n"
      "[loading]\nmin_cycles = 3\nmax_cycles = 3\n[packing]\nmax_initial_overlap = 0.25\nheight = 30.0\nwidth = 15.0\n"
      "grains = 60\n",
      "my-sweep.toml");
  EXPECT_EQ(same.points[1].config_digest, d.points[1].config_digest);
  EXPECT_EQ(same.digest, d.digest);
  // A run.toml written before a key existed reads as the same configuration (the key takes its
  // default): the same digest, though its text, and so its text form, differ.
  const std::string earlier = without_key(d.points[1].config_toml, "max_initial_overlap");
  ASSERT_NE(earlier, d.points[1].config_toml);
  EXPECT_EQ(config_digest(gs::parse_config(earlier, "run.toml")), d.points[1].config_digest);
  EXPECT_NE(gs::analysis::text_digest(earlier), gs::analysis::text_digest(d.points[1].config_toml));
  // Another value, even a close one: another digest.
  const Design other = parse("[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.5000001]\n");
  EXPECT_NE(other.points[1].config_digest, d.points[1].config_digest);
  EXPECT_NE(other.digest, d.digest);
}

TEST(SweepDesign, EveryConfigurationKeyHasAReferenceValue) {
  // A key added to the parameter table without one is identified against its current default,
  // and a later change of that default would go unseen: add it to kReference
  // (sweep/identity.cpp) with the default it has.
  EXPECT_EQ(keys_without_reference(), std::vector<std::string>{});
}

TEST(SweepDesign, BadFilesNameTheFileAndTheKey) {
  const std::string e1 = error_of("[sweep]\npacking = 2\n");
  EXPECT_NE(e1.find("my-sweep.toml"), std::string::npos) << e1;
  EXPECT_NE(e1.find("sweep.packing"), std::string::npos) << e1;
  const std::string e2 = error_of("[sweep]\n[sweep.parameters]\n\"packing.grain\" = [10]\n");
  EXPECT_NE(e2.find("packing.grain"), std::string::npos) << e2;
  EXPECT_NE(e2.find("not a configuration key"), std::string::npos) << e2;
  // A value out of range: the point and the key are named.
  const std::string e3 = error_of(std::string("[sweep]\n[sweep.parameters]\n\"packing.polydispersity\" = [0.3, 1.5]\n") + kBase);
  EXPECT_NE(e3.find("my-sweep.toml (point 1"), std::string::npos) << e3;
  EXPECT_NE(e3.find("packing.polydispersity"), std::string::npos) << e3;
  const std::string e4 = error_of("[sweep]\npackings = 2\nseeds = [1]\n");
  EXPECT_NE(e4.find("sweep.packings"), std::string::npos) << e4;
  const std::string e5 = error_of("[packing]\ngrains = 10\n");
  EXPECT_NE(e5.find("missing table [sweep]"), std::string::npos) << e5;
  const std::string e6 = error_of("[sweep]\n[sweep.parameters]\n\"contact.friction\" = []\n");
  EXPECT_NE(e6.find("non-empty array"), std::string::npos) << e6;
  const std::string e7 = error_of("[sweep]\nbase = \"no-such-base.toml\"\n");
  EXPECT_NE(e7.find("no-such-base.toml"), std::string::npos) << e7;
}

TEST(SweepDesign, PointListsAreParsedAndChecked) {
  EXPECT_EQ(parse_point_list("5,1,2-4", 10), (std::vector<std::int64_t>{5, 1, 2, 3, 4}));
  EXPECT_THROW(parse_point_list("10", 10), SweepError);
  EXPECT_THROW(parse_point_list("1,1", 10), SweepError);
  EXPECT_THROW(parse_point_list("3-1", 10), SweepError);
  EXPECT_THROW(parse_point_list("x", 10), SweepError);
}

TEST(SweepDesign, ManifestRecordsThePointsAndRefusesAnotherDesign) {
  const fs::path dir = fs::temp_directory_path() / ("gs-sweep-manifest-" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Design a = parse("[sweep]\npackings = 2\n");
  write_or_check_manifest(a, dir);
  std::ifstream in(dir / "sweep.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"design_digest\": \"" + a.digest + "\""), std::string::npos);
  EXPECT_NE(text.find("\"name\": \"seed2\""), std::string::npos) << text;
  EXPECT_NO_THROW(write_or_check_manifest(a, dir));  // the same design again
  const Design b = parse("[sweep]\npackings = 3\n");
  try {
    write_or_check_manifest(b, dir);
    ADD_FAILURE() << "another design was accepted";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("another sweep"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(SweepDesign, ManifestInTheTextFormIsThisDesignAndIsWrittenAgain) {
  const fs::path dir = fs::temp_directory_path() / ("gs-sweep-manifest-text-" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Design a = parse("[sweep]\npackings = 2\n");
  write_or_check_manifest(a, dir);
  EXPECT_NE(slurp(dir / "sweep.json").find("\"config_digest\": \"" + a.points[1].config_digest + "\""), std::string::npos);
  // The text form, as a granular-sweep of digests over run.toml texts writes it: the design
  // digest over the points' run.toml and no point digests.
  const auto manifest_with = [&](const std::string& digest) {
    std::string text = manifest_json(a, dir);
    replace_all(text, a.digest, digest);
    for (const Point& p : a.points) replace_all(text, "\"config_digest\": \"" + p.config_digest + "\",", "");
    std::ofstream(dir / "sweep.json") << text;
  };
  manifest_with(design_digest(a, [](const Point& p) { return p.config_toml; }));
  ASSERT_EQ(slurp(dir / "sweep.json").find("config_digest"), std::string::npos);
  EXPECT_NO_THROW(write_or_check_manifest(a, dir));
  EXPECT_EQ(slurp(dir / "sweep.json"), manifest_json(a, dir));  // written again with this design's digests
  // Written when the parameter table had no packing.max_initial_overlap: its run.toml texts are
  // those of the points' run directories, and without them it cannot be told from another design.
  const std::string earlier = design_digest(a, [](const Point& p) { return without_key(p.config_toml, "max_initial_overlap"); });
  manifest_with(earlier);
  EXPECT_THROW(write_or_check_manifest(a, dir), SweepError);
  for (const Point& p : a.points) {
    fs::create_directories(point_dir(dir, p));
    std::ofstream(point_dir(dir, p) / "run.toml") << without_key(p.config_toml, "max_initial_overlap");
  }
  EXPECT_NO_THROW(write_or_check_manifest(a, dir));
  EXPECT_EQ(slurp(dir / "sweep.json"), manifest_json(a, dir));
  // The run_id of each point is its run's (docs/CHECKPOINT.md: the digest of its run.toml text).
  for (const Point& p : a.points)
    EXPECT_NE(slurp(dir / "sweep.json").find("\"run_id\": \"" + gs::run_id_of(without_key(p.config_toml, "max_initial_overlap")) + "\""),
              std::string::npos) << p.name;
  // A run directory of another configuration does not make it this design's.
  manifest_with(earlier);
  std::ofstream(point_dir(dir, a.points[1]) / "run.toml") << without_key(a.points[0].config_toml, "max_initial_overlap");
  EXPECT_THROW(write_or_check_manifest(a, dir), SweepError);
  fs::remove_all(dir);
}
