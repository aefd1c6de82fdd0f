// Frames inside a cycle (output.frames_per_branch; checkpoints/frames.hpp, docs/CHECKPOINT.md
// "Frames inside a cycle"): 2N frames per cycle on the strain grid, units on every dataset, the
// periodic seam split, no effect on the physics, and the same files after a resume.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/frames.hpp"
#include "checkpoints/run_directory.hpp"
#include "tests/run_fixtures.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;
namespace ckpt = gs::ckpt;
using gs::test::fresh_dir;
using gs::test::quiet;
using gs::test::small_run_config;

namespace {

const std::string kSim = std::string(GS_BINARY_DIR) + "/app/granular-sim";

// ---- reading a frames file with the HDF5 C API (what any reader sees) ----------------------

struct File {
  hid_t id;
  explicit File(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~File() {
    if (id >= 0) H5Fclose(id);
  }
};

std::int64_t int_attribute(const File& f, const char* object, const char* name) {
  std::int64_t v = -1;
  const hid_t a = H5Aopen_by_name(f.id, object, name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << object << "@" << name;
  if (a < 0) return v;
  H5Aread(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  return v;
}

template <class T>
std::vector<T> column(const File& f, const std::string& path) {
  const hid_t d = H5Dopen2(f.id, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0) return {};
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0)
    H5Dread(d, std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
            v.data());
  H5Sclose(space);
  H5Dclose(d);
  return v;
}

// Every dataset of the file without a `units` attribute, and the number of datasets.
std::pair<std::vector<std::string>, int> datasets_without_units(const File& f) {
  std::pair<std::vector<std::string>, int> out{{}, 0};
  H5Ovisit(
      f.id, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto& o = *static_cast<std::pair<std::vector<std::string>, int>*>(data);
        if (info->type != H5O_TYPE_DATASET) return 0;
        ++o.second;
        if (H5Aexists_by_name(root, name, "units", H5P_DEFAULT) <= 0) o.first.push_back(name);
        return 0;
      },
      &out);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Every file under RUN/frames, by its relative name, with its bytes.
std::map<std::string, std::string> frame_files(const fs::path& run) {
  std::map<std::string, std::string> out;
  const fs::path dir = run / ckpt::kFramesDir;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).generic_string()] = slurp(e.path());
  return out;
}

// The digest of what the engine computed (tests/test_golden.cpp): every group and the clock,
// without the configuration text, which differs by the frames key.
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

gs::Config frames_config(std::int64_t per_branch) {
  gs::Config c = small_run_config();
  c.loading.max_cycles = 2;
  c.loading.min_cycles = 2;
  c.output.frames_per_branch = per_branch;
  return c;
}

}  // namespace

