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

}  // namespace gs
