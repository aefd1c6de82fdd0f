#include "sim/measure.hpp"

#include "sim/kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace gs {

namespace {

// The terms f (x) l of every listed pair (f on i, l = d n from j to i) in a loop that
// vectorises: pair_normal's and pair_fx's expressions (the same bits); apart pairs +0.0.
[[gnu::always_inline]] inline void stress_terms_body(
    const std::int32_t* __restrict I, const std::int32_t* __restrict J, const double* __restrict X,
    const double* __restrict Y, const double* __restrict FN, const double* __restrict FT, const double* __restrict OV,
    double width, std::size_t m, double* __restrict txx, double* __restrict tyy, double* __restrict txy,
    double* __restrict tyx) {
  for (std::size_t p = 0; p < m; ++p) {
    const PairNormal n = unit_normal(periodic_dx(X[I[p]] - X[J[p]], width), Y[I[p]] - Y[J[p]]);
    const double lx = n.d * n.nx, ly = n.d * n.ny;
    const bool touching = OV[p] > 0.0;
    const double fx = touching ? pair_fx(FN[p], FT[p], n) : 0.0;
    const double fy = touching ? pair_fy(FN[p], FT[p], n) : 0.0;
    txx[p] = fx * lx;
    tyy[p] = fy * ly;
    txy[p] = fx * ly;
    tyx[p] = fy * lx;
  }
}

}  // namespace

// Sums run serially in pair and grain order, so the results are independent of threads.
Stress contact_stress(const System& s) {
  const PairList& pl = s.pairs;
  const Grains& g = s.grains;
  const std::size_t m = pl.size();
  thread_local std::vector<double> terms;
  terms.resize(4 * m);
  double* t = terms.data();
  Kernel<&stress_terms_body>::run(pl.i.data(), pl.j.data(), g.x.data(), g.y.data(), pl.fn.data(), pl.ft.data(),
                                  pl.overlap.data(), s.walls.width, m, t, t + m, t + 2 * m, t + 3 * m);
  // Every listed pair, apart ones adding +-0.0 (which changes no bit of a nonzero sum, and
  // +0.0 + -0.0 is +0.0): no branch on the random pattern of apart pairs.
  double xx = 0, yy = 0, xy = 0, yx = 0;
  for (std::size_t p = 0; p < m; ++p) {
    xx += t[p];
    yy += t[m + p];
    xy += t[2 * m + p];
    yx += t[3 * m + p];
  }
  const WallContacts& w = s.wall;
  for (std::size_t k = 0; k < g.size(); ++k) {
    // Bottom: n = (0, 1), t = (-1, 0), l = (0, y - y_bottom). Top: n = (0,-1), t = (1, 0).
    if (w.overlap_bottom[k] > 0.0) {
      const double ly = g.y[k] - s.walls.y_bottom;
      yy += w.fn_bottom[k] * ly;
      xy += -w.ft_bottom[k] * ly;
    }
    if (w.overlap_top[k] > 0.0) {
      const double ly = g.y[k] - s.walls.y_top;
      yy += -w.fn_top[k] * ly;
      xy += w.ft_top[k] * ly;
    }
  }
  const double area = s.walls.width * s.walls.gap();
  return {xx / area, yy / area, xy / area, yx / area};
}

double porosity(const System& s) {
  double solid = 0.0;
  for (double r : s.grains.radius) solid += std::numbers::pi * r * r;
  return 1.0 - solid / (s.walls.width * s.walls.gap());
}

