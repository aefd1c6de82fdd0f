// Resume after damage: a checkpoint that is truncated, has a flipped byte, is missing, or
// belongs to another run is detected, set aside as evidence (never overwritten), journaled,
// and the run continues from the newest valid checkpoint to the same bits as an undamaged run.
// A checkpoint write that fails ends the run with exit 1 and leaves it resumable.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "checkpoints/journal.hpp"
#include "run_fixtures.hpp"
#include "app/runner.hpp"

namespace fs = std::filesystem;
using namespace gs;

namespace {

RunOptions quiet(std::int64_t stop_after = -1) {
  RunOptions o;
  o.progress = false;
  o.stop_after_cycle = stop_after;
  return o;
}

// The reference: the small run straight through. Damaged copies of a run stopped after
// cycle 2 must end with the same digests.
class Recovery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new fs::path(test::fresh_dir("recovery-reference"));
    ASSERT_EQ(run_new(test::small_run_config(), *reference_, quiet()), 0);
    stopped_ = new fs::path(test::fresh_dir("recovery-stopped"));
    ASSERT_EQ(run_new(test::small_run_config(), *stopped_, quiet(2)), 0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_);
    fs::remove_all(*stopped_);
    delete reference_;
    delete stopped_;
  }
  // A private copy of the stopped run to damage.
  fs::path copy(const std::string& name) {
    const fs::path d = test::fresh_dir(name);
    fs::copy(*stopped_, d, fs::copy_options::recursive);
    return d;
  }
  static std::vector<ckpt::Event> skipped(const fs::path& run) {
    std::vector<ckpt::Event> out;
    for (const auto& e : ckpt::read_journal(run / "journal.jsonl").events)
      if (e.type == "checkpoint_skipped") out.push_back(e);
    return out;
  }
  static fs::path* reference_;
  static fs::path* stopped_;
};
fs::path* Recovery::reference_ = nullptr;
fs::path* Recovery::stopped_ = nullptr;

void truncate_half(const fs::path& f) { fs::resize_file(f, fs::file_size(f) / 2); }

void flip_byte(const fs::path& f, std::uintmax_t at) {
  std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(at));
  char c;
  io.get(c);
  io.seekp(static_cast<std::streamoff>(at));
  io.put(static_cast<char>(c ^ 0x10));
}

}  // namespace

