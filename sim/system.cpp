// The system's own upkeep: the wall records and the thread count.
#include "sim/system.hpp"

#include <array>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace gs {

namespace {

// Each field of a wall record beside the per-grain array it mirrors.
struct WallField {
  double WallRecord::*field;
  Column<double>* by_grain;
};
std::array<WallField, 8> wall_fields(System& s) {
  Grains& g = s.grains;
  WallContacts& wc = s.wall;
  return {{{&WallRecord::spring_bottom, &g.wall_spring_bottom},
           {&WallRecord::spring_top, &g.wall_spring_top},
           {&WallRecord::overlap_bottom, &wc.overlap_bottom},
           {&WallRecord::overlap_top, &wc.overlap_top},
           {&WallRecord::fn_bottom, &wc.fn_bottom},
           {&WallRecord::ft_bottom, &wc.ft_bottom},
           {&WallRecord::fn_top, &wc.fn_top},
           {&WallRecord::ft_top, &wc.ft_top}}};
}

}  // namespace

void pack_wall_records(System& s) {
  const Column<std::int32_t>& cand = s.plan.wall_grains;
  Column<WallRecord>& rec = s.wall_records.rec;
  rec.resize(cand.size());
  for (const WallField& f : wall_fields(s))
    for (std::size_t q = 0; q < cand.size(); ++q) rec[q].*f.field = (*f.by_grain)[static_cast<std::size_t>(cand[q])];
  s.wall_records.live = true;
}

void settle_wall_records(System& s) {
  if (!s.wall_records.live) return;
  const Column<std::int32_t>& cand = s.plan.wall_grains;
  const Column<WallRecord>& rec = s.wall_records.rec;
  for (const WallField& f : wall_fields(s))
    for (std::size_t q = 0; q < cand.size(); ++q) (*f.by_grain)[static_cast<std::size_t>(cand[q])] = rec[q].*f.field;
  s.wall_records.live = false;
}

void set_threads(int n) {
#if defined(_OPENMP)
  omp_set_num_threads(n < 1 ? 1 : n);
#else
  (void)n;
#endif
}

int threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

}  // namespace gs
