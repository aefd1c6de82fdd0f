// One writer per run directory (checkpoints/run_directory.hpp): the lock excludes a second
// writer in this process and in others, dies with its holder (kill -9 included), and makes a
// second `resume` or `run` exit 2 naming the holder without writing anything; the analyzer
// reads a run while it is written; Ctrl-C ends a run cleanly and lets go of the lock. Also the
// run directory's file names and listing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "checkpoints/journal.hpp"
#include "checkpoints/run_directory.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;
using gs::test::Result;
using gs::test::shell;
using gs::test::slurp;
namespace ckpt = gs::ckpt;

namespace {

const std::string kSim = std::string(GS_BINARY_DIR) + "/app/granular-sim";
const std::string kAnalyze = std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze";

fs::path scratch(const std::string& name) { return gs::test::scratch("one-writer", name); }

// 150 grains cycled 8 times at I = 3e-4: about a second of loading, long enough for a second
// process to arrive while the first one writes.
fs::path config_file(const fs::path& dir) {
  const fs::path f = dir / "run.in.toml";
  std::ofstream(f) << "[packing]\ngrains = 150\nwidth = 15.0\nheight = 80.0\n"
                      "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                      "[loading]\ninertial_number = 3e-4\nsamples_per_branch = 20\nmax_cycles = 8\nmin_cycles = 8\n";
  return f;
}

// Every file of RUN (relative name -> bytes), the writer lock excepted.
std::map<std::string, std::string> contents(const fs::path& run) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(run))
    if (e.is_regular_file() && e.path().filename() != ckpt::kWriterLockFile)
      out[fs::relative(e.path(), run).string()] = slurp(e.path());
  return out;
}

std::map<std::string, int> event_counts(const fs::path& run) {
  std::map<std::string, int> n;
  for (const auto& e : ckpt::read_journal(run / ckpt::kJournalFile).events) ++n[e.type];
  return n;
}

std::map<std::int64_t, std::string> digests(const fs::path& run) {
  std::map<std::int64_t, std::string> out;
  for (const auto& e : ckpt::read_journal(run / ckpt::kJournalFile).events)
    if (e.type == "cycle_completed" || e.type == "checkpoint_adopted")
      out[std::get<std::int64_t>(*e.find("cycle"))] = std::get<std::string>(*e.find("digest"));
  return out;
}

// A run stopped after its first cycle: what `resume` continues.
fs::path partial_run(const fs::path& d) {
  const fs::path run = d / "run";
  const Result r = shell(kSim + " run " + config_file(d).string() + " --out " + run.string() + " --max-cycles 1");
  EXPECT_EQ(r.code, 0) << r.output;
  return run;
}

}  // namespace

TEST(RunDirectory, CheckpointNamesHaveAtLeastFourDigitsAndAnyMore) {
  EXPECT_EQ(ckpt::checkpoint_file_name(0), "cycle-0000.h5");
  EXPECT_EQ(ckpt::checkpoint_file_name(7), "cycle-0007.h5");
  EXPECT_EQ(ckpt::checkpoint_file_name(10000), "cycle-10000.h5");
  EXPECT_EQ(ckpt::checkpoint_cycle("cycle-10000.h5"), 10000);
  EXPECT_EQ(ckpt::checkpoint_cycle("cycle-0012.h5"), 12);
  for (const char* not_one : {"cycle-12.h5", "cycle-00012.h5", "cycle-0012.h5.tmp", "cycle-0012.h5.rejected",
                              "cycle-0012.xmf", "cycle-00a2.h5", "cycle-.h5", "cycle-0012.h5.rejected.xmf"})
    EXPECT_FALSE(ckpt::checkpoint_cycle(not_one).has_value()) << not_one;
}

TEST(RunDirectory, ListingSortsByCycleNotByNameAndSkipsEverythingElse) {
  const fs::path d = scratch("listing");
  fs::create_directories(d / "checkpoints");
  for (const char* f : {"cycle-9999.h5", "cycle-10000.h5", "cycle-0003.h5", "cycle-0004.h5.tmp",
                        "cycle-0002.h5.rejected", "cycle-0003.xmf"})
    std::ofstream(d / "checkpoints" / f) << "x";
  const auto listed = ckpt::list_checkpoints(d);
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0].cycle, 3);
  EXPECT_EQ(listed[1].cycle, 9999);
  EXPECT_EQ(listed[2].cycle, 10000);
  EXPECT_EQ(listed[2].file, d / "checkpoints" / "cycle-10000.h5");
  EXPECT_TRUE(ckpt::list_checkpoints(d / "nothing").empty());
  fs::remove_all(d);
}

