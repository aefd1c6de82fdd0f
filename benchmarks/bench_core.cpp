// What one core of this host issues, for the compute bounds of docs/PERFORMANCE.md: the
// throughput of the instruction classes the step loop's kernels are made of, measured with
// independent instructions in registers (inline assembly, so no compiler choice and no spill
// enters), at every vector width the CPU runs (128-bit SSE2, 256-bit AVX, 512-bit AVX-512F):
//
//   fp        multiplies and additions, 12 independent chains (6 of each)   [instructions/ns]
//   sqrt, div 8 independent vsqrtpd / vdivpd                                 [ns/instruction]
//   load      8 independent scalar loads from L1                             [loads/ns]
//   latency   one chain of dependent additions                               [ns/instruction]
//
// The latency gives the clock where the add latency in cycles is known (2 on AMD Zen 5, 3 on
// Zen 3 and Zen 4, 4 on Intel since Skylake). Medians of --runs repetitions (default 5).
//
//   build/benchmarks/bench_core [--runs R] [--json]
//
// x86-64 with GCC or Clang only: elsewhere it says so and exits 2.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "app/host.hpp"
#include "sim/kernel.hpp"

namespace {

constexpr const char* kUsage =
    "bench_core [--runs R] [--json]\n"
    "Throughput of one core in the instruction classes of the step loop's kernels, at each vector\n"
    "width the CPU runs: vector multiplies and additions (12 independent chains) [instructions/ns],\n"
    "vsqrtpd and vdivpd (8 independent) [ns/instruction], scalar loads from L1 (8 independent)\n"
    "[loads/ns], and the latency of a dependent addition [ns] (x the add latency in cycles: the\n"
    "clock). Medians of R runs (default 5). --json: one JSON line. Pin it (taskset -c 0) on a\n"
    "shared machine.\n";

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))

constexpr long kIterations = 20'000'000;

// Seconds of f() (which runs kIterations iterations of its loop).
template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One measurement per instruction class and width. Register names: x = xmm, y = ymm, z = zmm.
#define GS_REP12(op, r, s) \
  op " %%" r "15,%%" r "0,%%" r "0\n" s " %%" r "15,%%" r "1,%%" r "1\n" op " %%" r "15,%%" r "2,%%" r "2\n" \
  s " %%" r "15,%%" r "3,%%" r "3\n" op " %%" r "15,%%" r "4,%%" r "4\n" s " %%" r "15,%%" r "5,%%" r "5\n"  \
  op " %%" r "15,%%" r "6,%%" r "6\n" s " %%" r "15,%%" r "7,%%" r "7\n" op " %%" r "15,%%" r "8,%%" r "8\n"  \
  s " %%" r "15,%%" r "9,%%" r "9\n" op " %%" r "15,%%" r "10,%%" r "10\n" s " %%" r "15,%%" r "11,%%" r "11\n"
#define GS_REP8_UNARY(op, r) \
  op " %%" r "15,%%" r "0\n" op " %%" r "15,%%" r "1\n" op " %%" r "15,%%" r "2\n" op " %%" r "15,%%" r "3\n" \
  op " %%" r "15,%%" r "4\n" op " %%" r "15,%%" r "5\n" op " %%" r "15,%%" r "6\n" op " %%" r "15,%%" r "7\n"
#define GS_REP8_DIV(r) \
  "vdivpd %%" r "15,%%" r "14,%%" r "0\n vdivpd %%" r "15,%%" r "14,%%" r "1\n vdivpd %%" r "15,%%" r "14,%%" r "2\n" \
  "vdivpd %%" r "15,%%" r "14,%%" r "3\n vdivpd %%" r "15,%%" r "14,%%" r "4\n vdivpd %%" r "15,%%" r "14,%%" r "5\n"  \
  "vdivpd %%" r "15,%%" r "14,%%" r "6\n vdivpd %%" r "15,%%" r "14,%%" r "7\n"
#define GS_CLOBBER "rcx", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", \
                   "xmm11", "xmm14", "xmm15", "memory"
// Loops of kIterations over `body` with register 15 = 1.0 and 14 = 3.0 (broadcast from memory:
// no denormal and no trivially exact case enters the divider; sqrt(1) and 3/1 are what any
// kernel's operands cost on these dividers, which are not data dependent for normal numbers).
#define GS_LOOP(setup, body)                                                                              \
  [] {                                                                                                    \
    const double one = 1.0, three = 3.0;                                                                  \
    __asm__ volatile(setup "mov %0, %%rcx\n 1:\n" body "dec %%rcx\n jnz 1b\n" ::"r"(kIterations), "m"(one), \
                     "m"(three) : GS_CLOBBER);                                                            \
  }

struct Result {
  int bits;
  double fp_per_ns, sqrt_ns, div_ns;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double median_seconds(int runs, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) t.push_back(seconds(f));
  return median(t);
}

const double n_iter = static_cast<double>(kIterations);

Result measure_xmm(int runs) {
  const double fp = median_seconds(runs, GS_LOOP("movsd %1, %%xmm15\n unpcklpd %%xmm15, %%xmm15\n movapd %%xmm15, %%xmm14\n",
                                                GS_REP12("vmulpd", "xmm", "vaddpd")));
  const double sq = median_seconds(runs, GS_LOOP("movsd %1, %%xmm15\n unpcklpd %%xmm15, %%xmm15\n", GS_REP8_UNARY("vsqrtpd", "xmm")));
  const double dv = median_seconds(runs, GS_LOOP("movsd %1, %%xmm15\n unpcklpd %%xmm15, %%xmm15\n movsd %2, %%xmm14\n unpcklpd %%xmm14, %%xmm14\n",
                                                GS_REP8_DIV("xmm")));
  return {128, 12 * n_iter / (fp * 1e9), sq * 1e9 / (8 * n_iter), dv * 1e9 / (8 * n_iter)};
}

