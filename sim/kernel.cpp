// Which version of the kernels runs (sim/kernel.hpp): GS_KERNEL_VARIANT, else the best the CPU
// and the build have; chosen once, before main, so a bad request stops a program before it
// reads or writes anything.
#include "sim/kernel.hpp"

#include <cerrno>  // program_invocation_short_name (glibc)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace gs {

namespace {

// Whether the CPU (and the OS, for the AVX and AVX-512 register state) runs variant v: the
// levels' definitions, as GCC's target_clones resolver tests them.
bool cpu_runs(KernelVariant v) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  __builtin_cpu_init();
  switch (v) {
    case KernelVariant::Baseline: return true;
    case KernelVariant::Avx2: return __builtin_cpu_supports("x86-64-v3");
    case KernelVariant::Avx512: return __builtin_cpu_supports("x86-64-v4");
  }
  return false;
#else
  return v == KernelVariant::Baseline;  // only the baseline is built there
#endif
}

const char* level_of(KernelVariant v) {
  switch (v) {
    case KernelVariant::Avx2: return "x86-64-v3 (AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT, MOVBE)";
    case KernelVariant::Avx512: return "x86-64-v4 (AVX-512 F, BW, CD, DQ, VL)";
    default: return "x86-64";
  }
}

[[noreturn]] void refuse(const std::string& why) {
  std::fprintf(stderr, "%s: GS_KERNEL_VARIANT: %s\n", program_invocation_short_name, why.c_str());
  std::exit(2);
}

int initial_index() {
  const char* want = std::getenv("GS_KERNEL_VARIANT");
  if (want == nullptr || *want == '\0') {
    int best = 0;
    for (KernelVariant v : kKernelVariants)
      if (kernel_variant_unavailable(v).empty()) best = static_cast<int>(v);
    return best;
  }
  for (KernelVariant v : kKernelVariants) {
    if (std::strcmp(want, kernel_variant_name(v)) != 0) continue;
    const std::string why = kernel_variant_unavailable(v);
    if (!why.empty()) refuse(why);
    return static_cast<int>(v);
  }
  refuse(std::string("'") + want + "' is not a kernel variant (baseline, avx2, avx512)");
}

}  // namespace

namespace detail {
int kernel_index = initial_index();
}  // namespace detail

const char* kernel_variant_name(KernelVariant v) {
  switch (v) {
    case KernelVariant::Baseline: return "baseline";
    case KernelVariant::Avx2: return "avx2";
    case KernelVariant::Avx512: return "avx512";
  }
  return "?";
}

bool kernel_variant_built(KernelVariant v) { return GS_KERNEL_MULTIVERSIONED || v == KernelVariant::Baseline; }

const char* kernel_variant() { return kernel_variant_name(static_cast<KernelVariant>(detail::kernel_index)); }

std::string kernel_variant_unavailable(KernelVariant v) {
  if (!kernel_variant_built(v))
    return std::string(kernel_variant_name(v)) + ": this build has the baseline kernels only (a clang, sanitizer or "
                                                  "non-x86-64 build)";
  if (!cpu_runs(v))
    return std::string(kernel_variant_name(v)) + ": this CPU (flags: " + cpu_flags() + ") lacks " + level_of(v);
  return {};
}

void select_kernel_variant(KernelVariant v) {
  const std::string why = kernel_variant_unavailable(v);
  if (!why.empty()) throw std::invalid_argument(why);
  detail::kernel_index = static_cast<int>(v);
}

std::string cpu_flags() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  const struct {
    const char* name;
    bool on;
  } flags[] = {{"sse4_2", __builtin_cpu_supports("sse4.2") != 0}, {"avx", __builtin_cpu_supports("avx") != 0},
               {"avx2", __builtin_cpu_supports("avx2") != 0},     {"fma", __builtin_cpu_supports("fma") != 0},
               {"bmi2", __builtin_cpu_supports("bmi2") != 0},     {"avx512f", __builtin_cpu_supports("avx512f") != 0},
               {"avx512dq", __builtin_cpu_supports("avx512dq") != 0},
               {"avx512cd", __builtin_cpu_supports("avx512cd") != 0},
               {"avx512bw", __builtin_cpu_supports("avx512bw") != 0},
               {"avx512vl", __builtin_cpu_supports("avx512vl") != 0}};
  std::string out;
  for (const auto& f : flags) {
    if (!f.on) continue;
    if (!out.empty()) out += ' ';
    out += f.name;
  }
  return out.empty() ? "none" : out;
#else
  return "unknown";
#endif
}

}  // namespace gs