namespace {

// Thin segments. With u = delta / r, the segment's area is A = r^2 f(u),
//   f(u) = acos(1 - u) - (1 - u) sqrt(u (2 - u)),
// whose two terms are each about sqrt(2u) while f ~ (4/3) sqrt(2) u^(3/2): the closed form
// loses a relative 1e-16 / u to cancellation (1e-13 at u = 1e-3, the overlaps of a dense
// packing) and costs an acos. Expanding both terms,
//   acos(1 - u)            = sqrt(2u) sum_k a_k (u/2)^k,  a_k = (2k)! / (4^k (k!)^2 (2k + 1))
//                            (acos(1 - u) = 2 asin(sqrt(u/2)) and the asin series),
//   (1 - u) sqrt(1 - u/2)  = sum_k (s_k - s_{k-1}) u^k,   s_k = binom(1/2, k) (-1/2)^k,
// so f(u) = sqrt(2u) sum_{k>=1} c_k u^k with c_k = a_k / 2^k - s_k + s_{k-1}:
// c_1 = 1/12 + 5/4 = 4/3, c_2 = 3/160 - 7/32 = -1/5, c_3 = -1/56, c_4 = -1/288 (the k = 0
// terms cancel). |c_{k+1} / c_k| < 1/2 (the radius of convergence is u = 2), so for
// u <= 0.3 the terms fall by at least 6.7x each and 24 of them leave a truncation below 2e-20
// of the sum: the series is exact to rounding there, and a sqrt and 24 multiply-adds. The
// paper's soft contacts reach u = 0.1-0.3 at the loading peak (a fifth of the contacts beyond
// u = 0.05, the limit of 16 terms before: then each took the acos of the closed form, in a
// scalar loop, and the void fraction was most of a sample's time).
// For u <= 0.02 the terms fall by 100x each: 8 suffice (|c_9| u^8 / c_1 < 1e-18).
constexpr double kSeriesLimit = 0.3, kShortSeriesLimit = 0.02;
constexpr int kSeriesTerms = 24;

struct SegmentSeries {
  double c[kSeriesTerms + 1] = {};  // c[k], k = 1..kSeriesTerms
  SegmentSeries() {
    double a = 1.0, s_prev = 1.0, binom = 1.0, half_pow = 1.0;  // k = 0: a_0, s_0, binom(1/2, 0), (-1/2)^0
    for (int k = 1; k <= kSeriesTerms; ++k) {
      a *= (2.0 * k - 1.0) * (2.0 * k - 1.0) / ((2.0 * k) * (2.0 * k + 1.0));
      binom *= (1.5 - k) / k;
      half_pow *= -0.5;
      const double s = binom * half_pow;
      c[k] = a / std::ldexp(1.0, k) - s + s_prev;
      s_prev = s;
    }
  }
};

const SegmentSeries& segment_series() {
  static const SegmentSeries series;
  return series;
}

}  // namespace

double segment_area_of_height(double r, double delta) {
  if (!(delta > 0.0)) return 0.0;
  if (delta >= 2.0 * r) return std::numbers::pi * r * r;
  const double u = delta / r;
  if (u <= kShortSeriesLimit) {
    // The overlaps of a dense packing (u ~ 1e-3 - 1e-2): 8 terms, truncation below 1e-18 of
    // the sum, in Estrin's order (four independent pairs instead of one chain of 16).
    const double* c = segment_series().c;
    const double u2 = u * u, u4 = u2 * u2;
    const double sum = ((c[1] + c[2] * u) + u2 * (c[3] + c[4] * u)) + u4 * ((c[5] + c[6] * u) + u2 * (c[7] + c[8] * u));
    return r * r * std::sqrt(2.0 * u) * u * sum;
  }
  if (u <= kSeriesLimit) {
    const double* c = segment_series().c;
    double sum = c[kSeriesTerms];
    for (int k = kSeriesTerms - 1; k >= 1; --k) sum = sum * u + c[k];
    return r * r * std::sqrt(2.0 * u) * u * sum;
  }
  const double h = r - delta;
  return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
}

double segment_area(double r, double h) {
  if (h >= r) return 0.0;
  if (h <= -r) return std::numbers::pi * r * r;
  return segment_area_of_height(r, r - h);
}

double lens_area(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::fabs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return std::numbers::pi * r * r;
  }
  return lens_area_of_overlap(r1, r2, r1 + r2 - d);
}

double lens_area_of_overlap(double r1, double r2, double xi) {
  if (!(xi > 0.0)) return 0.0;
  const double d = r1 + r2 - xi;
  if (d <= std::fabs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return std::numbers::pi * r * r;
  }
  // The chord sits at distance h1 = (d^2 + r1^2 - r2^2) / (2d) from centre 1; the segments'
  // heights r1 - h1 = xi (d + r2 - r1) / (2d) and r2 - h2 = xi (d + r1 - r2) / (2d) are written
  // without the cancellation of r1 - h1 (they add to xi).
  return segment_area_of_height(r1, xi * (d + r2 - r1) / (2.0 * d)) +
         segment_area_of_height(r2, xi * (d + r1 - r2) / (2.0 * d));
}