TEST(WriterLock, ExcludesASecondWriterAndNamesTheHolder) {
  const fs::path d = scratch("exclusive");
  {
    const ckpt::WriterLock held = ckpt::WriterLock::acquire(d);
    EXPECT_NE(slurp(d / ckpt::kWriterLockFile).find("pid " + std::to_string(getpid()) + " on "), std::string::npos);
    try {
      ckpt::WriterLock::acquire(d);
      ADD_FAILURE() << "a second lock was granted";
    } catch (const ckpt::RunLocked& e) {
      EXPECT_NE(e.holder.find("pid " + std::to_string(getpid())), std::string::npos) << e.holder;
      EXPECT_NE(std::string(e.what()).find(ckpt::kWriterLockFile), std::string::npos) << e.what();
      EXPECT_NE(e.holder.find(" since "), std::string::npos) << e.holder;
    }
  }
  // Released: the file is gone and the next writer gets the lock.
  EXPECT_FALSE(fs::exists(d / ckpt::kWriterLockFile));
  EXPECT_NO_THROW(ckpt::WriterLock::acquire(d));
  fs::remove_all(d);
}

TEST(WriterLock, AStaleLockFileIsTakenOver) {
  const fs::path d = scratch("stale");
  std::ofstream(d / ckpt::kWriterLockFile) << "pid 1 on elsewhere since 2000-01-01T00:00:00Z\n";
  const ckpt::WriterLock held = ckpt::WriterLock::acquire(d);
  EXPECT_NE(slurp(d / ckpt::kWriterLockFile).find("pid " + std::to_string(getpid())), std::string::npos);
  fs::remove_all(d);
}

TEST(WriterLock, TheKernelReleasesItWhenTheHolderIsKilled) {
  const fs::path d = scratch("killed");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(ready[0]);
    const ckpt::WriterLock held = ckpt::WriterLock::acquire(d);
    const char c = 'x';
    if (write(ready[1], &c, 1) != 1) _exit(3);
    pause();
    _exit(0);
  }
  close(ready[1]);
  char c;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  close(ready[0]);
  try {
    ckpt::WriterLock::acquire(d);
    ADD_FAILURE() << "granted while the child holds it";
  } catch (const ckpt::RunLocked& e) {
    EXPECT_NE(e.holder.find("pid " + std::to_string(child)), std::string::npos) << e.holder;
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::exists(d / ckpt::kWriterLockFile));  // left behind by the dead holder
  EXPECT_NO_THROW(ckpt::WriterLock::acquire(d));
  fs::remove_all(d);
}

