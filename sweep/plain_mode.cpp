#include "sweep/plain_mode.hpp"

#include "sweep/progress.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {

int run_in_turn(const Design& d, const fs::path& dir, const ExecOptions& opt, const std::vector<std::int64_t>& which) {
  SweepProgress progress(d, dir, opt.results, 1, which);
  int worst = 0;
  for (const std::int64_t i : which) {
    const Point& p = d.points[static_cast<std::size_t>(i)];
    progress.started(p);
    const PointResult r = run_point(d, p, dir, opt);
    progress.finished(p, r);
    worst = worse_exit_code(worst, r.code);
  }
  progress.summary();
  return worst;
}

}  // namespace gs::sweep
