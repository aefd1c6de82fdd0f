// load_run: a run directory read through the checkpoint contract, and every way it refuses
// bad input with a message that names the file and the dataset.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <iterator>

#include "analyzer/run_data.hpp"
#include "tests/analysis_fixtures.hpp"

namespace gs::analysis {
namespace {

namespace fs = std::filesystem;
using test::checkpoint_path;
using test::contains;

class LoadRun : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = test::analysis_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    test::write_synthetic_run(run_, 3);
  }
  void TearDown() override { fs::remove_all(run_); }

  ckpt::CheckpointError refusal() {
    try {
      load_run(run_);
    } catch (const ckpt::CheckpointError& e) {
      return e;
    }
    ADD_FAILURE() << "load_run accepted a bad run";
    return ckpt::CheckpointError("", "", "");
  }

  fs::path run_;
};

TEST_F(LoadRun, ReadsEveryCycleWithItsSamplesPeakAndParameters) {
  const RunData r = load_run(run_);
  ASSERT_EQ(r.cycles.size(), 4u);
  EXPECT_EQ(r.run_id, "0123456789abcdef");
  EXPECT_EQ(r.cycles[0].cycle, 0);
  EXPECT_FALSE(r.cycles[0].peak.has_value());
  EXPECT_EQ(r.cycles[3].cycle, 3);
  EXPECT_EQ(r.cycles[3].file, checkpoint_path(run_, 3));
  EXPECT_EQ(r.cycles[3].samples.size(), 42u);
  ASSERT_TRUE(r.cycles[3].peak.has_value());
  EXPECT_EQ(r.cycles[3].peak->grains(), 3u);
  EXPECT_EQ(r.cycles[3].peak->contacts(), 2u);
  EXPECT_EQ(r.cycles[3].peak->wall_grain.size(), 1u);
  EXPECT_EQ(r.parameters.grains, 3);
  EXPECT_DOUBLE_EQ(r.parameters.friction, 0.3);
  EXPECT_DOUBLE_EQ(r.parameters.loop_tolerance, 1e-3);
  EXPECT_EQ(r.parameters.min_cycles, 2);
}

TEST_F(LoadRun, MissingDirectoryIsNotARun) {
  try {
    load_run(run_ / "nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), (run_ / "nope").string())) << e.what();
    EXPECT_TRUE(contains(e.what(), "does not exist")) << e.what();
  }
}

TEST_F(LoadRun, DirectoryWithoutCheckpointsIsNotARun) {
  fs::remove_all(run_ / "checkpoints");
  try {
    load_run(run_);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "not a run")) << e.what();
  }
}

// A flipped bit in a column's data: HDF5 reads it, the digest does not match.
TEST_F(LoadRun, FlippedByteIsRefusedNamingTheFile) {
  const fs::path file = checkpoint_path(run_, 2);
  haddr_t offset = HADDR_UNDEF;
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/samples/sigma_yy", H5P_DEFAULT);
    offset = H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(offset, HADDR_UNDEF);
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(offset + 8 * 10 + 3));
  char byte = 0;
  io.read(&byte, 1);
  byte ^= 0x10;
  io.seekp(static_cast<std::streamoff>(offset + 8 * 10 + 3));
  io.write(&byte, 1);
  io.close();

  // The seal at the start of the file catches the damage before HDF5 reads it.
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(e.object(), "seal");
  EXPECT_TRUE(contains(e.what(), "do not match the seal")) << e.what();
}

TEST_F(LoadRun, ForeignCheckpointIsRefusedNamingItsRunId) {
  ckpt::write_atomic(test::synthetic_checkpoint(2, "ffffffffffffffff"), checkpoint_path(run_, 2));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.file(), checkpoint_path(run_, 2).string());
  EXPECT_EQ(e.object(), "attribute /run_id");
  EXPECT_TRUE(contains(e.what(), "foreign checkpoint")) << e.what();
}

TEST_F(LoadRun, MissingSamplesAreRefusedNamingTheGroup) {
  ckpt::Checkpoint c = test::synthetic_checkpoint(1);
  c.groups.erase("samples");
  ckpt::write_atomic(c, checkpoint_path(run_, 1));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.file(), checkpoint_path(run_, 1).string());
  EXPECT_EQ(e.object(), "group /samples");
  EXPECT_TRUE(contains(e.what(), checkpoint_path(run_, 1).string())) << e.what();
}

