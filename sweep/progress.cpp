#include "sweep/progress.hpp"

#include "app/runner.hpp"
#include "sweep/results.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace gs::sweep {

SweepProgress::SweepProgress(const Design& d, const std::filesystem::path& dir, const std::filesystem::path& results,
                             int workers, const std::vector<std::int64_t>& which)
    : d_(d), results_(results), total_(static_cast<std::int64_t>(which.empty() ? d.points.size() : which.size())),
      workers_(std::max(1, workers)), start_(std::chrono::steady_clock::now()) {
  std::vector<std::int64_t> all = which;
  if (all.empty())
    for (const Point& p : d.points) all.push_back(p.index);
  std::map<std::int64_t, RecordedRun> recorded;
  try {
    recorded = recorded_points(d, dir, results);
  } catch (const std::exception&) {
    // run_point reports it for every point
  }
  for (const std::int64_t i : all) {
    const Point& p = d.points[static_cast<std::size_t>(i)];
    try {
      if (recorded.count(i) || point_status(point_dir(dir, p), p).state == PointState::Finished) ++done_;
    } catch (const std::exception&) {
      // run_point reports it when the point's turn comes
    }
  }
  std::string shape;
  for (const Axis& a : d.axes) shape += std::to_string(a.values.size()) + " " + a.label + " x ";
  shape += std::to_string(d.seeds.size()) + " packings";
  std::printf("sweep %s: %lld points (%s)%s, %lld finished already, into %s\n", d.name.c_str(),
              static_cast<long long>(d.points.size()), shape.c_str(),
              which.empty() ? "" : (", running " + std::to_string(total_) + " of them").c_str(),
              static_cast<long long>(done_), dir.string().c_str());
  std::fflush(stdout);
}

void SweepProgress::started(const Point& p, int worker) {
  (void)p;
  (void)worker;
}

void SweepProgress::finished(const Point& p, const PointResult& r, int worker) {
  std::string what;
  const std::string row = r.row == RowOutcome::Appended       ? "; row appended to " + results_.string()
                          : r.row == RowOutcome::AlreadyThere ? "; its row is in " + results_.string()
                                                              : "";
  if (!r.computed && r.code == 0) {
    what = r.before == PointState::Recorded ? "already finished, skipped (its row is in " + results_.string() + ")"
           : r.row == RowOutcome::Appended  ? "already finished, skipped; analysed" + row
                                            : "already finished, skipped" + row;
  } else if (r.busy) {
    ++busy_;
    what = "being written by another process, skipped";
  } else if (!r.computed) {
    // Counted as done at the start (finished on disk, or in the table), it failed after all:
    // its row could not be written (a table that refuses it, a run that cannot be analysed).
    if (r.before == PointState::Finished || r.before == PointState::Recorded) --done_;
    ++failed_;
    what = "FAILED (exit " + std::to_string(r.code) + ")";
  } else {
    if (r.code == 0 && r.after.state == PointState::Finished) ++done_;
    else if (r.code != 0 || r.after.state == PointState::Failed) ++failed_;
    ++computed_;
    computed_seconds_ += r.seconds;
    what = std::string(r.before == PointState::Absent ? "ran" : "resumed") + " in " + format_duration(r.seconds) +
           ": " + (r.code == 0 ? r.after.finish_reason.empty() ? std::string(state_name(r.after.state)) : r.after.finish_reason
                               : "FAILED (exit " + std::to_string(r.code) + ")") +
           ", " + std::to_string(r.after.cycles) + " cycles" + row;
  }
  const std::int64_t remaining = total_ - done_ - failed_ - busy_;
  std::string eta = "?";
  if (computed_ > 0) eta = format_duration(computed_seconds_ / static_cast<double>(computed_) * static_cast<double>(remaining) / workers_);
  if (remaining == 0) eta = "0s";
  std::printf("[%lld/%lld done%s] point %lld %s%s: %s  ETA %s\n", static_cast<long long>(done_),
              static_cast<long long>(total_), failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "",
              static_cast<long long>(p.index), p.name.c_str(),
              worker >= 0 ? (" (rank " + std::to_string(worker) + ")").c_str() : "", what.c_str(), eta.c_str());
  if (r.code != 0 && !r.message.empty()) std::printf("    %s\n", r.message.c_str());
  std::fflush(stdout);
}

void SweepProgress::summary() {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::printf("sweep %s: %lld/%lld finished, %lld failed; %lld runs computed in %s wall (%s of run time)\n", d_.name.c_str(),
              static_cast<long long>(done_), static_cast<long long>(total_), static_cast<long long>(failed_),
              static_cast<long long>(computed_), format_duration(wall).c_str(), format_duration(computed_seconds_).c_str());
  if (busy_ > 0)
    std::printf("sweep %s: %lld %s being written by another process and not finished here; rerun the sweep once "
                "it has ended\n",
                d_.name.c_str(), static_cast<long long>(busy_), busy_ == 1 ? "point was" : "points were");
  std::fflush(stdout);
}

}  // namespace gs::sweep
