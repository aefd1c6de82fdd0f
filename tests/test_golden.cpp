// Checkpoints that later versions read: tests/data/format-V/run is a small run written by the
// version of the code that introduced checkpoint format V (scripts/golden; tests/data/README.md).
// Every one of them must stay readable: the analyzer analyses it, and `resume` either
// continues it to its end or refuses with a message naming the format. The golden run of the
// current format also pins the engine's bits: a fresh run of its run.toml computes the same
// checkpoints.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/run_directory.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;
namespace ckpt = gs::ckpt;
using gs::test::Result;
using gs::test::shell;

namespace {

const std::string kSim = std::string(GS_BINARY_DIR) + "/app/granular-sim";
const std::string kAnalyze = std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze";

// format version -> the golden run directory of that version
std::map<std::int64_t, fs::path> golden_runs() {
  std::map<std::int64_t, fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(GS_SOURCE_DIR) / "tests" / "data")) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind("format-", 0) == 0) out[std::stoll(n.substr(7))] = e.path() / "run";
  }
  return out;
}

// A scratch copy: the stored golden files are never written.
fs::path copy_of(const fs::path& run, const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gs-golden-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy(run, d / "run", fs::copy_options::recursive);
  return d;
}

std::map<std::int64_t, std::string> state_digests(const fs::path& run) {
  std::map<std::int64_t, std::string> out;
  for (const auto& c : ckpt::list_checkpoints(run))
    out[c.cycle] = std::get<std::string>(ckpt::read(c.file).root.at("state_digest"));
  return out;
}

// The digest of what the engine computed: every group (state, samples, peak) and the clock,
// without the provenance (configuration text, run_id, producer) that a new key or version
// changes while the arithmetic stays the same.
std::map<std::int64_t, std::string> physics_digests(const fs::path& run) {
  std::map<std::int64_t, std::string> out;
  for (const auto& c : ckpt::list_checkpoints(run)) {
    ckpt::Checkpoint k = ckpt::read(c.file);
    std::map<std::string, ckpt::Attribute> clock;
    for (const char* name : {"cycle", "step", "time"}) clock[name] = k.root.at(name);
    k.root = clock;
    out[c.cycle] = ckpt::digest(k);
  }
  return out;
}

}  // namespace

TEST(Golden, EveryFormatVersionUpToTheCurrentHasAGoldenRun) {
  const auto runs = golden_runs();
  for (std::int64_t v = 1; v <= ckpt::kFormatVersion; ++v)
    EXPECT_TRUE(runs.count(v)) << "tests/data/format-" << v << "/run is missing: run scripts/golden when raising "
                               << "kFormatVersion";
  for (const auto& [v, run] : runs) {
    const auto listed = ckpt::list_checkpoints(run);
    ASSERT_FALSE(listed.empty()) << run;
    EXPECT_EQ(std::get<std::int64_t>(ckpt::read(listed.front().file).root.at("format_version")), v) << run;
  }
}

TEST(Golden, TheAnalyzerReadsEveryGoldenRun) {
  for (const auto& [v, run] : golden_runs()) {
    const fs::path d = copy_of(run, "analyze-" + std::to_string(v));
    const Result a = shell(kAnalyze + " " + (d / "run").string() + " --no-figures --out " + (d / "analysis").string());
    EXPECT_EQ(a.code, 0) << "format " << v << ":\n" << a.output;
    EXPECT_TRUE(fs::exists(d / "analysis" / "summary.json")) << "format " << v;
    EXPECT_NE(a.output.find("cycle"), std::string::npos) << a.output;
    fs::remove_all(d);
  }
}

TEST(Golden, ResumeContinuesEveryGoldenRunOrRefusesNamingTheFormat) {
  for (const auto& [v, run] : golden_runs()) {
    const fs::path d = copy_of(run, "resume-" + std::to_string(v));
    const auto before = state_digests(d / "run");
    const Result r = shell(kSim + " resume " + (d / "run").string());
    if (r.code == 2) {
      EXPECT_NE(r.output.find("format"), std::string::npos) << "format " << v << " refused without saying why:\n"
                                                            << r.output;
    } else {
      ASSERT_EQ(r.code, 0) << "format " << v << ":\n" << r.output;
      const auto after = state_digests(d / "run");
      EXPECT_GT(after.size(), before.size()) << "format " << v << ": resume added no cycle";
      for (const auto& [cycle, digest] : before) EXPECT_EQ(after.at(cycle), digest) << "cycle " << cycle;
      bool finished = false;
      for (const auto& e : ckpt::read_journal(d / "run" / ckpt::kJournalFile).events) finished |= e.type == "run_finished";
      EXPECT_TRUE(finished) << "format " << v;
    }
    fs::remove_all(d);
  }
}

TEST(Golden, AFreshRunOfTheCurrentGoldenConfigurationWritesTheSameBits) {
  const auto runs = golden_runs();
  ASSERT_TRUE(runs.count(ckpt::kFormatVersion));
  const fs::path golden = runs.at(ckpt::kFormatVersion);
  const fs::path d = fs::temp_directory_path() / ("gs-golden-fresh-" + std::to_string(getpid()));
  fs::remove_all(d);
  const auto stored = physics_digests(golden);
  const Result r = shell(kSim + " run " + (golden / ckpt::kRunConfigFile).string() + " --out " + (d / "run").string() +
                         " --max-cycles " + std::to_string(stored.rbegin()->first));
  ASSERT_EQ(r.code, 0) << r.output;
  // A difference means the engine's arithmetic changed: if that is intended, it is a new
  // result, and the golden run of the current format is rewritten (scripts/golden --force).
  EXPECT_EQ(physics_digests(d / "run"), stored);
  fs::remove_all(d);
}
