// Hertz-Mindlin through the whole protocol (docs/CONTACT_LAWS.md): a run stopped and resumed,
// and a run on two threads, end with the same checkpoint bits as one uninterrupted run on one
// thread. The law's spring rescaling reads the previous overlap of each contact, which the
// checkpoints carry; this is what shows it. Small and fast: the machinery, not the physics.
#include <gtest/gtest.h>

#include <filesystem>

#include "run_fixtures.hpp"
#include "sim/parallel.hpp"
#include "app/runner.hpp"

namespace fs = std::filesystem;

namespace gs {
namespace {

using test::quiet;

Config hertz_config() {
  Config c = test::small_run_config(40);
  c.contact.law = "hertz_mindlin";
  c.contact.match_overlap = 0.09;
  c.loading.max_cycles = 2;
  c.loading.min_cycles = 2;
  return c;
}

TEST(HertzRun, ResumedAndThreadedRunsEndBitIdentical) {
  parallel_min_iterations() = 1;  // take the threaded path even for 40 grains
  const fs::path ref = test::fresh_dir("hertz-ref"), resumed = test::fresh_dir("hertz-resumed"),
                 threads = test::fresh_dir("hertz-threads");
  ASSERT_EQ(run_new(hertz_config(), ref, quiet()), 0);
  const auto digests = test::checkpoint_digests(ref);
  ASSERT_EQ(digests.size(), 3u);  // compaction and two cycles
  ASSERT_EQ(run_new(hertz_config(), resumed, quiet(1, 1)), 0);
  ASSERT_EQ(resume_run(resumed, quiet()), 0);
  EXPECT_EQ(test::checkpoint_digests(resumed), digests);
  ASSERT_EQ(run_new(hertz_config(), threads, quiet(2)), 0);
  EXPECT_EQ(test::checkpoint_digests(threads), digests);
  for (const auto& d : {ref, resumed, threads}) fs::remove_all(d);
}

}  // namespace
}  // namespace gs