__attribute__((target("avx"))) Result measure_ymm(int runs) {
  const double fp = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%ymm15\n", GS_REP12("vmulpd", "ymm", "vaddpd")));
  const double sq = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%ymm15\n", GS_REP8_UNARY("vsqrtpd", "ymm")));
  const double dv = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%ymm15\n vbroadcastsd %2, %%ymm14\n", GS_REP8_DIV("ymm")));
  return {256, 12 * n_iter / (fp * 1e9), sq * 1e9 / (8 * n_iter), dv * 1e9 / (8 * n_iter)};
}

__attribute__((target("avx512f"))) Result measure_zmm(int runs) {
  const double fp = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%zmm15\n", GS_REP12("vmulpd", "zmm", "vaddpd")));
  const double sq = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%zmm15\n", GS_REP8_UNARY("vsqrtpd", "zmm")));
  const double dv = median_seconds(runs, GS_LOOP("vbroadcastsd %1, %%zmm15\n vbroadcastsd %2, %%zmm14\n", GS_REP8_DIV("zmm")));
  return {512, 12 * n_iter / (fp * 1e9), sq * 1e9 / (8 * n_iter), dv * 1e9 / (8 * n_iter)};
}

// 8 independent scalar loads per iteration from one L1 line.
double loads_per_ns(int runs) {
  alignas(64) static double line[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  const double s = median_seconds(runs, [] {
    __asm__ volatile(
        "mov %0, %%rcx\n 1:\n"
        "movsd (%1),%%xmm0\n movsd 8(%1),%%xmm1\n movsd 16(%1),%%xmm2\n movsd 24(%1),%%xmm3\n"
        "movsd 32(%1),%%xmm4\n movsd 40(%1),%%xmm5\n movsd 48(%1),%%xmm6\n movsd 56(%1),%%xmm7\n"
        "dec %%rcx\n jnz 1b\n" ::"r"(kIterations),
        "r"(line) : "rcx", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "memory");
  });
  return 8 * n_iter / (s * 1e9);
}

// One chain of dependent scalar additions (4 per iteration).
double add_latency_ns(int runs) {
  const double s = median_seconds(runs, [] {
    const double zero = 0.0;
    __asm__ volatile(
        "xorpd %%xmm0,%%xmm0\n movsd %1,%%xmm15\n mov %0, %%rcx\n 1:\n"
        "addsd %%xmm15,%%xmm0\n addsd %%xmm15,%%xmm0\n addsd %%xmm15,%%xmm0\n addsd %%xmm15,%%xmm0\n"
        "dec %%rcx\n jnz 1b\n" ::"r"(kIterations),
        "m"(zero) : "rcx", "xmm0", "xmm15");
  });
  return s * 1e9 / (4 * n_iter);
}

#endif

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  bool json = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--runs" && a + 1 < argc) {
      runs = std::atoi(argv[++a]);
    } else {
      std::fprintf(stderr, "bench_core: unknown argument %s\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  if (runs < 1) {
    std::fprintf(stderr, "bench_core: --runs takes a positive count\n%s", kUsage);
    return 2;
  }
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  std::vector<Result> widths;
  // AVX's 128-bit forms (vmulpd xmm) need AVX; SSE2 hosts without AVX report nothing at 128.
  if (__builtin_cpu_supports("avx")) {
    widths.push_back(measure_xmm(runs));
    widths.push_back(measure_ymm(runs));
  }
  if (__builtin_cpu_supports("avx512f")) widths.push_back(measure_zmm(runs));
  const double loads = loads_per_ns(runs), latency = add_latency_ns(runs);
  const std::string cpu = gs::cpu_model(), flags = gs::cpu_flags();
  if (json) {
    std::printf("{\"cpu\": \"%s\", \"cpu_flags\": \"%s\", \"runs\": %d, \"loads_per_ns\": %.4g, \"add_latency_ns\": %.4g, \"widths\": [",
                cpu.c_str(), flags.c_str(), runs, loads, latency);
    for (std::size_t k = 0; k < widths.size(); ++k)
      std::printf("%s{\"bits\": %d, \"fp_per_ns\": %.4g, \"sqrt_ns\": %.4g, \"div_ns\": %.4g}", k ? ", " : "",
                  widths[k].bits, widths[k].fp_per_ns, widths[k].sqrt_ns, widths[k].div_ns);
    std::printf("]}\n");
  } else {
    std::printf("%s (%s), medians of %d runs\n", cpu.c_str(), flags.c_str(), runs);
    std::printf("%-6s %-24s %-22s %-22s\n", "bits", "mul/add [instr/ns]", "vsqrtpd [ns/instr]", "vdivpd [ns/instr]");
    for (const Result& r : widths) std::printf("%-6d %-24.3g %-22.3g %-22.3g\n", r.bits, r.fp_per_ns, r.sqrt_ns, r.div_ns);
    std::printf("scalar loads from L1: %.3g per ns\n", loads);
    std::printf("dependent addsd: %.3g ns (clock %.2g GHz at 2 cycles, %.2g at 3, %.2g at 4)\n", latency, 2 / latency,
                3 / latency, 4 / latency);
  }
  return 0;
#else
  std::fprintf(stderr, "bench_core: x86-64 with GCC or Clang only\n");
  return 2;
#endif
}
