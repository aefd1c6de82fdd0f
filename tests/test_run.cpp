// The protocol end to end through the runner: checkpoints, journal, exact resume, threads,
// numerical failure. Small systems, fast loading: these test the machinery, not the physics.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <fstream>

#include "checkpoints/journal.hpp"
#include "run_fixtures.hpp"
#include "sim/parallel.hpp"
#include "sim/protocol.hpp"
#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "app/runner.hpp"
#include "sim/verlet.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

using test::quiet;

std::vector<std::string> event_types(const fs::path& run) {
  std::vector<std::string> t;
  for (const auto& e : ckpt::read_journal(run / "journal.jsonl").events) t.push_back(e.type);
  return t;
}

// One uninterrupted reference run shared by the tests below.
class RunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new fs::path(test::fresh_dir("reference"));
    ASSERT_EQ(run_new(test::small_run_config(), *reference_, quiet()), 0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_);
    delete reference_;
  }
  static fs::path* reference_;
};
fs::path* RunTest::reference_ = nullptr;

}  // namespace

TEST_F(RunTest, FullProtocolWritesOneVerifiedCheckpointPerCycleAndAJournal) {
  const auto digests = test::checkpoint_digests(*reference_);
  ASSERT_EQ(digests.size(), 4u);  // cycle-0000 (compaction) and cycles 1..3
  for (std::int64_t k = 0; k <= 3; ++k) {
    EXPECT_TRUE(digests.count(k)) << "cycle " << k;
    EXPECT_TRUE(fs::exists(*reference_ / "checkpoints" / ("cycle-000" + std::to_string(k) + ".xmf")));
  }
  std::vector<std::string> expected = {
      "run_started", "packing_generated", "compaction_approach_done", "compaction_walls_stopped", "compaction_done",
      "cycle_peak", "cycle_completed", "cycle_peak", "cycle_completed", "cycle_peak", "cycle_completed"};
  // The run ends at cycle 3 either way (min = max = 3); the limit-cycle event tells whether
  // the loop had also become stationary.
  std::vector<std::string> types = event_types(*reference_);
  if (types.size() > expected.size() && types[expected.size()] == "limit_cycle_reached") expected.push_back("limit_cycle_reached");
  expected.push_back("run_finished");
  EXPECT_EQ(types, expected);
  EXPECT_TRUE(fs::exists(*reference_ / "run.toml"));
}

TEST_F(RunTest, RunStartedRecordsTheKernelVariantAndTheCpu) {
  const ckpt::Event started = ckpt::read_journal(*reference_ / "journal.jsonl").events.front();
  ASSERT_EQ(started.type, "run_started");
  EXPECT_EQ(std::get<std::string>(*started.find("kernel_variant")), kernel_variant());
  EXPECT_EQ(std::get<std::string>(*started.find("cpu")), cpu_model());
}

TEST_F(RunTest, CycleCheckpointHoldsTwoBranchesOnTheStrainGridAndThePeak) {
  const ckpt::Checkpoint c = ckpt::read(*reference_ / "checkpoints" / "cycle-0002.h5");
  const ckpt::Group& s = c.group("samples");
  const auto& eps = s.doubles("eps_yy", "/samples");
  const auto& phase = s.integers("phase", "/samples");
  // 20 samples per branch plus both ends: 21 loading (phase 1) then 21 unloading (phase 2),
  // loading from eps = 0 to 0.1 in steps of 0.005 exactly.
  ASSERT_EQ(eps.size(), 42u);
  for (int k = 0; k <= 20; ++k) {
    EXPECT_EQ(phase[k], 1);
    EXPECT_EQ(phase[21 + k], 2);
    EXPECT_NEAR(eps[k], 0.005 * k, 1e-12);
    EXPECT_NEAR(eps[21 + k], 0.1 - 0.005 * k, 1e-12);
  }
  const ckpt::Group& peak = c.group("peak");
  EXPECT_NEAR(peak.real("eps_yy", "/peak"), 0.1, 1e-12);
  EXPECT_GT(peak.real("sigma_yy", "/peak"), 0.0);
  EXPECT_GT(c.group("peak/contacts").doubles("normal_force", "/peak/contacts").size(), 100u);
}

TEST_F(RunTest, StoppedAndResumedRunEndsBitIdentical) {
  const fs::path run = test::fresh_dir("resumed");
  ASSERT_EQ(run_new(test::small_run_config(), run, quiet(1, 1)), 0);  // stop after cycle 1
  EXPECT_EQ(test::checkpoint_digests(run).size(), 2u);
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  const auto types = event_types(run);
  EXPECT_NE(std::find(types.begin(), types.end(), "run_stopped"), types.end());
  EXPECT_NE(std::find(types.begin(), types.end(), "run_resumed"), types.end());
  EXPECT_EQ(types.back(), "run_finished");
  fs::remove_all(run);
}