TEST(Frames, EachCycleHoldsTwoNFramesOnTheStrainGridWithUnits) {
  const fs::path run = fresh_dir("frames-count");
  const gs::Config c = frames_config(5);  // S = 20: frames at every 4th sample
  ASSERT_EQ(gs::run_new(c, run, quiet()), 0);
  for (std::int64_t cycle = 1; cycle <= 2; ++cycle) {
    const fs::path h5 = ckpt::frames_path(run, cycle);
    ASSERT_TRUE(fs::exists(h5)) << h5;
    EXPECT_TRUE(fs::exists(fs::path(h5).replace_extension(".xmf")));
    EXPECT_TRUE(fs::exists(fs::path(h5).replace_extension(".pvd")));
    EXPECT_FALSE(fs::exists(h5.string() + ".tmp"));
    const File f(h5);
    ASSERT_GE(f.id, 0);
    EXPECT_EQ(int_attribute(f, "/", "frames"), 10);
    EXPECT_EQ(int_attribute(f, "/", "cycle"), cycle);
    EXPECT_EQ(int_attribute(f, "/", "frames_per_branch"), 5);
    const auto time = column<double>(f, "/index/time");
    const auto eps = column<double>(f, "/index/eps_yy");
    const auto phase = column<std::int64_t>(f, "/index/phase");
    ASSERT_EQ(time.size(), 10u);
    for (std::size_t k = 1; k < time.size(); ++k) EXPECT_GT(time[k], time[k - 1]) << "frame " << k;
    // Loading's frames at k emax / N, the peak its last; unloading's down to zero.
    const double emax = c.loading.max_strain;
    for (std::size_t k = 0; k < 10; ++k) {
      const double want = k < 5 ? emax * static_cast<double>(k + 1) / 5.0 : emax * static_cast<double>(9 - k) / 5.0;
      EXPECT_NEAR(eps[k], want, 1e-12) << "frame " << k;
      EXPECT_EQ(phase[k], k < 5 ? 1 : 2) << "frame " << k;
    }
    EXPECT_NEAR(eps.front(), emax / 5.0, 1e-12);
    EXPECT_NEAR(eps.back(), 0.0, 1e-12);
    // Each frame's grains match the run's, and its segments draw each contact once or twice.
    const auto radius = column<double>(f, "/frames/0000/grains/radius");
    EXPECT_EQ(radius.size(), static_cast<std::size_t>(c.packing.grains));
    EXPECT_EQ(column<double>(f, "/frames/0000/grains/velocity").size(), 3 * radius.size());
    const auto contacts = column<std::int64_t>(f, "/index/contacts");
    const auto segments = column<std::int64_t>(f, "/index/segments");
    for (std::size_t k = 0; k < 10; ++k) {
      EXPECT_GT(contacts[k], 0);
      EXPECT_GE(segments[k], contacts[k]);
      EXPECT_LE(segments[k], 2 * contacts[k]);
    }
    const auto [missing, datasets] = datasets_without_units(f);
    EXPECT_GT(datasets, 10 * 15);
    EXPECT_TRUE(missing.empty()) << missing.size() << " datasets without units, e.g. " << missing.front();
    // The VTK series: three .vtu files per frame.
    int vtu = 0;
    for (const auto& e : fs::directory_iterator(run / ckpt::kFramesDir / h5.stem()))
      vtu += e.path().extension() == ".vtu";
    EXPECT_EQ(vtu, 30);
  }
  EXPECT_FALSE(fs::exists(ckpt::frames_path(run, 0))) << "compaction has no frames";
  fs::remove_all(run);
}

TEST(Frames, NDividingNoSampleCountStillGivesNPerBranchEndingAtTheBranchEnd) {
  const fs::path run = fresh_dir("frames-uneven");
  gs::Config c = frames_config(3);  // S = 20: samples 7, 14, 20
  c.loading.max_cycles = 1;
  c.loading.min_cycles = 1;
  ASSERT_EQ(gs::run_new(c, run, quiet()), 0);
  const File f(ckpt::frames_path(run, 1));
  const auto eps = column<double>(f, "/index/eps_yy");
  ASSERT_EQ(eps.size(), 6u);
  const double emax = c.loading.max_strain;
  const double want[] = {7, 14, 20, 13, 6, 0};  // strain of interval ends ceil(k 20 / 3), then down
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(eps[k], emax * want[k] / 20.0, 1e-12) << "frame " << k;
  fs::remove_all(run);
}

TEST(Frames, FramesChangeNoBitOfTheRun) {
  const fs::path off = fresh_dir("frames-off"), on = fresh_dir("frames-on");
  ASSERT_EQ(gs::run_new(frames_config(0), off, quiet()), 0);
  ASSERT_EQ(gs::run_new(frames_config(10), on, quiet()), 0);
  EXPECT_FALSE(fs::exists(off / ckpt::kFramesDir)) << "frames_per_branch = 0 writes no frames";
  const auto a = physics_digests(off), b = physics_digests(on);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a, b);
  fs::remove_all(off);
  fs::remove_all(on);
}