TEST_F(Recovery, TruncatedNewestCheckpointIsSetAsideAndTheRunEndsBitIdentical) {
  const fs::path run = copy("truncated");
  truncate_half(run / "checkpoints" / "cycle-0002.h5");
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0002.h5.rejected"));
  const auto s = skipped(run);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(std::get<std::string>(*s[0].find("reason")).find("cycle-0002.h5"), std::string::npos);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

TEST_F(Recovery, FlippedByteInADatasetIsDetectedByTheDigest) {
  const fs::path run = copy("flipped");
  const fs::path f = run / "checkpoints" / "cycle-0002.h5";
  // Flip a byte well inside the file: somewhere in the datasets' data (the file is mostly data).
  flip_byte(f, fs::file_size(f) * 3 / 5);
  ASSERT_EQ(resume_run(run, quiet()), 0);
  const auto s = skipped(run);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0002.h5.rejected"));
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

TEST_F(Recovery, MissingNewestCheckpointFallsBackToThePreviousOne) {
  const fs::path run = copy("missing");
  fs::remove(run / "checkpoints" / "cycle-0002.h5");
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

TEST_F(Recovery, CheckpointOfAForeignRunIsRefusedByItsRunId) {
  // Another configuration's checkpoint dropped into this run as its newest file.
  Config other = test::small_run_config();
  other.packing.seed = 99;
  const fs::path foreign = test::fresh_dir("foreign");
  ASSERT_EQ(run_new(other, foreign, quiet(0)), 0);
  const fs::path run = copy("with-foreign");
  fs::copy_file(foreign / "checkpoints" / "cycle-0000.h5", run / "checkpoints" / "cycle-0003.h5");
  ASSERT_EQ(resume_run(run, quiet()), 0);
  const auto s = skipped(run);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(std::get<std::string>(*s[0].find("reason")).find("another run"), std::string::npos);
  // The foreign file is kept aside; the run's own cycle 3 is written normally.
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0003.h5.rejected"));
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
  fs::remove_all(foreign);
}

TEST_F(Recovery, JournalWithACutLastLineStillResumes) {
  const fs::path run = copy("cut-journal");
  const fs::path j = run / "journal.jsonl";
  fs::resize_file(j, fs::file_size(j) - 10);  // the last event loses its end and newline
  ASSERT_EQ(resume_run(run, quiet()), 0);
  const auto read = ckpt::read_journal(j);
  EXPECT_FALSE(read.truncated_tail);
  EXPECT_EQ(read.events.back().type, "run_finished");
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

// A checkpoint that is not the run's last is written by a second thread while the run goes
// on (app/runner.cpp). Its failure must still end the run with exit 1 before the journal
// takes any later event (the next cycle's peak), and the run must resume from the checkpoint
// before it to the same end.
TEST_F(Recovery, AFailedBackgroundWriteEndsTheRunBeforeAnyLaterEvent) {
  const fs::path run = copy("background-failure");
  const fs::path dir = run / "checkpoints";
  fs::remove(dir / "cycle-0002.h5");  // resume starts from cycle 1, so cycle 2 is written again
  fs::remove(dir / "cycle-0002.xmf");
  fs::create_directory(dir / "cycle-0002.h5.tmp");  // in the way of its temporary file
  EXPECT_EQ(resume_run(run, quiet()), 1);
  const auto j = ckpt::read_journal(run / "journal.jsonl");
  ASSERT_GE(j.events.size(), 2u);
  const ckpt::Event& last = j.events.back();
  EXPECT_EQ(last.type, "run_failed");
  EXPECT_NE(std::get<std::string>(*last.find("reason")).find("cycle-0002.h5"), std::string::npos);
  // After the resume: cycle 2's peak, then the failure. No cycle_completed for the checkpoint
  // that was never written, nothing of cycle 3 (its peak comes half a cycle after the failed
  // boundary, while the writer had long finished).
  std::size_t resumed = 0;
  for (std::size_t k = 0; k < j.events.size(); ++k)
    if (j.events[k].type == "run_resumed") resumed = k;
  ASSERT_GT(resumed, 0u);
  std::vector<std::string> after;
  for (std::size_t k = resumed + 1; k < j.events.size(); ++k) after.push_back(j.events[k].type);
  EXPECT_EQ(after, (std::vector<std::string>{"cycle_peak", "run_failed"}));
  EXPECT_FALSE(fs::exists(dir / "cycle-0002.h5"));
  fs::remove(dir / "cycle-0002.h5.tmp");
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}

TEST_F(Recovery, AFailedCheckpointWriteEndsWithExitOneAndTheRunStaysResumable) {
  const fs::path run = copy("readonly");
  const fs::path dir = run / "checkpoints";
  // A read-only checkpoint directory: the next checkpoint cannot be created. (Root ignores
  // permission bits, so a file in the way of the temporary file makes the write fail too.)
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::create_directory(dir / "cycle-0003.h5.tmp");
  const auto before = test::checkpoint_digests(run);
  EXPECT_EQ(resume_run(run, quiet()), 1);
  const auto j = ckpt::read_journal(run / "journal.jsonl");
  EXPECT_EQ(j.events.back().type, "run_failed");
  EXPECT_NE(std::get<std::string>(*j.events.back().find("reason")).find("cycle-0003.h5"), std::string::npos);
  EXPECT_EQ(test::checkpoint_digests(run), before);  // nothing lost, nothing half-written
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add);
  fs::remove(dir / "cycle-0003.h5.tmp");
  ASSERT_EQ(resume_run(run, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(run), test::checkpoint_digests(*reference_));
  fs::remove_all(run);
}
