#pragma once
// The one threading primitive of the step loop: a static-schedule parallel loop over
// independent iterations (each iteration writes only its own slots, so any thread count gives
// the same bits). Small loops and one-thread runs stay serial: an OpenMP region costs a few
// microseconds of synchronisation even with one thread, more than a small system's step.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace gs {

// Loops shorter than this run serially (default 1024). Tests lower it to 1 so that small
// systems exercise the threaded path.
inline std::size_t& parallel_min_iterations() {
  static std::size_t n = 1024;
  return n;
}

template <class F>
inline void parallel_for(std::size_t n, F&& body) {
#if defined(_OPENMP)
  if (n >= parallel_min_iterations() && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) body(k);
    return;
  }
#endif
  for (std::size_t k = 0; k < n; ++k) body(k);
}

// Whole tiles of the step plan (system.hpp), `grains` grains in all: threaded, in contiguous
// blocks of tiles per thread, once the system is large enough (parallel_min_iterations).
template <class F>
inline void parallel_tiles(std::size_t tiles, std::size_t grains, F&& body) {
#if defined(_OPENMP)
  if (grains >= parallel_min_iterations() && tiles > 1 && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < tiles; ++t) body(t);
    return;
  }
#endif
  (void)grains;
  for (std::size_t t = 0; t < tiles; ++t) body(t);
}

// Two phases per tile, a(t) then b(t), where b(t) may run once a has run for every tile in
// [first_a[t], t] (first_a[t] <= t), and a(t) touches nothing that b of an earlier tile
// changes. Each thread takes a contiguous block of tiles and runs a(t), b(t) tile by tile
// (the tile's data still in cache), except that b waits for a barrier where first_a[t]
// lies in an earlier thread's block. Serial: a(0), b(0), a(1), b(1), ...
template <class A, class B>
inline void parallel_tile_pipeline(std::size_t tiles, std::size_t grains, std::span<const std::int32_t> first_a,
                                   A&& a, B&& b) {
#if defined(_OPENMP)
  if (grains >= parallel_min_iterations() && tiles > 1 && omp_get_max_threads() > 1) {
#pragma omp parallel
    {
      const auto nt = static_cast<std::size_t>(omp_get_num_threads());
      const auto id = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t b0 = tiles * id / nt, b1 = tiles * (id + 1) / nt;
      for (std::size_t t = b0; t < b1; ++t) {
        a(t);
        if (static_cast<std::size_t>(first_a[t]) >= b0) b(t);
      }
#pragma omp barrier
      for (std::size_t t = b0; t < b1; ++t)
        if (static_cast<std::size_t>(first_a[t]) < b0) b(t);
    }
    return;
  }
#endif
  (void)grains;
  (void)first_a;
  for (std::size_t t = 0; t < tiles; ++t) {
    a(t);
    b(t);
  }
}

}  // namespace gs
