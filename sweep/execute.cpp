#include "sweep/execute.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include "analyzer/analyze.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/run_directory.hpp"
#include "sim/generate.hpp"
#include "app/runner.hpp"
#include "sweep/results.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {

const char* state_name(PointState s) {
  switch (s) {
    case PointState::Absent: return "absent";
    case PointState::Partial: return "partial";
    case PointState::Finished: return "finished";
    case PointState::Failed: return "failed";
    case PointState::Recorded: return "finished (table)";
  }
  return "?";
}

PointStatus point_status(const fs::path& run_dir, const Point& p) {
  PointStatus st;
  std::error_code ec;
  // Nothing yet, or a run that died (or is starting) before writing run.toml.
  if (ckpt::holds_no_run(run_dir)) return st;
  if (!fs::is_directory(run_dir, ec)) throw SweepError(run_dir.string() + ": exists and is not a run directory");
  const fs::path toml = run_dir / ckpt::kRunConfigFile;
  if (!fs::exists(toml, ec))
    throw SweepError(run_dir.string() + ": not a run directory (no run.toml) but not empty; move it away");
  {
    std::ifstream in(toml, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    const Config on_disk = parse_config(os.str(), toml.string());
    if (!(on_disk == p.config))
      throw SweepError(toml.string() + ": this run's configuration is not point " + std::to_string(p.index) + " (" +
                       p.name + ") of the sweep; the directory belongs to another design: choose a new --out");
  }
  st.state = PointState::Partial;
  const fs::path journal = run_dir / ckpt::kJournalFile;
  if (!fs::exists(journal, ec)) return st;
  bool failed_last = false;
  for (const ckpt::Event& e : ckpt::read_journal(journal).events) {
    if (e.type == "cycle_completed" || e.type == "checkpoint_adopted") ++st.cycles;
    if (e.type == "run_finished") {
      st.state = PointState::Finished;
      if (const auto* r = e.find("reason"))
        if (const auto* s = std::get_if<std::string>(r)) st.finish_reason = *s;
    }
    if (e.type == "run_failed") failed_last = true;
    if (e.type == "run_resumed" || e.type == "cycle_completed") failed_last = false;
  }
  if (st.state != PointState::Finished && failed_last) st.state = PointState::Failed;
  return st;
}

namespace {

// Runs or resumes the point's run (its journal records the computation's CPU and wall time).
int compute(const Point& p, const fs::path& run, PointState before, const ExecOptions& opt) {
  RunOptions ro;
  ro.threads = opt.threads;
  ro.progress = opt.verbose;
  ro.writer_lock_held = true;
  if (before != PointState::Absent) return resume_run(run, ro);
  fs::create_directories(run.parent_path());
  return run_new(p.config, run, ro);
}

}  // namespace

PointResult run_point(const Design& d, const Point& p, const fs::path& dir, const ExecOptions& opt) {
  PointResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path run = point_dir(dir, p);
  try {
    // The table first: a recorded point is finished even when its run directory is gone.
    const auto recorded = recorded_points(d, dir, opt.results);
    if (const auto it = recorded.find(p.index); it != recorded.end()) {
      r.before = r.after.state = PointState::Recorded;
      r.after.cycles = it->second.cycles;
      r.after.finish_reason = it->second.finish_reason;
      return r;
    }
    // One writer per point: its run directory's lock is held from the look at its state to
    // its row, so a point another process is computing is skipped (RunBusy), never run twice.
    fs::create_directories(run);
    const ckpt::WriterLock lock = lock_run_directory(run);
    const PointStatus before = point_status(run, p);
    r.before = before.state;
    r.after = before;
    if (before.state != PointState::Finished) {
      r.computed = true;
      r.code = compute(p, run, before.state, opt);
      r.after = point_status(run, p);
      if (r.code != 0) r.message = "the run failed (journal: " + (run / ckpt::kJournalFile).string() + ")";
    }
    if (r.code == 0 && r.after.state == PointState::Finished)
      r.row = record_run(d, p, dir, opt.results) == analysis::Appended::Added ? RowOutcome::Appended
                                                                             : RowOutcome::AlreadyThere;
  } catch (const ConfigError& e) {
    r.code = 2, r.message = e.what();
  } catch (const PackingError& e) {
    r.code = 2, r.message = e.what();
  } catch (const RunBusy& e) {
    r.code = 2, r.busy = true, r.computed = false, r.message = e.what();
  } catch (const UsageError& e) {
    r.code = 2, r.message = e.what();
  } catch (const SweepError& e) {
    r.code = 2, r.message = e.what();
  } catch (const ckpt::CheckpointError& e) {
    r.code = 2, r.message = e.what();
  } catch (const analysis::BadInput& e) {
    r.code = 2, r.message = e.what();
  } catch (const std::exception& e) {
    r.code = 1, r.message = e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gs::sweep
