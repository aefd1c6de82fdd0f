// The pair kernel of phase A in AVX-512 intrinsics: 8 pairs per iteration. What it changes
// against the portable kernel (sim/forces.cpp) is only how the grains' values reach the
// registers: GCC emulates each of the portable kernel's 10 indexed loads per pair with 8
// scalar loads and inserts (about 25 of its 38 instructions per pair), while here each pair
// end is one 32-byte load of the grain's record (x, y, vx, vy) and 8 records become 4 vectors
// by 12 shuffles; r omega comes by a hardware gather. The arithmetic is the portable kernel's,
// operation by operation and in the same order (no fused multiply-add: the intrinsics name
// each rounding), so both give the same bits (tests/test_pair_kernel.cpp).
#include "sim/pair_kernel.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GS_AVX512_KERNEL 1
#include <immintrin.h>
#if !defined(__clang__)
// GCC 12 warns inside its own intrinsics (their "undefined" pass-through operands, e.g. of
// _mm512_insertf64x4, _mm512_unpacklo_pd, _mm512_sqrt_pd): a known false positive.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#endif

namespace gs {

PairKernel& pair_kernel() {
  static PairKernel k = PairKernel::Auto;
  return k;
}

#if GS_AVX512_KERNEL

bool avx512_pair_kernel_available() {
  static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return ok;
}

namespace {

#define GS_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl")))

GS_AVX512 inline __m512d select(__mmask8 m, __m512d if_true, __m512d if_false) {
  return _mm512_mask_blend_pd(m, if_false, if_true);
}

GS_AVX512 inline __m512d sign_bit() { return _mm512_castsi512_pd(_mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL))); }
GS_AVX512 inline __m512d neg(__m512d v) { return _mm512_xor_pd(v, sign_bit()); }  // exact

// The record (x, y, vx, vy) of grain a[l] if lane l is active, else zeros (a[l] is not read:
// past the end of the list). Full: all 8 lanes active, no test.
template <bool Full>
GS_AVX512 inline __m256d record(const double* xv, const std::int32_t* a, __mmask8 m, int l) {
  if (Full || ((m >> l) & 1)) return _mm256_load_pd(xv + 4 * static_cast<std::size_t>(a[l]));
  return _mm256_setzero_pd();
}

// Grains a[0..7] -> (x, y, vx, vy) as four vectors (lane l = grain a[l]).
template <bool Full>
GS_AVX512 inline void load4(const double* xv, const std::int32_t* a, __mmask8 m, __m512d& X, __m512d& Y,
                            __m512d& VX, __m512d& VY) {
  // Lane l of the 4 x 2 records after unpacking: x at {0, 4, 1, 5} of the first operand and
  // {8, 12, 9, 13} of the second, vx at the next position of each.
  const __m512i pick_x = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
  const __m512i pick_v = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  const __m512d t0 = _mm512_insertf64x4(_mm512_zextpd256_pd512(record<Full>(xv, a, m, 0)), record<Full>(xv, a, m, 1), 1);
  const __m512d t1 = _mm512_insertf64x4(_mm512_zextpd256_pd512(record<Full>(xv, a, m, 2)), record<Full>(xv, a, m, 3), 1);
  const __m512d t2 = _mm512_insertf64x4(_mm512_zextpd256_pd512(record<Full>(xv, a, m, 4)), record<Full>(xv, a, m, 5), 1);
  const __m512d t3 = _mm512_insertf64x4(_mm512_zextpd256_pd512(record<Full>(xv, a, m, 6)), record<Full>(xv, a, m, 7), 1);
  // u0 = (x0 x2 vx0 vx2 x1 x3 vx1 vx3), u1 = the same with y, vy; u2, u3: grains 4..7.
  const __m512d u0 = _mm512_unpacklo_pd(t0, t1), u1 = _mm512_unpackhi_pd(t0, t1);
  const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
  X = _mm512_permutex2var_pd(u0, pick_x, u2);
  VX = _mm512_permutex2var_pd(u0, pick_v, u2);
  Y = _mm512_permutex2var_pd(u1, pick_x, u3);
  VY = _mm512_permutex2var_pd(u1, pick_v, u3);
}

}  // namespace

