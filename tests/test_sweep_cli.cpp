// granular-sweep as a user meets it: --help, bad sweep files (exit 2, nothing written), a
// sweep killed mid-way and rerun (nothing computed twice, the same digests as a sweep that
// never stopped), the Slurm-array mode, the MPI mode on 2 ranks when the build has MPI, the
// rows granular-analyze --sweep appends from the manifest (a seed above 2^53 exactly; a manifest
// that is not JSON refused), and the committed results tables recognised as their designs'.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "analyzer/results_table.hpp"
#include "checkpoints/run_directory.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;

namespace {

using gs::test::Result;
using gs::test::shell;
using gs::test::slurp;

std::string sweep_bin() { return std::string(GS_BINARY_DIR) + "/sweep/granular-sweep"; }
Result sweep(const std::string& args, const std::string& env = "") { return shell(env + " " + sweep_bin() + " " + args); }

fs::path scratch(const std::string& name) { return gs::test::scratch("sweep-cli", name); }

// point -> config_digest of a results table
std::map<std::string, std::string> config_digests(const fs::path& table) {
  const gs::analysis::ResultsTable t = gs::analysis::read_table(table);
  std::map<std::string, std::string> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) out[t.rows[r][0]] = t.cell(r, "config_digest");
  return out;
}

// Two points of 60 grains, 3 cycles each: about a second per point.
fs::path tiny_design(const fs::path& dir) {
  const fs::path f = dir / "tiny.toml";
  std::ofstream(f) << "[sweep]\nname = \"tiny\"\n[sweep.parameters]\n\"packing.polydispersity\" = [0.3, 0.5]\n"
                      "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
                      "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                      "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 20\nmax_cycles = 3\nmin_cycles = 3\n";
  return f;
}

// Four points of 60 grains cycled at I = 1e-3 (a few tenths of a second each): long enough
// for two sweeps started together to meet on a point.
fs::path four_point_design(const fs::path& dir, double inertial_number = 1e-3) {
  const fs::path f = dir / "four.toml";
  std::ofstream(f) << "[sweep]\nname = \"four\"\n[sweep.parameters]\n\"packing.polydispersity\" = [0.1, 0.3, 0.5, 0.7]\n"
                      "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
                      "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                      "[loading]\ninertial_number = "
                   << inertial_number << "\nsamples_per_branch = 20\nmax_cycles = 3\nmin_cycles = 3\n";
  return f;
}

// Lines of DIR/results.csv that are rows (the header and blank lines left out).
std::size_t table_rows(const fs::path& dir) {
  std::istringstream in(slurp(dir / "results.csv"));
  std::string line;
  std::size_t n = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (header) header = false;
    else ++n;
  }
  return n;
}

// run name -> cycle -> state digest
std::map<std::string, std::map<std::int64_t, std::string>> digests(const fs::path& sweep_dir) {
  std::map<std::string, std::map<std::int64_t, std::string>> out;
  for (const auto& run : fs::directory_iterator(sweep_dir / "runs"))
    for (const auto& e : fs::directory_iterator(run.path() / "checkpoints")) {
      if (e.path().extension() != ".h5") continue;
      const auto c = gs::ckpt::read(e.path());
      out[run.path().filename().string()][std::get<std::int64_t>(c.root.at("cycle"))] =
          std::get<std::string>(c.root.at("state_digest"));
    }
  return out;
}

std::map<std::string, int> event_counts(const fs::path& run) {
  std::map<std::string, int> n;
  for (const auto& e : gs::ckpt::read_journal(run / "journal.jsonl").events) ++n[e.type];
  return n;
}

}  // namespace