TEST_F(LoadRun, MissingColumnIsRefusedNamingTheDataset) {
  ckpt::Checkpoint c = test::synthetic_checkpoint(3);
  c.groups["peak/contacts"].columns.erase("overlap");
  ckpt::write_atomic(c, checkpoint_path(run_, 3));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.object(), "dataset /peak/contacts/overlap");
}

TEST_F(LoadRun, ColumnsOfUnequalLengthAreRefused) {
  ckpt::Checkpoint c = test::synthetic_checkpoint(3);
  std::get<std::vector<double>>(c.groups["samples"].columns["porosity"]).pop_back();
  ckpt::write_atomic(c, checkpoint_path(run_, 3));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.object(), "dataset /samples/porosity");
  EXPECT_TRUE(contains(e.what(), "differs from the table's")) << e.what();
}

TEST_F(LoadRun, ContactIndexOutsideTheGrainsIsRefused) {
  ckpt::Checkpoint c = test::synthetic_checkpoint(3);
  std::get<std::vector<std::int64_t>>(c.groups["peak/contacts"].columns["j"])[1] = 7;
  ckpt::write_atomic(c, checkpoint_path(run_, 3));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.object(), "dataset /peak/contacts/j");
}

TEST_F(LoadRun, WrongFormatVersionIsRefused) {
  const fs::path file = checkpoint_path(run_, 1);
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Adelete(f, "format_version");
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "format_version", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    const std::int64_t v = ckpt::kFormatVersion + 1;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a), H5Sclose(space), H5Fclose(f);
  }
  ckpt::seal(file);  // an edit on purpose: re-sealed, so the version check is reached
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(e.object(), "attribute /format_version");
}

TEST_F(LoadRun, GapInTheCyclesIsRefusedNamingTheMissingFile) {
  fs::remove(checkpoint_path(run_, 2));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.file(), checkpoint_path(run_, 2).string());
  EXPECT_TRUE(contains(e.what(), "missing")) << e.what();
}

TEST_F(LoadRun, CycleAttributeMustMatchTheFileName) {
  ckpt::write_atomic(test::synthetic_checkpoint(1), checkpoint_path(run_, 3));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.object(), "attribute /cycle");
}

TEST_F(LoadRun, ConfigurationWithoutAKeyIsRefused) {
  for (std::int64_t k = 0; k <= 3; ++k)
    ckpt::write_atomic(test::synthetic_checkpoint(k, "0123456789abcdef", "[packing]\ngrains = 3\n"), checkpoint_path(run_, k));
  const ckpt::CheckpointError e = refusal();
  EXPECT_EQ(e.object(), "attribute /config");
  EXPECT_TRUE(contains(e.what(), "packing.polydispersity")) << e.what();
}

// Checkpoint names grow past four digits, and cycle-10000.h5 sorts before cycle-9999.h5 by
// name: a run of 10001 checkpoints is read whole, in cycle order. Every checkpoint is written
// durably (two fsyncs each, ~10 ms on a disk), so the run is made on tmpfs where there is one.
TEST(LongRun, CycleTenThousandIsReadAfterCycle9999) {
  const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const fs::path run = base / ("gs-analysis-long-run-" + std::to_string(::getpid()));
  struct Removed {
    fs::path dir;
    ~Removed() { fs::remove_all(dir); }
  } removed{run};
  fs::remove_all(run);
  test::write_synthetic_run(run, 10000);
  const RunData r = load_run(run);
  ASSERT_EQ(r.cycles.size(), 10001u);
  EXPECT_EQ(r.cycles[9999].cycle, 9999);
  EXPECT_EQ(r.cycles[9999].file, run / "checkpoints" / "cycle-9999.h5");
  EXPECT_EQ(r.cycles[10000].cycle, 10000);
  EXPECT_EQ(r.cycles[10000].file, run / "checkpoints" / "cycle-10000.h5");
  ASSERT_TRUE(r.cycles[10000].peak.has_value());
  EXPECT_EQ(r.cycles[10000].peak->cycle, 10000);
}

}  // namespace
}  // namespace gs::analysis