namespace {

// The law's constants as vectors.
struct Lanes {
  __m512d W, hw, neg_hw, kn, neg_kt, mu, dt, inv_kt, gn0, gt0, tfrac, one, zero, sign;
};

// Pairs [p, p + 8) (the lanes of m), chunk buffer slot q.
template <bool Full>
GS_AVX512 inline void pairs8(const PairInputs& in, const PairOutputs& out, const Lanes& c, std::size_t p,
                             std::size_t q, __mmask8 m, double* bfx, double* bfy, double* bft) {
  const __m512d W = c.W, hw = c.hw, neg_hw = c.neg_hw, kn = c.kn, neg_kt = c.neg_kt, mu = c.mu, dt = c.dt;
  const __m512d inv_kt = c.inv_kt, gn0 = c.gn0, gt0 = c.gt0, tfrac = c.tfrac, one = c.one, zero = c.zero;
  const __m512d sign = c.sign;
  const __m256i ia = Full ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.I + p)) : _mm256_maskz_loadu_epi32(m, in.I + p);
  const __m256i ib = Full ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in.J + p)) : _mm256_maskz_loadu_epi32(m, in.J + p);
  __m512d xa, ya, vxa, vya, xb, yb, vxb, vyb;
  load4<Full>(in.xv, in.I + p, m, xa, ya, vxa, vya);
  load4<Full>(in.xv, in.J + p, m, xb, yb, vxb, vyb);
  const __m512d rwa = _mm512_mask_i32gather_pd(zero, m, ia, in.RW, 8);
  const __m512d rwb = _mm512_mask_i32gather_pd(zero, m, ib, in.RW, 8);

  // periodic_dx, unit_normal (system.hpp)
  __m512d dx = _mm512_sub_pd(xa, xb);
  dx = _mm512_mask_sub_pd(dx, _mm512_cmp_pd_mask(dx, hw, _CMP_GT_OQ), dx, W);
  dx = _mm512_mask_add_pd(dx, _mm512_cmp_pd_mask(dx, neg_hw, _CMP_LT_OQ), dx, W);
  const __m512d dy = _mm512_sub_pd(ya, yb);
  const __m512d d = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));
  const __m512d inv = _mm512_div_pd(one, d);
  const __m512d nx = _mm512_mul_pd(dx, inv), ny = _mm512_mul_pd(dy, inv);
  const __m512d neg_ny = neg(ny);
  // Relative velocity of the contact points: v_i - v_j - (r_i w_i + r_j w_j) t.
  const __m512d spin = _mm512_add_pd(rwa, rwb);
  const __m512d rvx = _mm512_sub_pd(_mm512_sub_pd(vxa, vxb), _mm512_mul_pd(spin, neg_ny));
  const __m512d rvy = _mm512_sub_pd(_mm512_sub_pd(vya, vyb), _mm512_mul_pd(spin, nx));
  const __m512d ov = _mm512_sub_pd(_mm512_maskz_loadu_pd(m, in.RSUM + p), d);
  const __m512d vn = _mm512_add_pd(_mm512_mul_pd(rvx, nx), _mm512_mul_pd(rvy, ny));
  const __m512d vt = _mm512_add_pd(_mm512_mul_pd(rvx, neg_ny), _mm512_mul_pd(rvy, nx));
  const __m512d cr = _mm512_maskz_loadu_pd(m, in.CRIT + p);
  const __m512d gn = _mm512_add_pd(gn0, cr), gt = _mm512_add_pd(gt0, _mm512_mul_pd(tfrac, cr));
  const __mmask8 touching = _mm512_cmp_pd_mask(ov, zero, _CMP_GT_OQ);
  __m512d s = _mm512_add_pd(_mm512_maskz_loadu_pd(m, out.SPRING + p), _mm512_mul_pd(vt, dt));
  __m512d fn = _mm512_sub_pd(_mm512_mul_pd(kn, ov), _mm512_mul_pd(gn, vn));
  fn = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(fn, zero, _CMP_GT_OQ), fn);
  __m512d ft = _mm512_sub_pd(_mm512_mul_pd(neg_kt, s), _mm512_mul_pd(gt, vt));
  const __m512d limit = _mm512_mul_pd(mu, fn);
  const __m512d abs_ft = _mm512_andnot_pd(sign, ft);  // std::fabs
  const __mmask8 sliding = _mm512_cmp_pd_mask(abs_ft, limit, _CMP_GT_OQ);
  const __m512d signed_limit = _mm512_or_pd(_mm512_andnot_pd(sign, limit), _mm512_and_pd(sign, ft));  // std::copysign
  ft = select(sliding, signed_limit, ft);
  s = select(sliding, _mm512_mul_pd(neg(ft), inv_kt), s);
  fn = _mm512_maskz_mov_pd(touching, fn);
  ft = _mm512_maskz_mov_pd(touching, ft);
  s = _mm512_maskz_mov_pd(touching, s);
  _mm512_mask_storeu_pd(out.SPRING + p, m, s);
  _mm512_mask_storeu_pd(out.FN + p, m, fn);
  _mm512_mask_storeu_pd(out.FT + p, m, ft);
  _mm512_mask_storeu_pd(out.OV + p, m, ov);
  // pair_fx / pair_fy (system.hpp): fn n + ft t, t = (-ny, nx).
  _mm512_mask_storeu_pd(bfx + q, m, _mm512_add_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, neg_ny)));
  _mm512_mask_storeu_pd(bfy + q, m, _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, nx)));
  _mm512_mask_storeu_pd(bft + q, m, ft);
}

}  // namespace