TEST(OneWriter, ResumeOfARunBeingWrittenExitsTwoNamingTheHolderAndWritesNothing) {
  const fs::path d = scratch("resume-held");
  const fs::path run = partial_run(d);
  const auto before = contents(run);
  const ckpt::WriterLock held = ckpt::WriterLock::acquire(run);
  const Result r = shell(kSim + " resume " + run.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("being written by pid " + std::to_string(getpid()) + " on "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(ckpt::kWriterLockFile), std::string::npos) << r.output;
  EXPECT_EQ(contents(run), before);
  fs::remove_all(d);
}

TEST(OneWriter, RunIntoADirectoryBeingWrittenExitsTwoAndWritesNothing) {
  const fs::path d = scratch("run-held");
  const fs::path run = d / "run";
  fs::create_directories(run);
  const ckpt::WriterLock held = ckpt::WriterLock::acquire(run);
  const Result r = shell(kSim + " run " + config_file(d).string() + " --out " + run.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("being written by pid " + std::to_string(getpid())), std::string::npos) << r.output;
  EXPECT_TRUE(contents(run).empty());
  fs::remove_all(d);
}

TEST(OneWriter, TwoResumesAtOnceWriteEveryEventOnce) {
  const fs::path d = scratch("two-resumes");
  const fs::path run = partial_run(d);
  // Both started together; each prints its exit code on a line of its own.
  const std::string resume = kSim + " resume " + run.string();
  const Result both = shell("(" + resume + " >" + (d / "a.log").string() + " 2>&1; echo A=$?) & (" + resume + " >" +
                            (d / "b.log").string() + " 2>&1; echo B=$?) & wait");
  const bool a_ok = both.output.find("A=0") != std::string::npos, b_ok = both.output.find("B=0") != std::string::npos;
  const bool a_refused = both.output.find("A=2") != std::string::npos;
  const bool b_refused = both.output.find("B=2") != std::string::npos;
  // One ran; the other was refused at once, or (on a very slow start) found the run finished.
  EXPECT_TRUE((a_ok && b_refused) || (b_ok && a_refused) || (a_ok && b_ok))
      << both.output << slurp(d / "a.log") << slurp(d / "b.log");
  const std::string refused_log = slurp(d / (a_refused ? "a.log" : "b.log"));
  if (a_refused || b_refused) {
    EXPECT_NE(refused_log.find("being written by pid"), std::string::npos) << refused_log;
  }
  const auto n = event_counts(run);
  EXPECT_EQ(n.at("run_started"), 1);
  EXPECT_EQ(n.at("run_resumed"), 1);
  EXPECT_EQ(n.at("cycle_completed"), 8);
  EXPECT_LE(n.count("limit_cycle_reached") ? n.at("limit_cycle_reached") : 0, 1);
  EXPECT_EQ(n.at("run_finished"), 1);
  EXPECT_FALSE(fs::exists(run / ckpt::kWriterLockFile));
  fs::remove_all(d);
}

TEST(OneWriter, AResumeKilledWithSigkillLeavesNoLockThatBlocksTheNext) {
  const fs::path d = scratch("kill-holder");
  const fs::path whole = d / "whole";
  ASSERT_EQ(shell(kSim + " run " + config_file(d).string() + " --out " + whole.string()).code, 0);
  const fs::path run = partial_run(d);
  // Started in the background; killed with SIGKILL through the pid its lock file names, once
  // it has completed a cycle of its own.
  ASSERT_EQ(shell(kSim + " resume " + run.string() + " >/dev/null 2>&1 &").code, 0);
  pid_t holder = 0;
  for (int i = 0; i < 2000 && holder == 0; ++i) {
    const std::string lock = slurp(run / ckpt::kWriterLockFile);
    if (lock.rfind("pid ", 0) == 0 && event_counts(run)["cycle_completed"] >= 2) holder = std::stoi(lock.substr(4));
    else std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(holder, 0) << "the resume never held the lock with a cycle done";
  ASSERT_EQ(kill(holder, SIGKILL), 0);
  for (int i = 0; i < 1000 && kill(holder, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const bool finished_before_kill = event_counts(run).count("run_finished") > 0;
  const Result again = shell(kSim + " resume " + run.string());
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(digests(run), digests(whole));
  EXPECT_EQ(event_counts(run).at("run_finished"), 1);
  EXPECT_FALSE(fs::exists(run / ckpt::kWriterLockFile));
  if (finished_before_kill) GTEST_SKIP() << "the run finished before SIGKILL arrived: nothing was interrupted";
  fs::remove_all(d);
}

TEST(OneWriter, TheAnalyzerReadsARunWhileItIsWritten) {
  const fs::path d = scratch("analyze-live");
  const fs::path run = d / "run";
  ASSERT_EQ(shell("(" + kSim + " run " + config_file(d).string() + " --out " + run.string() +
                  "; touch " + (d / "done").string() + ") >/dev/null 2>&1 &")
                .code,
            0);
  int ok = 0, calls = 0;
  while (!fs::exists(d / "done") && calls < 500) {
    ++calls;
    const Result a = shell(kAnalyze + " " + run.string() + " --no-figures --out " + (d / "analysis").string());
    // Before the first cycle there is nothing to analyse (exit 2, saying so); after it every
    // call succeeds. Never a failure to read a checkpoint half written.
    if (a.code == 0) {
      ++ok;
    } else {
      EXPECT_EQ(a.code, 2) << a.output;
    }
    EXPECT_EQ(a.output.find("HDF5"), std::string::npos) << a.output;
  }
  EXPECT_GT(ok, 0) << "no analysis succeeded during the run (" << calls << " calls)";
  for (int i = 0; i < 1000 && !fs::exists(d / "done"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  fs::remove_all(d);
}

TEST(Interrupt, SigintEndsTheRunAtASampleReleasesTheLockAndResumeEndsBitIdentical) {
  const fs::path d = scratch("sigint");
  const fs::path whole = d / "whole";
  ASSERT_EQ(shell(kSim + " run " + config_file(d).string() + " --out " + whole.string()).code, 0);
  const fs::path run = d / "run";
  ASSERT_EQ(shell("(" + kSim + " run " + config_file(d).string() + " --out " + run.string() + "; echo $? > " +
                  (d / "rc").string() + ") >/dev/null 2>&1 &")
                .code,
            0);
  pid_t holder = 0;
  for (int i = 0; i < 4000 && holder == 0; ++i) {
    const std::string lock = slurp(run / ckpt::kWriterLockFile);
    if (lock.rfind("pid ", 0) == 0 && fs::exists(run / ckpt::kJournalFile) &&
        event_counts(run)["cycle_completed"] >= 1)
      holder = std::stoi(lock.substr(4));
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(holder, 0) << "the run never reached its first cycle";
  ASSERT_EQ(kill(holder, SIGINT), 0);
  for (int i = 0; i < 2000 && slurp(d / "rc").empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::string rc = slurp(d / "rc");
  ASSERT_FALSE(rc.empty()) << "the run did not end after SIGINT";
  const auto n = event_counts(run);
  if (n.count("run_finished")) GTEST_SKIP() << "the run finished before SIGINT arrived";
  EXPECT_EQ(std::stoi(rc), 130);
  EXPECT_EQ(n.at("run_stopped"), 1);
  EXPECT_FALSE(fs::exists(run / ckpt::kWriterLockFile));
  const Result again = shell(kSim + " resume " + run.string());
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(digests(run), digests(whole));
  fs::remove_all(d);
}
