#pragma once
// The step loop's hot loops in one version per x86-64 level, and which version runs.
//
// A hot loop is written once, as an always-inline body; gs::Kernel<&body> compiles it three
// times, for baseline x86-64 (SSE2), x86-64-v3 ("avx2": AVX2, FMA, BMI2) and x86-64-v4
// ("avx512": AVX-512 F/BW/CD/DQ/VL), with GCC target attributes, and Kernel<&body>::run calls
// the version chosen once at load time: GS_KERNEL_VARIANT=baseline|avx2|avx512 in the
// environment (a misspelt name, or a variant the CPU or the build lacks, is refused with a
// message and exit code 2), else the best the CPU has. Every translation unit with kernels is
// built with -ffp-contract=off, -fno-math-errno and -fno-trapping-math (sim/CMakeLists.txt;
// without the last, GCC vectorises a loop with selects only where AVX-512 masks guard the arm
// not taken, and the avx2 and baseline versions stayed scalar), and IEEE +, -, *, / and sqrt
// round the same in every vector width, so the versions give the same bits
// (docs/DETERMINISM.md, tests/test_kernel_variants.cpp); only the speed differs. Clang,
// sanitizer and non-x86-64 builds have the baseline version only.
//
// Target attributes rather than whole files built per -march: helpers a body calls that are
// not inlined stay baseline code (one copy for all versions), so no inline function of a
// header can be emitted with AVX-512 instructions and then shared with the baseline path.
#include <string>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(GS_NO_MULTIVERSIONING)
#define GS_KERNEL_MULTIVERSIONED 1
#define GS_TARGET_AVX2 __attribute__((target("arch=x86-64-v3")))
#define GS_TARGET_AVX512 __attribute__((target("arch=x86-64-v4")))
#else
#define GS_KERNEL_MULTIVERSIONED 0
#define GS_TARGET_AVX2
#define GS_TARGET_AVX512
#endif

namespace gs {

enum class KernelVariant : int { Baseline = 0, Avx2 = 1, Avx512 = 2 };
inline constexpr KernelVariant kKernelVariants[] = {KernelVariant::Baseline, KernelVariant::Avx2,
                                                    KernelVariant::Avx512};

// The variant the kernels run now: "baseline", "avx2" or "avx512".
const char* kernel_variant();
// "baseline", "avx2", "avx512".
const char* kernel_variant_name(KernelVariant v);
// Whether this build has variant v (the baseline only in clang, sanitizer and non-x86-64 builds).
bool kernel_variant_built(KernelVariant v);
// Empty if this build has variant v and this CPU runs it; else why not (one sentence).
std::string kernel_variant_unavailable(KernelVariant v);
// From now on the kernels run variant v (tests and benchmarks compare variants in one
// process). Throws std::invalid_argument with kernel_variant_unavailable(v) if v cannot run.
// Not while another thread runs kernels.
void select_kernel_variant(KernelVariant v);
// The CPU's instruction-set extensions that decide the variants, as lscpu names them
// (e.g. "sse4_2 avx avx2 fma bmi2 avx512f avx512dq avx512cd avx512bw avx512vl").
std::string cpu_flags();

namespace detail {
// The index of the running variant (KernelVariant), set at load time from GS_KERNEL_VARIANT
// and the CPU (sim/kernel.cpp) and by select_kernel_variant.
extern int kernel_index;
}  // namespace detail

// Kernel<&body>: body (an always-inline function) compiled for each variant; run() calls the
// running one. The versions' parameters are the body's, which inlines into each with its
// __restrict qualifiers.
template <auto Body>
struct Kernel;

template <class R, class... A, R (*Body)(A...)>
struct Kernel<Body> {
  using Fn = R (*)(A...);
  static R baseline(A... a) { return Body(a...); }
#if GS_KERNEL_MULTIVERSIONED
  GS_TARGET_AVX2 static R avx2(A... a) { return Body(a...); }
  GS_TARGET_AVX512 static R avx512(A... a) { return Body(a...); }
  // The running version.
  static Fn version() {
    static constexpr Fn versions[] = {baseline, avx2, avx512};
    return versions[detail::kernel_index];
  }
#else
  static Fn version() { return baseline; }
#endif
  static R run(A... a) { return version()(a...); }
};

}  // namespace gs