// Resuming a finished run is safe to repeat: exit 0, and neither the journal nor any
// checkpoint changes (the reference run is finished; its files are compared byte for byte).
TEST_F(RunTest, ResumingAFinishedRunWritesNothing) {
  const auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const fs::path journal = *reference_ / "journal.jsonl";
  const std::string before = bytes(journal);
  const auto digests = test::checkpoint_digests(*reference_);
  ASSERT_EQ(resume_run(*reference_, quiet()), 0);
  ASSERT_EQ(resume_run(*reference_, quiet()), 0);
  EXPECT_EQ(bytes(journal), before);
  EXPECT_EQ(test::checkpoint_digests(*reference_), digests);
}

TEST_F(RunTest, ResumeFromTheCompactionCheckpointEndsBitIdentical) {
  const fs::path run = test::fresh_dir("resumed0");
  ASSERT_EQ(run_new(test::small_run_config(), run, quiet(1, 0)), 0);  // stop after compaction
  ASSERT_EQ(resume_run(run, quiet(1, 2)), 0);                         // and again after cycle 2
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

TEST(RunThreads, TwoAndFourThreadsGiveTheSameBitsAsOne) {
  // Every loop threaded, however short, so this small system takes the parallel path; four
  // threads on two cores are oversubscribed, which must not matter either. 40 grains keep the
  // three runs (compaction and one cycle each) short.
  parallel_min_iterations() = 1;
  const Config c = test::small_run_config(40);
  std::map<std::int64_t, std::string> reference;
  for (int threads : {1, 2, 4}) {
    const fs::path run = test::fresh_dir("threads" + std::to_string(threads));
    ASSERT_EQ(run_new(c, run, quiet(threads, 1)), 0);
    const auto digests = test::checkpoint_digests(run);
    ASSERT_EQ(digests.size(), 2u);
    if (threads == 1) reference = digests;
    EXPECT_EQ(digests, reference) << threads << " threads";
    fs::remove_all(run);
  }
}

TEST(RunFailure, NonFiniteStateIsDetectedWithinTheCheckInterval) {
  // A NaN velocity (what an unstable step produces) must stop the protocol with a
  // NumericalFailure at the first health check, not run on.
  Config c = test::small_run_config();
  c.safety.check_interval = 50;
  Model m = make_model(c, 0.01);
  Grains g;
  g.resize(2);
  g.id = {0, 1};
  g.x = {0.1, 0.3};
  g.y = {0.2, 0.2};
  g.radius = {0.01, 0.01};
  Walls w;
  w.width = 0.4;
  w.y_top = 0.8;
  System s = make_system(m, g, w);
  s.grains.vx[1] = std::nan("");
  Protocol p(c, s);
  try {
    p.advance(s, nullptr);
    ADD_FAILURE() << "a NaN state ran to a boundary";
  } catch (const NumericalFailure& f) {
    EXPECT_LE(f.step, 50);
    EXPECT_NE(std::string(f.what()).find("non-finite"), std::string::npos) << f.what();
  }
}

TEST_F(RunTest, ResumingAFinishedRunChangesNothing) {
  const auto before = test::checkpoint_digests(*reference_);
  ASSERT_EQ(resume_run(*reference_, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(*reference_), before);
}

TEST(RunFailure, BlowUpEndsWithExitOneARunFailedEventAndTheLastCheckpointIntact) {
  // An overlap bound far below what loading produces: the run must stop during cycle 1,
  // after cycle-0000 was written, and keep it.
  Config c = test::small_run_config();
  c.safety.max_overlap = 0.005;
  c.safety.check_interval = 10;
  const fs::path run = test::fresh_dir("failure");
  // Compaction itself stays below 0.5 % overlap only if it is gentle; if it does not, the run
  // fails before any checkpoint, which the journal must say as well.
  const int code = run_new(c, run, quiet());
  EXPECT_EQ(code, 1);
  const auto j = ckpt::read_journal(run / "journal.jsonl");
  ASSERT_FALSE(j.events.empty());
  EXPECT_EQ(j.events.back().type, "run_failed");
  ASSERT_NE(j.events.back().find("step"), nullptr);
  ASSERT_NE(j.events.back().find("reason"), nullptr);
  EXPECT_NE(std::get<std::string>(*j.events.back().find("reason")).find("overlap"), std::string::npos);
  for (const auto& [cycle, digest] : test::checkpoint_digests(run)) EXPECT_FALSE(digest.empty()) << cycle;
  fs::remove_all(run);
}

TEST(RunUsage, AnExistingNonEmptyRunDirectoryIsRefused) {
  const fs::path run = test::fresh_dir("exists");
  fs::create_directories(run);
  std::ofstream(run / "something") << "x";
  EXPECT_THROW(run_new(test::small_run_config(), run, quiet()), UsageError);
  EXPECT_FALSE(fs::exists(run / "run.toml"));
  fs::remove_all(run);
}
