// The command line as a user meets it: --help everywhere, bad input refused with exit code 2
// and a message naming the file and key, and nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

Result sim(const std::string& args) {
  const std::string cmd = std::string(GS_BINARY_DIR) + "/app/granular-sim " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gs-cli-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

}  // namespace

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"--help", "run --help", "resume --help", "check --help", "export --help"}) {
    const Result r = sim(cmd);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << cmd << ": " << r.output;
  }
}

TEST(Cli, DefaultsTableListsEveryParameterWithItsUnit) {
  const Result r = sim("check --defaults");
  EXPECT_EQ(r.code, 0);
  for (const char* key : {"packing.grains", "packing.polydispersity", "contact.normal_stiffness", "damping.restitution",
                          "loading.max_strain", "loading.inertial_number"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
}

TEST(Cli, UnknownKeyIsRefusedWithSuggestionExitTwoAndNothingWritten) {
  const fs::path d = scratch("unknown");
  const fs::path cfg = write(d, "bad.toml", "[packing]\ngrain = 100\n");
  const Result r = sim("run " + cfg.string() + " --out " + (d / "run").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("packing.grains"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "run"));
  fs::remove_all(d);
}

TEST(Cli, OutOfRangePolydispersityNamesKeyAndRange) {
  const fs::path d = scratch("range");
  const fs::path cfg = write(d, "bad.toml", "[packing]\npolydispersity = 1.0\n");
  const Result r = sim("run " + cfg.string() + " --out " + (d / "run").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("packing.polydispersity"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[0, 1)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "run"));
  fs::remove_all(d);
}

TEST(Cli, TooManyGrainsAreRefusedBeforeAnyWork) {
  const fs::path d = scratch("toomany");
  const fs::path cfg = write(d, "bad.toml", "[packing]\ngrains = 5000\n");
  const Result r = sim("check " + cfg.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("packing.grains"), std::string::npos) << r.output;
  fs::remove_all(d);
}

TEST(Cli, MissingConfigFileIsRefusedWithExitTwo) {
  const Result r = sim("run /nonexistent/config.toml --out /tmp/never-created");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/config.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/never-created"));
}

TEST(Cli, ExportOfAFileThatIsNoCheckpointIsRefusedAndWritesNothing) {
  const fs::path d = scratch("export");
  const fs::path bad = write(d, "bad.h5", "not a checkpoint\n");
  const Result r = sim("export --lammps " + bad.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST(Cli, ResumeOfADirectoryThatIsNoRunIsRefused) {
  const fs::path d = scratch("norun");
  const Result r = sim("resume " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("run.toml"), std::string::npos) << r.output;
  fs::remove_all(d);
}

TEST(Cli, CheckPrintsTheResolvedConfigurationThatParsesBack) {
  const fs::path d = scratch("check");
  const fs::path cfg = write(d, "ok.toml", "[packing]\ngrains = 200\nwidth = 25.0\nheight = 60.0\n");
  const Result r = sim("check " + cfg.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path resolved = write(d, "resolved.toml", r.output);
  const Result again = sim("check " + resolved.string());
  EXPECT_EQ(again.code, 0);
  EXPECT_EQ(again.output, r.output);
  fs::remove_all(d);
}

TEST(Cli, AFileSizeLimitEndsTheRunWithExitOneAndKeepsItResumable) {
  // ulimit -f 64 (64 KiB per file): the journal and run.toml fit, a checkpoint of 100 grains
  // does not. The write fails, the run ends with exit 1, and without the limit it resumes.
  const fs::path d = scratch("fsize");
  const fs::path cfg = write(d, "small.toml",
                             "[packing]\ngrains = 100\nwidth = 20.0\nheight = 40.0\n"
                             "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                             "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 20\nmax_cycles = 2\nmin_cycles = 2\n");
  const fs::path run = d / "run";
  const std::string bin = std::string(GS_BINARY_DIR) + "/app/granular-sim";
  const std::string limited = "sh -c 'ulimit -f 64; exec " + bin + " run " + cfg.string() + " --out " + run.string() + " --quiet' 2>&1";
  FILE* p = popen(limited.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find("cannot write checkpoint"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(run / "checkpoints" / "cycle-0000.h5"));
  const Result again = sim("resume " + run.string() + " --quiet");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "cycle-0002.h5"));
  fs::remove_all(d);
}

TEST(Cli, AFinishedRunEndsByNamingTheAnalyzerCommand) {
  // The next step printed as a command that works from here: the build tree's analyzer, and
  // the run directory as given. A run stopped early says how to continue it instead.
  const fs::path d = scratch("next");
  const fs::path cfg = write(d, "small.toml",
                             "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
                             "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                             "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 20\nmax_cycles = 2\nmin_cycles = 2\n");
  const Result stopped = sim("run " + cfg.string() + " --out " + (d / "run").string() + " --max-cycles 1");
  ASSERT_EQ(stopped.code, 0) << stopped.output;
  EXPECT_EQ(stopped.output.find("next: "), std::string::npos) << stopped.output;
  const Result done = sim("resume " + (d / "run").string());
  ASSERT_EQ(done.code, 0) << done.output;
  const auto at = done.output.find("next: ");
  ASSERT_NE(at, std::string::npos) << done.output;
  const std::string command = done.output.substr(at + 6, done.output.find(' ', at + 6) - at - 6);
  EXPECT_TRUE(fs::exists(command) || command == "granular-analyze") << command;
  EXPECT_NE(done.output.find("granular-analyze " + (d / "run").string()), std::string::npos) << done.output;
  fs::remove_all(d);
}

namespace {
std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(Cli, WithoutTheCheckpointsVtkSidecarExportWritesTheSameFilesLater) {
  // output.checkpoint_vtk = false leaves each checkpoint with its XDMF only; `export --vtk`
  // writes the sidecar from the checkpoint file, byte for byte what a run writes by default.
  const fs::path d = scratch("vtk");
  const std::string base =
      "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
      "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 10\nmax_cycles = 1\nmin_cycles = 1\n";
  const fs::path with = write(d, "with.toml", base);
  const fs::path without = write(d, "without.toml", base + "[output]\ncheckpoint_vtk = false\n");
  ASSERT_EQ(sim("run " + with.string() + " --out " + (d / "with").string() + " --quiet").code, 0);
  const Result r = sim("run " + without.string() + " --out " + (d / "without").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path ck = d / "without" / "checkpoints";
  EXPECT_TRUE(fs::exists(ck / "cycle-0001.h5"));
  EXPECT_TRUE(fs::exists(ck / "cycle-0001.xmf"));
  for (const auto& e : fs::directory_iterator(ck))
    EXPECT_TRUE(e.path().extension() != ".pvd" && e.path().extension() != ".vtu") << e.path();
  // Beside the checkpoint (no --out), and into a directory of its own.
  const Result beside = sim("export --vtk " + (ck / "cycle-0001.h5").string());
  ASSERT_EQ(beside.code, 0) << beside.output;
  EXPECT_NE(beside.output.find("cycle-0001.pvd"), std::string::npos) << beside.output;
  const Result into = sim("export --vtk " + (ck / "cycle-0000.h5").string() + " --out " + (d / "view").string());
  ASSERT_EQ(into.code, 0) << into.output;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(d / "with" / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".pvd" && e.path().extension() != ".vtu") continue;
    const fs::path mine = name.rfind("cycle-0001", 0) == 0 ? ck / name : d / "view" / name;
    ASSERT_TRUE(fs::exists(mine)) << mine;
    // The two runs are the same run (the key changes no bit of the state), so the same bytes.
    EXPECT_EQ(file_bytes(mine), file_bytes(e.path())) << name;
    ++compared;
  }
  EXPECT_GE(compared, 6u);  // .pvd and at least grains and contacts of both cycles
  fs::remove_all(d);
}

TEST(Cli, ABooleanKeyTakesOnlyTrueOrFalse) {
  const fs::path d = scratch("bool");
  for (const std::string bad : {"\"false\"", "0", "1.0"}) {
    const fs::path cfg = write(d, "bad.toml", "[output]\ncheckpoint_vtk = " + bad + "\n");
    const Result r = sim("run " + cfg.string() + " --out " + (d / "run").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("output.checkpoint_vtk"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "run")) << bad;
  }
  const Result no_input = sim("export --vtk " + write(d, "bad.h5", "not a checkpoint\n").string() + " --out " +
                              (d / "out").string());
  EXPECT_EQ(no_input.code, 2) << no_input.output;
  EXPECT_NE(no_input.output.find("bad.h5"), std::string::npos) << no_input.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}
