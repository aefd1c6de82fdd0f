#pragma once
// The one threading primitive of the step loop: a static-schedule parallel loop over
// independent iterations (each iteration writes only its own slots, so any thread count gives
// the same bits). Small loops and one-thread runs stay serial: an OpenMP region costs a few
// microseconds of synchronisation even with one thread, more than a small system's step.
#include <cstddef>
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

}  // namespace gs