TEST(Frames, AnyThreadCountWritesTheSameFrames) {
  const fs::path one = fresh_dir("frames-t1"), two = fresh_dir("frames-t2");
  ASSERT_EQ(gs::run_new(frames_config(4), one, quiet(1)), 0);
  ASSERT_EQ(gs::run_new(frames_config(4), two, quiet(2)), 0);
  const auto a = frame_files(one), b = frame_files(two);
  EXPECT_EQ(a.size(), 2u * (3 + 8 * 3));
  EXPECT_TRUE(a == b) << "the frames files differ between 1 and 2 threads";
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(Frames, AResumedRunWritesTheSameFramesAndCheckpoints) {
  const fs::path whole = fresh_dir("frames-whole"), stopped = fresh_dir("frames-stopped"),
                 cut = fresh_dir("frames-cut");
  gs::Config c = frames_config(4);
  c.loading.max_cycles = 3;
  c.loading.min_cycles = 3;
  ASSERT_EQ(gs::run_new(c, whole, quiet()), 0);
  // Stopped at a cycle boundary (--max-cycles), then resumed.
  ASSERT_EQ(gs::run_new(c, stopped, quiet(1, 1)), 0);
  ASSERT_EQ(gs::resume_run(stopped, quiet()), 0);
  // Stopped in the middle of cycle 2's unloading, its first frames written: resume reruns
  // cycle 2 from checkpoint 1 and rewrites them.
  std::atomic<bool> stop{false};
  gs::RunOptions o = quiet();
  o.stop_requested = &stop;
  o.on_progress = [&](const gs::RunProgress& p) {
    if (p.cycle == 2 && p.fraction > 0.7) stop = true;
  };
  ASSERT_EQ(gs::run_new(c, cut, o), gs::kRunInterrupted);
  EXPECT_TRUE(fs::exists(ckpt::frames_path(cut, 1)));
  // The interrupted cycle's frames are not left looking complete: no .h5, .xmf or .pvd.
  for (const char* ext : {".h5", ".xmf", ".pvd"})
    EXPECT_FALSE(fs::exists(fs::path(ckpt::frames_path(cut, 2)).replace_extension(ext))) << ext;
  EXPECT_FALSE(fs::exists(ckpt::frames_path(cut, 2).string() + ".tmp"));
  ASSERT_EQ(gs::resume_run(cut, quiet()), 0);

  const auto want = frame_files(whole);
  EXPECT_EQ(want.size(), 3u * (3 + 8 * 3));
  for (const fs::path& run : {stopped, cut}) {
    EXPECT_EQ(gs::test::checkpoint_digests(run), gs::test::checkpoint_digests(whole)) << run;
    const auto got = frame_files(run);
    EXPECT_EQ(got.size(), want.size()) << run;
    for (const auto& [name, bytes] : want) {
      const auto it = got.find(name);
      ASSERT_NE(it, got.end()) << run << ": " << name << " missing";
      EXPECT_TRUE(it->second == bytes) << run << ": " << name << " differs";
    }
  }
  fs::remove_all(whole);
  fs::remove_all(stopped);
  fs::remove_all(cut);
}

TEST(Frames, FramesThatCannotBeWrittenEndTheRunWithExitOneAndItResumes) {
  const fs::path run = fresh_dir("frames-blocked"), whole = fresh_dir("frames-unblocked");
  gs::Config c = frames_config(4);
  ASSERT_EQ(gs::run_new(c, whole, quiet()), 0);
  ASSERT_EQ(gs::run_new(c, run, quiet(1, 1)), 0);
  // RUN/frames a file: cycle 2's frames have nowhere to go.
  fs::remove_all(run / ckpt::kFramesDir);
  std::ofstream(run / ckpt::kFramesDir) << "in the way\n";
  EXPECT_EQ(gs::resume_run(run, quiet()), 1);
  EXPECT_EQ(gs::test::checkpoint_digests(run).size(), 2u) << "cycle 2's checkpoint waits for its frames";
  const std::string journal = slurp(run / ckpt::kJournalFile);
  EXPECT_NE(journal.find("\"event\":\"run_failed\""), std::string::npos) << journal;
  EXPECT_NE(journal.find("frames"), std::string::npos) << journal;
  // Out of the way, the run resumes from checkpoint 1 and ends as if nothing had happened.
  fs::remove(run / ckpt::kFramesDir);
  ASSERT_EQ(gs::resume_run(run, quiet()), 0);
  EXPECT_EQ(gs::test::checkpoint_digests(run), gs::test::checkpoint_digests(whole));
  const auto a = frame_files(whole), b = frame_files(run);
  EXPECT_EQ(b.count("cycle-0001.h5"), 0u) << "cycle 1's frames went with the directory";
  for (const auto& [name, bytes] : b) {
    const auto it = a.find(name);
    ASSERT_NE(it, a.end()) << name;
    EXPECT_TRUE(it->second == bytes) << name << " differs";
  }
  EXPECT_EQ(b.size(), 3u + 8 * 3) << "cycle 2's frames";
  fs::remove_all(run);
  fs::remove_all(whole);
}

TEST(Frames, AContactAcrossThePeriodicSeamIsDrawnAsTwoSegmentsInsideTheBox) {
  ckpt::Frame f;
  f.walls.width = 1.0;
  f.grains.x = {0.05, 0.95, 0.4, 0.6};
  f.grains.y = {0.5, 0.7, 0.2, 0.2};
  f.contacts.i = {0, 2};
  f.contacts.j = {1, 3};
  f.contacts.normal_force = {1.0, 2.0};
  f.contacts.tangential_force = {0.0, 0.0};
  f.contacts.overlap = {0.01, 0.01};
  const ckpt::Segments s = ckpt::contact_segments(f);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.contact, (std::vector<std::int64_t>{0, 0, 1}));
  const auto& p = s.points;  // x y z of both ends per segment
  // Grain 1 (x = 0.95) to the seam at x = 1, grain 0 (x = 0.05) from x = 0, meeting at the
  // height where the branch crosses: halfway, y = 0.6.
  EXPECT_DOUBLE_EQ(p[0], 0.95);
  EXPECT_DOUBLE_EQ(p[1], 0.7);
  EXPECT_DOUBLE_EQ(p[3], 1.0);
  EXPECT_NEAR(p[4], 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(p[6], 0.0);
  EXPECT_NEAR(p[7], 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(p[9], 0.05);
  EXPECT_DOUBLE_EQ(p[10], 0.5);
  // A contact inside the box: one segment from j to i.
  EXPECT_DOUBLE_EQ(p[12], 0.6);
  EXPECT_DOUBLE_EQ(p[15], 0.4);
  for (std::size_t k = 0; k < p.size(); k += 3) {
    EXPECT_GE(p[k], 0.0);
    EXPECT_LE(p[k], 1.0);
  }
}

TEST(Frames, ABadFramesValueIsRefusedWithExitTwo) {
  const fs::path dir = fresh_dir("frames-bad");
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string negative = write("negative.toml", "[output]\nframes_per_branch = -1\n");
  gs::test::Result r = gs::test::shell(kSim + " check " + negative);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("output.frames_per_branch"), std::string::npos) << r.output;
  const std::string more = write("more.toml", "[loading]\nsamples_per_branch = 10\n[output]\nframes_per_branch = 11\n");
  r = gs::test::shell(kSim + " check " + more);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exceeds loading.samples_per_branch = 10"), std::string::npos) << r.output;
  const std::string text = write("text.toml", "[output]\nframes_per_branch = \"many\"\n");
  r = gs::test::shell(kSim + " run " + text + " --out " + (dir / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run")) << "a refused configuration writes nothing";
  fs::remove_all(dir);
}

TEST(Frames, DocsCheckpointMdShowsTheFramesSchema) {
  const std::string doc = slurp(fs::path(GS_SOURCE_DIR) / "docs" / "CHECKPOINT.md");
  EXPECT_NE(doc.find(ckpt::frames_schema_markdown()), std::string::npos)
      << "docs/CHECKPOINT.md lacks the frames table of checkpoints/frames.cpp:\n" << ckpt::frames_schema_markdown();
}