namespace {

// The lenses of contacts [0, m) for void_fraction, in one branch-free loop that vectorises:
// where both segments are thin (u <= kSeriesLimit: every contact of the paper's packings)
// the series of segment_area_of_height (8 terms up to kShortSeriesLimit, 16 above) with its
// operations in its order (the same bits); apart pairs 0; flag[p] = 1 where the lens needs
// lens_area_of_overlap instead.
[[gnu::always_inline]] inline void thin_lenses_body(const std::int32_t* __restrict I, const std::int32_t* __restrict J,
                                                    const double* __restrict R, const double* __restrict OV,
                                                    std::size_t m, const double* __restrict c,
                                                    double* __restrict lens, unsigned char* __restrict flag) {
  const double c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4], c5 = c[5], c6 = c[6], c7 = c[7], c8 = c[8];
  double ck[kSeriesTerms + 1];
  for (int k = 0; k <= kSeriesTerms; ++k) ck[k] = c[k];
  for (std::size_t p = 0; p < m; ++p) {
    const double r1 = R[I[p]], r2 = R[J[p]], xi = OV[p];
    const double d = r1 + r2 - xi;
    const double u1 = xi * (d + r2 - r1) / (2.0 * d) / r1;
    const double u2 = xi * (d + r1 - r2) / (2.0 * d) / r2;
    const auto series = [&](double r, double u) {
      const double q2 = u * u, q4 = q2 * q2;
      const double short_sum = ((c1 + c2 * u) + q2 * (c3 + c4 * u)) + q4 * ((c5 + c6 * u) + q2 * (c7 + c8 * u));
      double long_sum = ck[kSeriesTerms];
#pragma GCC unroll 32
      for (int k = kSeriesTerms - 1; k >= 1; --k) long_sum = long_sum * u + ck[k];
      const double sum = u <= kShortSeriesLimit ? short_sum : long_sum;
      return r * r * std::sqrt(2.0 * u) * u * sum;
    };
    // Bitwise & on the comparisons: no short-circuit branch, so the loop vectorises.
    const bool touching = xi > 0.0;
    const bool thin = (u1 > 0.0) & (u2 > 0.0) & (u1 <= kSeriesLimit) & (u2 <= kSeriesLimit);
    const double a = series(r1, u1) + series(r2, u2);
    lens[p] = touching & thin ? a : 0.0;
    flag[p] = touching & !thin;
  }
}

}  // namespace

double void_fraction(const System& s) {
  const Grains& g = s.grains;
  const PairList& pl = s.pairs;
  double covered = 0.0;
  for (double r : g.radius) covered += std::numbers::pi * r * r;
  const std::size_t m = pl.size();
  thread_local std::vector<double> lens;
  thread_local std::vector<unsigned char> flag;
  lens.resize(m);
  flag.resize(m);
  Kernel<&thin_lenses_body>::run(pl.i.data(), pl.j.data(), g.radius.data(), pl.overlap.data(), m, segment_series().c,
                                 lens.data(), flag.data());
  // The few thick lenses by the closed form; then one branch-free sum in pair order (apart
  // pairs subtract +0.0, which changes no bit): the pattern of apart pairs is random, and a
  // branch on it mispredicts once in a few pairs in a sample that follows the step loop.
  for (std::size_t p = 0; p < m; ++p)
    if (flag[p]) lens[p] = lens_area_of_overlap(g.radius[pl.i[p]], g.radius[pl.j[p]], pl.overlap[p]);
  for (std::size_t p = 0; p < m; ++p) covered -= lens[p];
  // The part of a disk beyond a wall lies outside the box.
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (s.wall.overlap_bottom[k] > 0.0) covered -= segment_area_of_height(g.radius[k], s.wall.overlap_bottom[k]);
    if (s.wall.overlap_top[k] > 0.0) covered -= segment_area_of_height(g.radius[k], s.wall.overlap_top[k]);
  }
  return 1.0 - covered / (s.walls.width * s.walls.gap());
}

std::int64_t contacts_in_force(const System& s) {
  return std::count_if(s.pairs.fn.begin(), s.pairs.fn.end(), [](double f) { return f > 0.0; });
}

double coordination(const System& s) {
  const std::size_t n = s.grains.size();
  return n ? 2.0 * static_cast<double>(contacts_in_force(s)) / static_cast<double>(n) : 0.0;
}

double kinetic_energy(const System& s) {
  const Grains& g = s.grains;
  double e = 0.0;
  for (std::size_t k = 0; k < g.size(); ++k)
    e += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k]) +
         0.5 * g.inertia[k] * g.omega[k] * g.omega[k];
  return e;
}

WallLoad wall_load(const System& s) {
  WallLoad l;
  const WallContacts& w = s.wall;
  for (std::size_t k = 0; k < s.grains.size(); ++k) {
    l.bottom += w.fn_bottom[k];
    l.top += w.fn_top[k];
    l.bottom_shear += w.ft_bottom[k];
    l.top_shear += w.ft_top[k];
  }
  return l;
}

double max_relative_overlap(const System& s) {
  const Grains& g = s.grains;
  double worst = 0.0;
  for (std::size_t p = 0; p < s.pairs.size(); ++p) {
    const double r = std::min(g.radius[s.pairs.i[p]], g.radius[s.pairs.j[p]]);
    worst = std::max(worst, s.pairs.overlap[p] / r);
  }
  for (std::size_t k = 0; k < g.size(); ++k)
    worst = std::max({worst, s.wall.overlap_bottom[k] / g.radius[k], s.wall.overlap_top[k] / g.radius[k]});
  return worst;
}

}  // namespace gs