GS_AVX512 void pair_chunk_avx512(const PairInputs& in, const PairOutputs& out, const PairLaw& k, std::size_t p0,
                                 std::size_t p1, double* bfx, double* bfy, double* bft) {
  const Lanes c{_mm512_set1_pd(k.width), _mm512_set1_pd(0.5 * k.width), _mm512_set1_pd(-(0.5 * k.width)),
                _mm512_set1_pd(k.kn), _mm512_set1_pd(-k.kt), _mm512_set1_pd(k.mu), _mm512_set1_pd(k.dt),
                _mm512_set1_pd(1.0 / k.kt), _mm512_set1_pd(k.gamma_n0), _mm512_set1_pd(k.gamma_t0),
                _mm512_set1_pd(k.tfrac), _mm512_set1_pd(1.0), _mm512_setzero_pd(), sign_bit()};
  std::size_t p = p0;
  // Two groups of 8 per iteration: independent chains (sqrt, then the division) to overlap.
  for (; p + 16 <= p1; p += 16) {
    pairs8<true>(in, out, c, p, p - p0, 0xFF, bfx, bfy, bft);
    pairs8<true>(in, out, c, p + 8, p + 8 - p0, 0xFF, bfx, bfy, bft);
  }
  for (; p < p1; p += 8) {
    const std::size_t left = p1 - p;
    const auto m = static_cast<__mmask8>(left >= 8 ? 0xFFu : (1u << left) - 1u);
    pairs8<false>(in, out, c, p, p - p0, m, bfx, bfy, bft);
  }
}

#else

bool avx512_pair_kernel_available() { return false; }

void pair_chunk_avx512(const PairInputs& in, const PairOutputs& out, const PairLaw& k, std::size_t p0,
                       std::size_t p1, double* bfx, double* bfy, double* bft) {
  pair_chunk_portable(in, out, k, p0, p1, bfx, bfy, bft);
}

#endif

}  // namespace gs
