#pragma once
// The linear law's pair kernel of phase A (sim/forces.cpp), shared by its two versions:
//   - the portable one (C++ that GCC vectorises; compiled for baseline x86-64, AVX2 and
//     AVX-512 by function multi-versioning), reading x, y, vx, vy as four arrays;
//   - an AVX-512 one written with intrinsics (sim/pair_kernel_avx512.cpp), reading them as one
//     32-byte record per grain (PairInputs::xv) and transposing 8 records into 4 vectors,
//     instead of the portable version's 10 emulated gathers per pair (docs/PERFORMANCE.md).
// Both do the same IEEE operations in the same order (no contraction, correctly rounded
// sqrt and division), so they give the same bits; tests/test_pair_kernel.cpp checks it.
#include <cstddef>
#include <cstdint>

namespace gs {

// The scalars of the kernel.
struct PairLaw {
  double width, kn, kt, mu, dt, gamma_n0, gamma_t0, tfrac;
};

// The arrays of the kernel (each pair p: grains I[p] < J[p]).
struct PairInputs {
  const std::int32_t* I;
  const std::int32_t* J;
  const double *X, *Y, *VX, *VY;  // by grain (portable version)
  const double* xv;               // by grain: x, y, vx, vy at 4k .. 4k+3 (AVX-512 version; 32-byte aligned)
  const double* RW;               // by grain: r omega
  const double *RSUM, *CRIT;      // by pair
};
struct PairOutputs {
  double *SPRING, *FN, *FT, *OV;  // by pair (SPRING is read and written)
};

// Which version phase A runs: Auto picks AVX-512 when the CPU has it (and the build has the
// kernel), Portable forces the C++ one (tests compare the two).
enum class PairKernel { Auto, Portable };
PairKernel& pair_kernel();
// Whether the AVX-512 version is compiled in and this CPU runs it.
bool avx512_pair_kernel_available();

// Pairs [p0, p1): the law of contact_law.hpp written with selects (the same operations in the
// same order for pairs in contact), the per-pair results, and the force on i (bfx, bfy) and
// the tangential force (bft) into the chunk buffers at [0, p1 - p0).
void pair_chunk_portable(const PairInputs& in, const PairOutputs& out, const PairLaw& k, std::size_t p0,
                         std::size_t p1, double* bfx, double* bfy, double* bft);
void pair_chunk_avx512(const PairInputs& in, const PairOutputs& out, const PairLaw& k, std::size_t p0,
                       std::size_t p1, double* bfx, double* bfy, double* bft);

}  // namespace gs
