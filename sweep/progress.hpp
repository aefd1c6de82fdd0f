#pragma once
// The sweep's progress lines: one per point started and finished, with points done / total
// and an ETA from the mean wall time of the points computed so far.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep/execute.hpp"

namespace gs::sweep {

class SweepProgress {
 public:
  // Counts the points already finished (in the results table, or finished in DIR);
  // `workers` divides the ETA. `which`: the points this invocation is about (empty: all).
  SweepProgress(const Design& d, const std::filesystem::path& dir, const std::filesystem::path& results, int workers,
                const std::vector<std::int64_t>& which = {});
  void started(const Point& p, int worker = -1);
  void finished(const Point& p, const PointResult& r, int worker = -1);
  void summary();
  std::int64_t failed() const { return failed_; }

 private:
  const Design& d_;
  std::filesystem::path results_;
  std::int64_t total_, done_ = 0, failed_ = 0, busy_ = 0, computed_ = 0;
  double computed_seconds_ = 0;
  int workers_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gs::sweep
