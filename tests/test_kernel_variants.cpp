// Every version of the kernels gives the same bits (sim/kernel.hpp, docs/DETERMINISM.md): the
// same small run, compaction and a loading cycle, with the kernels of each variant this build
// and this CPU have (baseline x86-64, AVX2, AVX-512), ends with the checkpoint digests of the
// baseline run. A variant the host lacks is skipped with the reason (a clang or sanitizer
// build has the baseline only; a CPU without AVX-512 skips avx512). And the choice a user
// makes with GS_KERNEL_VARIANT: --version names the running variant, a misspelt or
// unavailable one is refused with exit code 2.
//
// The digests are sensitive to the last bit of any position, velocity, force or spring, so one
// contracted a*b + c (an FMA, which only the avx2 and avx512 variants have) anywhere in the
// step loop or the samples makes this test fail: a build of the kernels with
// -ffp-contract=fast fails it (docs/DETERMINISM.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "sim/parallel.hpp"
#include "sim/system.hpp"
#include "sim/neighbors.hpp"
#include "tests/run_fixtures.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;

namespace gs {
namespace {

// Restores the process-wide knobs the test turns.
struct Knobs {
  std::size_t tile = tile_grains(), min_iter = parallel_min_iterations();
  KernelVariant variant = KernelVariant::Baseline;
  Knobs() {
    for (KernelVariant v : kKernelVariants)
      if (kernel_variant_name(v) == std::string(kernel_variant())) variant = v;
  }
  ~Knobs() {
    tile_grains() = tile;
    parallel_min_iterations() = min_iter;
    select_kernel_variant(variant);
  }
};

// Compaction and one loading cycle of 40 grains on tiles of 16 grains and two threads (pairs
// across tiles, every loop threaded), with the kernels of variant v: the checkpoint digests.
std::map<std::int64_t, std::string> run_digests(KernelVariant v) {
  select_kernel_variant(v);
  EXPECT_EQ(std::string(kernel_variant()), kernel_variant_name(v));
  const fs::path dir = test::fresh_dir(std::string("variant-") + kernel_variant_name(v));
  EXPECT_EQ(run_new(test::small_run_config(40), dir, test::quiet(2, 1)), 0);
  auto digests = test::checkpoint_digests(dir);
  fs::remove_all(dir);
  return digests;
}

TEST(KernelVariants, EveryVariantTheHostRunsEndsWithTheDigestsOfTheBaseline) {
  Knobs knobs;
  tile_grains() = 16;
  parallel_min_iterations() = 1;
  const auto baseline = run_digests(KernelVariant::Baseline);
  ASSERT_EQ(baseline.size(), 2u);  // cycle-0000 (compaction) and cycle 1
  int compared = 0;
  for (KernelVariant v : {KernelVariant::Avx2, KernelVariant::Avx512}) {
    const std::string why = kernel_variant_unavailable(v);
    if (!why.empty()) {
      std::cout << "[  SKIPPED ] " << why << "\n";
      continue;
    }
    EXPECT_EQ(run_digests(v), baseline) << kernel_variant_name(v) << " gave other bits than baseline";
    ++compared;
  }
  if (compared == 0) GTEST_SKIP() << "this host runs the baseline kernels only: nothing to compare";
}

// granular-sim with GS_KERNEL_VARIANT set (empty: unset).
test::Result sim_version(const std::string& variant) {
  return test::shell("GS_KERNEL_VARIANT='" + variant + "' " + std::string(GS_BINARY_DIR) + "/app/granular-sim --version");
}

TEST(KernelVariantChoice, VersionNamesTheChosenVariantAndTheCpu) {
  std::string best;
  for (KernelVariant v : kKernelVariants) {
    const test::Result r = sim_version(kernel_variant_name(v));
    if (!kernel_variant_unavailable(v).empty()) continue;
    best = kernel_variant_name(v);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find(std::string("kernels: ") + kernel_variant_name(v) + " "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("cpu: " + cpu_model()), std::string::npos) << r.output;
  }
  // Unset, the best variant the host runs.
  const test::Result r = sim_version("");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("kernels: " + best + " "), std::string::npos) << r.output;
}

TEST(KernelVariantChoice, AnUnknownOrUnavailableVariantIsRefusedWithExitTwo) {
  const test::Result typo = sim_version("avx3");
  EXPECT_EQ(typo.code, 2) << typo.output;
  EXPECT_NE(typo.output.find("'avx3' is not a kernel variant (baseline, avx2, avx512)"), std::string::npos)
      << typo.output;
  for (KernelVariant v : kKernelVariants) {
    const std::string why = kernel_variant_unavailable(v);
    if (why.empty()) continue;
    const test::Result r = sim_version(kernel_variant_name(v));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
    EXPECT_THROW(select_kernel_variant(v), std::invalid_argument);
  }
}

}  // namespace
}  // namespace gs