TEST(SweepCli, HelpAndList) {
  const Result h = sweep("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.output.find("--task-index"), std::string::npos) << h.output;
  const fs::path d = scratch("list");
  const Result l = sweep(tiny_design(d).string() + " --list");
  EXPECT_EQ(l.code, 0);
  EXPECT_EQ(l.output, "2\n");
  fs::remove_all(d);
}

TEST(SweepCli, BadSweepFileExitsTwoNamingFileAndKeyAndWritesNothing) {
  const fs::path d = scratch("bad");
  std::ofstream(d / "bad.toml") << "[sweep]\npackings = 2\n[sweep.parameters]\n\"contact.friction\" = [0.3, -1.0]\n";
  const Result r = sweep((d / "bad.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("contact.friction"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST(SweepCli, KilledSweepResumesWithoutRecomputingAndEndsBitIdentical) {
  const fs::path d = scratch("resume");
  const fs::path design = tiny_design(d);
  const Result whole = sweep(design.string() + " --out " + (d / "whole").string());
  ASSERT_EQ(whole.code, 0) << whole.output;
  // Point 0 writes checkpoints 0..3; the 6th checkpoint of the process is point 1's cycle 1:
  // killed after it is on disk and before its journal event.
  const Result killed = sweep(design.string() + " --out " + (d / "cut").string(), "GS_FAULT=checkpoint.renamed:6");
  ASSERT_TRUE(killed.killed) << killed.code << killed.output;
  const Result again = sweep(design.string() + " --out " + (d / "cut").string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("already finished, skipped"), std::string::npos) << again.output;
  EXPECT_EQ(digests(d / "whole"), digests(d / "cut"));
  // Point 0 was finished before the kill: its journal has no resume. Point 1 resumed once, and
  // every cycle is in its journal once (the lost event adopted, nothing computed twice).
  const auto first = event_counts(d / "cut" / "runs" / "delta0.3_seed1");
  EXPECT_EQ(first.count("run_resumed"), 0u);
  EXPECT_EQ(first.at("cycle_completed"), 3);
  const auto second = event_counts(d / "cut" / "runs" / "delta0.5_seed1");
  EXPECT_EQ(second.at("run_resumed"), 1);
  EXPECT_EQ(second.at("cycle_completed") + second.at("checkpoint_adopted"), 3);
  EXPECT_EQ(second.at("run_finished"), 1);
  // A third run changes nothing.
  const Result third = sweep(design.string() + " --out " + (d / "cut").string());
  EXPECT_EQ(third.code, 0);
  EXPECT_EQ(event_counts(d / "cut" / "runs" / "delta0.5_seed1"), second);
  fs::remove_all(d);
}

TEST(SweepCli, SlurmArrayTaskRunsOnePoint) {
  const fs::path d = scratch("slurm");
  const fs::path design = tiny_design(d);
  const Result a = sweep(design.string() + " --out " + (d / "s").string(), "SLURM_ARRAY_TASK_ID=1");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_TRUE(fs::exists(d / "s" / "runs" / "delta0.5_seed1" / "journal.jsonl"));
  EXPECT_FALSE(fs::exists(d / "s" / "runs" / "delta0.3_seed1"));
  const Result b = sweep(design.string() + " --out " + (d / "s").string() + " --task-index 0");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_TRUE(fs::exists(d / "s" / "runs" / "delta0.3_seed1" / "journal.jsonl"));
  EXPECT_TRUE(fs::exists(d / "s" / "sweep.json"));
  const Result c = sweep(design.string() + " --out " + (d / "s").string() + " --task-index 2");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.output.find("has 2 points"), std::string::npos) << c.output;
  // The same array task again (a requeue after it ended) is a no-op.
  const std::string journal = slurp(d / "s" / "runs" / "delta0.5_seed1" / "journal.jsonl");
  const Result again = sweep(design.string() + " --out " + (d / "s").string(), "SLURM_ARRAY_TASK_ID=1");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("nothing left to do"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(d / "s" / "runs" / "delta0.5_seed1" / "journal.jsonl"), journal);
  const Result st = sweep(design.string() + " --out " + (d / "s").string() + " --status");
  EXPECT_EQ(st.code, 0);
  EXPECT_NE(st.output.find("finished"), std::string::npos) << st.output;
  fs::remove_all(d);
}

#ifdef GS_MPIEXEC
TEST(SweepCli, MpiTwoRanksRunsEveryPointLikeThePlainMode) {
  const fs::path d = scratch("mpi");
  const fs::path design = tiny_design(d);
  const Result plain = sweep(design.string() + " --out " + (d / "plain").string());
  ASSERT_EQ(plain.code, 0) << plain.output;
  // Root (CI, containers) needs Open MPI's explicit consent.
  const Result mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                           std::string(GS_MPIEXEC) + " -n 2 --oversubscribe " + sweep_bin() + " " + design.string() +
                           " --out " + (d / "mpi").string());
  ASSERT_EQ(mpi.code, 0) << mpi.output;
  EXPECT_NE(mpi.output.find("MPI: 1 workers"), std::string::npos) << mpi.output;
  EXPECT_NE(mpi.output.find("(rank 1)"), std::string::npos) << mpi.output;
  EXPECT_EQ(digests(d / "plain"), digests(d / "mpi"));
  fs::remove_all(d);
}
#endif

TEST(SweepCli, AnalyzeSweepAppendsMissingRowsAndAggregatesTheTable) {
  const fs::path d = scratch("analyze");
  const fs::path design = tiny_design(d);
  ASSERT_EQ(sweep(design.string() + " --out " + (d / "s").string()).code, 0);
  const std::string analyze = std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze --sweep " + (d / "s").string() +
                              " --no-figures";
  // The sweep wrote both rows as its runs finished: nothing to append.
  const Result first = shell(analyze);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_NE(first.output.find("2 runs in " + (d / "s" / "results.csv").string() + " (0 rows appended now)"),
            std::string::npos) << first.output;
  EXPECT_TRUE(fs::exists(d / "s" / "analysis" / "ensemble" / "points.csv"));
  // Without the table the finished runs are analysed and appended, once, with the digests the
  // sweep gives them (the manifest's).
  const auto by_sweep = config_digests(d / "s" / "results.csv");
  ASSERT_EQ(by_sweep.size(), 2u);
  fs::remove(d / "s" / "results.csv");
  const Result second = shell(analyze);
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_NE(second.output.find("(2 rows appended now)"), std::string::npos) << second.output;
  const Result third = shell(analyze);
  ASSERT_EQ(third.code, 0) << third.output;
  EXPECT_NE(third.output.find("(0 rows appended now)"), std::string::npos) << third.output;
  EXPECT_EQ(config_digests(d / "s" / "results.csv"), by_sweep);
  // A manifest without the points' digests (as granular-sweeps of digests over run.toml texts
  // wrote it): the rows get the text form of their run.toml, which the sweep takes for its points.
  std::string manifest = slurp(d / "s" / "sweep.json");
  for (const auto& [point, digest] : by_sweep) {
    const std::string field = "\"config_digest\": \"" + digest + "\",";
    ASSERT_NE(manifest.find(field), std::string::npos) << manifest;
    manifest.erase(manifest.find(field), field.size());
  }
  std::ofstream(d / "s" / "sweep.json") << manifest;
  fs::remove(d / "s" / "results.csv");
  const Result fourth = shell(analyze);
  ASSERT_EQ(fourth.code, 0) << fourth.output;
  EXPECT_NE(fourth.output.find("(2 rows appended now)"), std::string::npos) << fourth.output;
  for (const auto& [point, digest] : config_digests(d / "s" / "results.csv"))
    EXPECT_EQ(digest, gs::analysis::text_digest(slurp(d / "s" / "runs" / point / "run.toml"))) << point;
  const Result rerun = sweep(design.string() + " --out " + (d / "s").string());
  EXPECT_EQ(rerun.code, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("nothing left to do"), std::string::npos) << rerun.output;
  // Not a sweep directory: exit 2 naming it.
  const Result bad = shell(std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze --sweep " + (d / "none").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find((d / "none").string()), std::string::npos) << bad.output;
  fs::remove_all(d);
}

TEST(SweepCli, AnalyzeSweepAppendsASeedAbove2To53Exactly) {
  // 2^53 + 1: a double would read it as 2^53.
  const fs::path d = scratch("big-seed");
  const fs::path design = d / "big-seed.toml";
  std::ofstream(design) << "[sweep]\nname = \"big-seed\"\nseeds = [9007199254740993]\n"
                           "[sweep.parameters]\n\"packing.polydispersity\" = [0.3]\n"
                           "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
                           "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                           "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 20\nmax_cycles = 3\nmin_cycles = 3\n";
  const Result run = sweep(design.string() + " --out " + (d / "s").string());
  ASSERT_EQ(run.code, 0) << run.output;
  ASSERT_NE(slurp(d / "s" / "sweep.json").find("\"seed\": 9007199254740993,"), std::string::npos);
  // The row granular-analyze appends takes its seed from the manifest.
  fs::remove(d / "s" / "results.csv");
  const Result analyze = shell(std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze --sweep " + (d / "s").string() +
                               " --no-figures");
  ASSERT_EQ(analyze.code, 0) << analyze.output;
  EXPECT_NE(analyze.output.find("(1 rows appended now)"), std::string::npos) << analyze.output;
  const gs::analysis::ResultsTable t = gs::analysis::read_table(d / "s" / "results.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.cell(0, "point"), "delta0.3_seed9007199254740993");
  EXPECT_EQ(t.cell(0, "seed"), "9007199254740993");
  fs::remove_all(d);
}

TEST(SweepCli, AnalyzeSweepRefusesAManifestThatIsNotJsonNamingIt) {
  const fs::path d = scratch("bad-manifest");
  const fs::path s = d / "s";
  fs::create_directories(s / "runs");
  const std::string analyze = std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze --sweep " + s.string() + " --no-figures";
  for (const char* text : {"{\"axes\": [], \"points\": [{\"index\": NaN}]}\n",
                           "{\"axes\": [], \"points\": [{\"name\": \"a\\xb\"}]}\n"}) {
    std::ofstream(s / "sweep.json", std::ios::trunc) << text;
    const Result r = shell(analyze);
    EXPECT_EQ(r.code, 2) << text << r.output;
    EXPECT_NE(r.output.find("bad input: " + (s / "sweep.json").string() + ":1: JSON: "), std::string::npos)
        << text << r.output;
  }
  fs::remove_all(d);
}

TEST(SweepCli, TwoSweepsOnOneDirectoryNeverRunAPointTwice) {
  const fs::path d = scratch("two-sweeps");
  const fs::path design = four_point_design(d);
  ASSERT_EQ(sweep(design.string() + " --out " + (d / "alone").string()).code, 0);
  const std::string cmd = sweep_bin() + " " + design.string() + " --out " + (d / "s").string();
  const Result both = shell("(" + cmd + " >" + (d / "a.log").string() + " 2>&1; echo A=$?) & (" + cmd + " >" +
                            (d / "b.log").string() + " 2>&1; echo B=$?) & wait");
  const std::string logs = both.output + slurp(d / "a.log") + slurp(d / "b.log");
  // Each sweep finished what it could; a point the other was computing is skipped, named, and
  // makes that sweep exit 2.
  for (const char* who : {"A", "B"}) {
    const bool ok = both.output.find(std::string(who) + "=0") != std::string::npos;
    const bool refused = both.output.find(std::string(who) + "=2") != std::string::npos;
    EXPECT_TRUE(ok || refused) << logs;
    if (refused) {
      EXPECT_NE(logs.find("being written by another process, skipped"), std::string::npos) << logs;
    }
  }
  // Every point ran once, start to end: no resume, no event twice, one row each.
  for (const auto& run : fs::directory_iterator(d / "s" / "runs")) {
    const auto n = event_counts(run.path());
    EXPECT_EQ(n.at("run_started"), 1) << run.path();
    EXPECT_EQ(n.count("run_resumed"), 0u) << run.path();
    EXPECT_EQ(n.at("cycle_completed"), 3) << run.path();
    EXPECT_EQ(n.at("run_finished"), 1) << run.path();
    EXPECT_FALSE(fs::exists(run.path() / gs::ckpt::kWriterLockFile)) << run.path();
  }
  EXPECT_EQ(table_rows(d / "s"), 4u) << slurp(d / "s" / "results.csv");
  EXPECT_EQ(digests(d / "s"), digests(d / "alone"));
  const Result third = sweep(design.string() + " --out " + (d / "s").string());
  EXPECT_EQ(third.code, 0) << third.output;
  EXPECT_NE(third.output.find("nothing left to do"), std::string::npos) << third.output;
  fs::remove_all(d);
}

#ifdef GS_MPIEXEC
TEST(SweepCli, AnMpiWorkerKilledMidRunStopsTheSweepAndARerunFinishesItBitIdentical) {
  const fs::path d = scratch("mpi-kill");
  const fs::path design = four_point_design(d, 3e-4);
  ASSERT_EQ(sweep(design.string() + " --out " + (d / "alone").string()).code, 0);
  const std::string mpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                             std::string(GS_MPIEXEC) + " -n 3 --oversubscribe " + sweep_bin() + " " + design.string() +
                             " --out " + (d / "s").string();
  ASSERT_EQ(shell("(" + mpirun + " >" + (d / "mpi.log").string() + " 2>&1; echo $? >" + (d / "rc").string() +
                  ") >/dev/null 2>&1 &")
                .code,
            0);
  // The worker writing a point names itself in the point's writer lock: SIGKILL it once it has
  // completed a cycle of that point.
  pid_t victim = 0;
  for (int i = 0; i < 6000 && victim == 0 && !fs::exists(d / "rc"); ++i) {
    if (fs::is_directory(d / "s" / "runs"))
      for (const auto& run : fs::directory_iterator(d / "s" / "runs")) {
        const std::string lock = slurp(run.path() / gs::ckpt::kWriterLockFile);
        if (lock.rfind("pid ", 0) == 0 && fs::exists(run.path() / "journal.jsonl") &&
            event_counts(run.path())["cycle_completed"] >= 1) {
          victim = std::stoi(lock.substr(4));
          break;
        }
      }
    if (victim == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(victim, 0) << "no worker was seen mid-run\n" << slurp(d / "mpi.log");
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  for (int i = 0; i < 12000 && !fs::exists(d / "rc"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(d / "rc")) << "mpirun did not end after a worker was killed\n" << slurp(d / "mpi.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the rc file's content
  EXPECT_NE(std::stoi(slurp(d / "rc")), 0) << slurp(d / "mpi.log");
  // Nothing was written twice, and the rerun finishes the design as if nothing had happened.
  for (const auto& run : fs::directory_iterator(d / "s" / "runs")) {
    if (!fs::exists(run.path() / "journal.jsonl")) continue;
    const auto n = event_counts(run.path());
    EXPECT_EQ(n.at("run_started"), 1) << run.path();
    EXPECT_LE(n.count("run_finished") ? n.at("run_finished") : 0, 1) << run.path();
  }
  const Result rerun = sweep(design.string() + " --out " + (d / "s").string());
  ASSERT_EQ(rerun.code, 0) << rerun.output;
  EXPECT_EQ(digests(d / "s"), digests(d / "alone"));
  for (const auto& run : fs::directory_iterator(d / "s" / "runs")) EXPECT_EQ(event_counts(run.path()).at("run_finished"), 1);
  EXPECT_EQ(table_rows(d / "s"), 4u);
  fs::remove_all(d);
}
#endif

TEST(SweepCli, CommittedTablesAreTheirDesignsAndNothingIsLeftToDo) {
  // docs/data holds the tables of examples/paper-sweep.toml, examples/hertz-sweep.toml,
  // examples/scaled-sweep.toml, examples/timestep-laws.toml and examples/sensitivity/*.toml,
  // made by earlier binaries of other parameter tables: every point is in its table, but for
  // the runs that fail, which have no row. Those are named here: under linear_scaled, packings
  // at delta = 0.7 with a small grain pressed to an overlap of its radius at the first peak
  // (safety.max_overlap; docs/CONTACT_LAWS.md), two at mu = 0.3 and three at 0.5; the
  // sensitivity sweep repeats one of them.
  struct Committed {
    fs::path design, table;
    std::set<std::string> failing;
  };
  const fs::path src = GS_SOURCE_DIR;
  const fs::path d = scratch("committed");
  const fs::path data = src / "docs" / "data";
  std::vector<Committed> designs = {
      {src / "examples" / "paper-sweep.toml", data / "paper-sweep.csv", {}},
      {src / "examples" / "hertz-sweep.toml", data / "hertz-sweep.csv", {}},
      {src / "examples" / "scaled-sweep.toml", data / "scaled-sweep.csv",
       {"delta0.7_mu0.3_lawlinear-scaled_seed02", "delta0.7_mu0.3_lawlinear-scaled_seed07",
        "delta0.7_mu0.5_lawlinear-scaled_seed02", "delta0.7_mu0.5_lawlinear-scaled_seed05",
        "delta0.7_mu0.5_lawlinear-scaled_seed07"}},
      {src / "examples" / "sensitivity" / "scaled.toml", data / "sensitivity" / "scaled.csv",
       {"delta0.7_mu0.3_lawlinear-scaled_seed2"}},
      {src / "examples" / "timestep-laws.toml", data / "timestep-laws.csv", {}}};
  for (const char* s : {"hertz", "literal", "rate", "restitution", "size", "strain"})
    designs.push_back({src / "examples" / "sensitivity" / (std::string(s) + ".toml"),
                       data / "sensitivity" / (std::string(s) + ".csv"), {}});
  bool all_recorded = true;
  for (const auto& [design, table, failing] : designs) {
    const Result list = sweep(design.string() + " --list");
    ASSERT_EQ(list.code, 0) << list.output;
    const Result status = sweep(design.string() + " --out " + (d / "s").string() + " --results " + table.string() + " --status");
    EXPECT_EQ(status.code, 0) << design << ": " << status.output;
    std::size_t recorded = 0;
    std::set<std::string> absent;
    std::istringstream lines(status.output);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream words(line);
      std::string index, name, state;
      words >> index >> name >> state;
      if (line.find("finished (table)") != std::string::npos) ++recorded;
      else absent.insert(name);
    }
    EXPECT_EQ(absent, failing) << design << ": " << status.output;
    EXPECT_EQ(std::to_string(recorded + failing.size()) + "\n", list.output) << design << ": " << status.output;
    all_recorded = all_recorded && status.code == 0 && absent == failing;
  }
  EXPECT_FALSE(fs::exists(d / "s"));
  // The command of docs/REPRODUCTION.md: nothing to run, nothing written. Only when --status
  // found every point, since otherwise it would start the paper's design (hours).
  ASSERT_TRUE(all_recorded);
  const Result go_on = sweep(designs[0].design.string() + " --out " + (d / "s").string() + " --results " + designs[0].table.string());
  EXPECT_EQ(go_on.code, 0) << go_on.output;
  EXPECT_NE(go_on.output.find("all 270 points are in " + designs[0].table.string() + ": nothing left to do"), std::string::npos)
      << go_on.output;
  EXPECT_FALSE(fs::exists(d / "s"));
  fs::remove_all(d);
}
