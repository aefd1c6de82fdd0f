#include "app/runner.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <iostream>
#include <sstream>
#include <system_error>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/fault.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/persist.hpp"
#include "checkpoints/run_directory.hpp"
#include "gs/version.hpp"
#include "sim/generate.hpp"
#include "app/host.hpp"
#include "sim/kernel.hpp"
#include "sim/measure.hpp"
#include "app/packing_file.hpp"
#include "app/packing_input.hpp"
#include "sim/protocol.hpp"
#include "app/snapshot.hpp"
#include "sim/verlet.hpp"
#include "sim/neighbors.hpp"
#include "app/frames.hpp"
#include "checkpoints/frames.hpp"
#include "checkpoints/vtk.hpp"

namespace fs = std::filesystem;

namespace gs {

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError(file.string() + ": cannot read (is this a run directory?)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Renames a rejected checkpoint (and its XDMF sidecar) to NAME.rejected[.N], free names only.
fs::path set_aside(const fs::path& file) {
  fs::path target;
  for (int k = 0;; ++k) {
    target = file.string() + ".rejected" + (k ? "." + std::to_string(k) : std::string());
    if (!fs::exists(target)) break;
  }
  std::error_code ec;
  fs::rename(file, target, ec);
  fs::path xmf = file;
  xmf.replace_extension(".xmf");
  if (fs::exists(xmf)) fs::rename(xmf, target.string() + ".xmf", ec);
  return target;
}

// Progress: an updating bar on a TTY, one plain line per boundary otherwise.
class ProgressView {
 public:
  ProgressView(bool enabled, std::int64_t max_cycles)
      : tty_(enabled && isatty(STDERR_FILENO)), enabled_(enabled), max_cycles_(max_cycles),
        start_(std::chrono::steady_clock::now()) {}

  void update(const Progress& p, std::int64_t start_step) {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (p.phase != phase_) {
      phase_ = p.phase;
      phase_start_ = now;
    }
    const double in_phase = std::chrono::duration<double>(now - phase_start_).count();
    const double done_steps = static_cast<double>(p.step - start_step);
    std::string eta = "?";
    if (p.cycle == 0 && p.fraction > 0.01) {
      eta = format_duration(in_phase * (1.0 - p.fraction) / p.fraction) + " (" + phase_name(p.phase) + ")";
    } else if (p.cycle > 0 && done_steps > 0) {
      // Remaining work up to max cycles (an upper bound: the limit cycle may come earlier).
      const double remaining_cycles = static_cast<double>(max_cycles_ - p.cycle) + (1.0 - p.fraction);
      eta = "<" + format_duration(remaining_cycles * steps_per_cycle_ * elapsed / done_steps);
    }
    const int width = 24;
    const int fill = static_cast<int>(std::clamp(p.fraction, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r\033[Kcycle %lld/%lld %-10s [%s%s] eps=%.4f sigma_yy=%.3e Pa  %.0f steps/s  ETA %s",
                 static_cast<long long>(p.cycle), static_cast<long long>(max_cycles_), phase_name(p.phase),
                 std::string(fill, '#').c_str(), std::string(width - fill, '.').c_str(), p.eps_yy, p.sigma_yy,
                 elapsed > 0 ? done_steps / elapsed : 0.0, eta.c_str());
    std::fflush(stderr);
  }
  void line(const std::string& text) {
    if (!enabled_) return;
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stdout, "%s\n", text.c_str());
    std::fflush(stdout);
  }
  void set_steps_per_cycle(double n) { steps_per_cycle_ = n; }

 private:
  bool tty_, enabled_;
  std::int64_t max_cycles_;
  double steps_per_cycle_ = 0;
  std::chrono::steady_clock::time_point start_, last_{}, phase_start_{};
  Phase phase_ = Phase::Finished;
};

double number(const ckpt::Event& e, const char* key) {
  const ckpt::EventValue* v = e.find(key);
  if (!v) return NAN;
  if (auto d = std::get_if<double>(v)) return *d;
  if (auto i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  return NAN;
}

// Drives protocol and system between boundaries and persists each boundary.
class Driver {
 public:
  Driver(const Config& cfg, const fs::path& dir, const RunInfo& info, const RunOptions& opt)
      : cfg_(cfg), dir_(dir), info_(info), opt_(opt), journal_(dir / ckpt::kJournalFile),
        view_(opt.progress, cfg.loading.max_cycles) {}

  ckpt::Journal& journal() { return journal_; }
  ProgressView& view() { return view_; }

  int loop(System& s, Protocol& proto) {
    const std::int64_t start_step = s.step;
    const auto loop_start = std::chrono::steady_clock::now();
    cpu_start_ = process_cpu_seconds();
    const auto progress = [&](const Progress& p) {
      view_.update(p, start_step);
      if (opt_.on_progress) opt_.on_progress({phase_name(p.phase), p.cycle, p.step, p.eps_yy, p.sigma_yy, p.fraction});
      poll();
      if (p.frame >= 0) write_frame(s, proto, p);
      if (opt_.stop_requested && opt_.stop_requested->load()) throw StopRequested{s.step};
    };
    try {
      while (!proto.finished()) {
        // ETA: the last cycle's length once one exists (the inertial rate control makes it
        // shorter than two constant-rate branches).
        view_.set_steps_per_cycle(last_cycle_steps_ > 0 ? last_cycle_steps_
                                                        : 2.0 * static_cast<double>(proto.state().branch_steps));
        BoundaryReport r = proto.advance(s, progress);
        // The previous checkpoint's events go first: the journal stays in protocol order.
        if (const int rc = settle(); rc != 0) return rc;
        if (r.kind == Boundary::CycleCompleted)
          for (const auto& e : r.events)
            if (e.type == "cycle_completed") last_cycle_steps_ = number(e, "steps");
        if (r.kind == Boundary::CyclePeak) {
          for (auto& e : r.events) journal_.append(e);
          continue;
        }
        // A checkpoint boundary: the neighbour list is rebuilt here in every run, so a resumed
        // run continues from exactly the list an uninterrupted one has.
        build_neighbors(s);
        const std::int64_t cycle = proto.state().cycle;
        const bool finished = r.finished;
        const bool stop = opt_.stop_after_cycle >= 0 && cycle >= opt_.stop_after_cycle;
        const std::string name = ckpt::checkpoint_file_name(cycle);
        const auto persist0 = std::chrono::steady_clock::now();
        proto.state().rng_state = rng_state_;
        start_checkpoint(make_checkpoint(s, proto.state(), proto.record(), info_), std::move(r), name, cycle, s.step);
        persist_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - persist0).count();
        if (finished) {
          if (const int rc = settle(); rc != 0) return rc;
          ckpt::Event fin = make_event("run_finished");
          fin.with("reason", proto.state().finish_reason).with("cycles", cycle).with("step", s.step)
              .with("checkpoint", ckpt::checkpoint_relative(name));
          with_timing(fin, proto, loop_start);
          journal_.append(fin);
          view_.line("finished: " + proto.state().finish_reason + " after cycle " + std::to_string(cycle) +
                     "; checkpoints in " + (dir_ / ckpt::kCheckpointsDir).string());
          return 0;
        }
        if (stop) {
          if (const int rc = settle(); rc != 0) return rc;
          ckpt::Event stop_event = make_event("run_stopped");
          stop_event.with("reason", std::string("--max-cycles")).with("cycle", cycle).with("step", s.step);
          with_timing(stop_event, proto, loop_start);
          journal_.append(stop_event);
          view_.line("stopped after cycle " + std::to_string(cycle) + " (--max-cycles); continue with: granular-sim resume " +
                     dir_.string());
          return 0;
        }
        proto.record() = CycleRecord{};
      }
    } catch (const PendingWriteFailed&) {
      return settle();  // the storage failure: run_failed, exit code 1
    } catch (const ckpt::FramesError& e) {
      // Frames are output, but a run asked for them: it ends as a failed checkpoint write
      // does (exit 1), the checkpoints before it kept, and resume reruns the cycle.
      if (const int rc = settle(); rc != 0) return rc;
      return storage_failure(s.step, e.what());
    } catch (const StopRequested& r) {
      // A clean stop at a sample: the checkpoint on its way is finished and journaled first,
      // then the stop names the checkpoint that resume continues from.
      if (const int rc = settle(); rc != 0) return rc;
      ckpt::Event stop_event = make_event("run_stopped");
      stop_event.with("reason", std::string("interrupted")).with("cycle", last_cycle_).with("step", r.step)
          .with("checkpoint", last_checkpoint_);
      with_timing(stop_event, proto, loop_start);
      journal_.append(stop_event);
      view_.line("interrupted at step " + std::to_string(r.step) + "; continue from " + last_checkpoint_ +
                 " with: granular-sim resume " + dir_.string());
      return kRunInterrupted;
    } catch (const NumericalFailure& f) {
      if (const int rc = settle(); rc != 0) {  // the last good checkpoint is journaled first
        std::cerr << "granular-sim: the run had also failed at step " << f.step << ": " << f.what() << "\n";
        return rc;
      }
      ckpt::Event e = make_event("run_failed");
      e.with("step", f.step).with("reason", std::string(f.what()));
      journal_.append(e);
      std::cerr << "granular-sim: run failed at step " << f.step << ": " << f.what()
                << "\n  the last good checkpoint is kept in " << (dir_ / ckpt::kCheckpointsDir).string() << "\n";
      return 1;
    }
    return settle();
  }

  void set_rng_state(std::string s) { rng_state_ = std::move(s); }
  // The checkpoint a resume of this run would start from (none: "none", -1).
  void set_last_checkpoint(std::int64_t cycle, std::string name) {
    last_cycle_ = cycle;
    last_checkpoint_ = std::move(name);
  }

 private:
  // A checkpoint on its way to disk. The boundary's state is copied into a Checkpoint (the
  // run waits only for this copy), and a second thread writes it, fsyncs it, reads it back and
  // writes its XDMF sidecar while the run goes on; its events are journaled once that is done
  // (poll, from the next sample on) or before the journal takes any later event (settle).
  // That keeps the contract: a checkpoint's event is journaled only once the file is durable
  // and verified, and every later event comes after it. A crash in between leaves a verified
  // file without its event, which resume adopts (checkpoint_adopted), or a PATH.tmp, which it
  // ignores. Only that thread calls HDF5 while a checkpoint is pending (Debian's serial HDF5
  // is not built thread-safe); the run's own thread does not call it between boundaries.
  struct Outcome {
    ckpt::WriteReceipt receipt;
    std::string error;  // empty on success
  };
  struct Pending {
    BoundaryReport report;
    std::string name;
    fs::path file;
    std::int64_t cycle = 0;
    std::int64_t step = 0;
    std::future<Outcome> future;
    std::optional<Outcome> outcome;  // once collected
  };

  void start_checkpoint(ckpt::Checkpoint c, BoundaryReport r, const std::string& name, std::int64_t cycle,
                        std::int64_t step) {
    pending_.emplace();
    pending_->report = std::move(r);
    pending_->name = name;
    pending_->file = dir_ / ckpt::kCheckpointsDir / name;
    pending_->cycle = cycle;
    pending_->step = step;
    // Shared, so that this thread still holds the state if no writer thread can be started.
    auto state = std::make_shared<ckpt::Checkpoint>(std::move(c));
    auto work = [file = pending_->file, state, frames = std::move(finished_frames_), vtk_on = cfg_.output.checkpoint_vtk] {
      if (frames) {
        try {
          frames->wait();
        } catch (const ckpt::FramesError& e) {
          return Outcome{{}, std::string("the cycle's frames were not written: ") + e.what()};
        }
      }
      try {
        // The VTK sidecar (output.checkpoint_vtk) is rendered before the checkpoint moves to
        // its writer and written once the checkpoint is durable and verified, as the XDMF
        // sidecar is.
        std::vector<std::pair<std::filesystem::path, std::string>> vtk;
        if (vtk_on) vtk = ckpt::checkpoint_vtk(*state, file);
        Outcome o;
        {
          // One thread calls HDF5 at a time: the next cycle's frames may be on their way.
          const std::lock_guard<std::mutex> hdf5(ckpt::hdf5_mutex());
          o.receipt = ckpt::write_verified(std::move(*state), file);
        }
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& [path, bytes] : vtk) ckpt::write_text_durably(path, bytes);
        o.receipt.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return o;
      } catch (const std::exception& err) {
        return Outcome{{}, err.what()};
      }
    };
    try {
      pending_->future = std::async(std::launch::async, work);
    } catch (const std::system_error&) {
      // No thread to be had (a process limit): write here and now, as before the writer thread.
      pending_->outcome = work();
    }
  }

  // Frame p.frame of the cycle under way, at the sample just taken: copied here, written by
  // the frames' own thread (checkpoints/frames.hpp) while the run goes on.
  void write_frame(const System& s, Protocol& proto, const Progress& p) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t per_branch = cfg_.output.frames_per_branch;
    if (p.frame == 0 || !frames_ || frames_->cycle() != p.cycle)
      frames_ = std::make_shared<ckpt::FramesWriter>(
          dir_, ckpt::FramesInfo{std::string(kProducer), info_.run_id, p.cycle, per_branch}, &ckpt::hdf5_mutex());
    frames_->add(capture_frame(s, proto.record().samples.back(), p.phase, p.frame));
    if (p.frame == 2 * per_branch - 1) {
      // The cycle's checkpoint waits for these frames (start_checkpoint): once it exists, a
      // resume never reruns the cycle, so its frames must be complete first.
      frames_->finish();
      finished_frames_ = std::move(frames_);
    }
    frames_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // A pending write that failed, seen by poll() in the middle of the protocol's advance: the
  // run stops there rather than computing to its next boundary for nothing.
  struct PendingWriteFailed {};
  // RunOptions::stop_requested, seen at the sample of time step `step`.
  struct StopRequested {
    std::int64_t step;
  };

  // Called with every sample's progress: journals the pending checkpoint as soon as its writer
  // is done, so that its line appears when the file is safe, not at the next boundary. A failed
  // write unwinds the protocol's advance (PendingWriteFailed), and loop() ends the run.
  void poll() {
    if (!pending_) return;
    if (!pending_->outcome) {
      if (pending_->future.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      pending_->outcome = pending_->future.get();
    }
    if (!pending_->outcome->error.empty()) throw PendingWriteFailed{};
    settle();
  }

  // Waits for the pending checkpoint, if any, and journals its boundary's events. Returns the
  // exit code of a storage failure (1), else 0.
  int settle() {
    if (!pending_) return 0;
    const auto t0 = std::chrono::steady_clock::now();
    Pending p = std::move(*pending_);
    pending_.reset();
    const Outcome o = p.outcome ? std::move(*p.outcome) : p.future.get();  // outcome: poll's or the fallback's
    if (!o.error.empty())
      return storage_failure(p.step, "cannot write checkpoint " + p.file.string() + ": " + o.error);
    background_seconds_ += o.receipt.seconds;
    if (ckpt::fault_point("checkpoint.renamed")) ckpt::die();
    ckpt::Event& main_event = boundary_event(p.report);
    main_event.with("checkpoint", ckpt::checkpoint_relative(p.name)).with("digest", o.receipt.digest)
        .with("write_seconds", o.receipt.write_seconds).with("bytes", o.receipt.bytes);
    for (auto& e : p.report.events) journal_.append(e);
    set_last_checkpoint(p.cycle, ckpt::checkpoint_relative(p.name));
    persist_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report(p.report.kind, main_event, p.name);
    return 0;
  }

  // Where this process's time went (informational, like wall_time: never in a checkpoint):
  // the whole loop, the samples (stress, porosity, Z, energy), the run's own time at its
  // checkpoint boundaries (copying the state, waiting for the writer, the journal), and the
  // writer thread's time (write, fsync, read-back, XDMF), which overlaps the run.
  void with_timing(ckpt::Event& e, const Protocol& proto, std::chrono::steady_clock::time_point start) const {
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    e.with("seconds", total)
        .with("sampling_seconds", proto.sampling_seconds())
        .with("checkpoint_seconds", persist_seconds_)
        .with("checkpoint_thread_seconds", background_seconds_)
        .with("overhead_fraction", total > 0 ? (proto.sampling_seconds() + persist_seconds_) / total : 0.0)
        .with("cpu_seconds", process_cpu_seconds() - cpu_start_);
    if (cfg_.output.frames_per_branch > 0) e.with("frames_seconds", frames_seconds_);
  }

  // CPU time of every thread of the process: the step loop's, the checkpoint writer's. A
  // sweep worker runs its points one after the other, so the difference over one run's loop
  // is that run's.
  static double process_cpu_seconds() {
    timespec t{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  // A checkpoint that cannot be written (disk full, read-only directory) ends the run with
  // exit code 1; the previous checkpoint and the journal stay valid, so the run can resume.
  int storage_failure(std::int64_t step, const std::string& what) {
    try {
      ckpt::Event e = make_event("run_failed");
      e.with("step", step).with("reason", what);
      journal_.append(e);
    } catch (const std::exception&) {
      // The journal may sit on the same full disk: the message below still tells the user.
    }
    std::cerr << "granular-sim: run failed: " << what << "\n  the last good checkpoint is kept in "
              << (dir_ / ckpt::kCheckpointsDir).string() << "; free space and run 'granular-sim resume " << dir_.string()
              << "'\n";
    return 1;
  }

  // The event of a checkpoint boundary that names its checkpoint.
  static ckpt::Event& boundary_event(BoundaryReport& r) {
    for (auto& e : r.events)
      if (e.type == "compaction_done" || e.type == "cycle_completed") return e;
    throw std::logic_error("boundary without compaction_done or cycle_completed event");
  }

  void report(Boundary kind, const ckpt::Event& e, const std::string& name) {
    if (kind == Boundary::CompactionDone) {
      const ckpt::Event& d = e;
      char buf[256];
      std::snprintf(buf, sizeof buf, "compaction done: porosity %.4f, Z %.2f, H0 %.4f m, wall speed %.3g m/s, %lld steps/branch  -> %s",
                    number(d, "porosity"), number(d, "coordination"), number(d, "height0"), number(d, "wall_speed"),
                    static_cast<long long>(number(d, "branch_steps")), name.c_str());
      view_.line(buf);
      view_.line("cycle  sigma_yy_peak[Pa]  loop_distance  loop_area[J/m3]  residual_porosity  I_peak     checkpoint");
      return;
    }
    // A value that does not exist (the first cycle's loop distance) prints as "-".
    const auto cell = [&](const char* key, int width, const char* format) {
      const double v = number(e, key);
      char text[64];
      if (std::isnan(v)) std::snprintf(text, sizeof text, "%*s", width, "-");
      else std::snprintf(text, sizeof text, format, width, v);
      return std::string(text);
    };
    char buf[256];
    std::snprintf(buf, sizeof buf, "%5lld  %s  %s  %s  %s  %s  %s", static_cast<long long>(number(e, "cycle")),
                  cell("sigma_yy_peak", 17, "%*.5e").c_str(), cell("loop_distance", 13, "%*.3e").c_str(),
                  cell("loop_area", 15, "%*.5e").c_str(), cell("residual_porosity", 17, "%*.4f").c_str(),
                  cell("inertial_number_peak", 9, "%*.2e").c_str(), name.c_str());
    view_.line(buf);
  }

  const Config& cfg_;
  fs::path dir_;
  RunInfo info_;
  RunOptions opt_;
  ckpt::Journal journal_;
  ProgressView view_;
  double last_cycle_steps_ = 0;  // steps of the last completed cycle (ETA)
  double persist_seconds_ = 0;     // the run's time at checkpoint boundaries, this process
  double background_seconds_ = 0;  // the writer thread's time, overlapping the run
  double cpu_start_ = 0;           // process CPU seconds when this process's loop began
  // The frames of the cycle under way, if any (output.frames_per_branch), and those of the
  // cycle just ended until its checkpoint's writer takes them over.
  std::shared_ptr<ckpt::FramesWriter> frames_, finished_frames_;
  double frames_seconds_ = 0;  // the run's time writing frames, this process
  std::optional<Pending> pending_;  // the checkpoint being written, if any
  std::string rng_state_;
  std::int64_t last_cycle_ = -1;             // the last checkpoint journaled, for a stop
  std::string last_checkpoint_ = "none";
};

// A crash between writing a checkpoint and journaling it leaves a checkpoint the journal does
// not name. On resume the journal gets what it missed, marked as recovered: the checkpoint's
// adoption and, for a finished run, its end.
struct JournalRecord {
  bool named = false;     // an event closes checkpoint `name`
  bool finished = false;  // a run_finished event
};
JournalRecord journal_record(const fs::path& journal, const std::string& name) {
  JournalRecord j;
  for (const auto& e : ckpt::read_journal(journal).events) {
    const ckpt::EventValue* cp = e.find("checkpoint");
    if ((e.type == "compaction_done" || e.type == "cycle_completed") && cp && *cp == ckpt::EventValue(name)) j.named = true;
    if (e.type == "run_finished") j.finished = true;
  }
  return j;
}

void complete_journal(ckpt::Journal& journal, const std::string& name, const fs::path& file, const Restored& r) {
  const auto [named, finished] = journal_record(journal.path(), name);
  if (!named) {
    ckpt::Event a = make_event("checkpoint_adopted");
    a.with("checkpoint", name).with("cycle", r.protocol.cycle).with("step", r.system.step)
        .with("digest", std::get<std::string>(ckpt::read(file).root.at(ckpt::names::root::state_digest)))
        .with("note", std::string("written before a crash that lost its journal event"));
    journal.append(a);
  }
  if (r.protocol.phase == Phase::Finished && !finished) {
    ckpt::Event f = make_event("run_finished");
    f.with("reason", r.protocol.finish_reason).with("cycles", r.protocol.cycle).with("step", r.system.step)
        .with("checkpoint", name).with("recovered", true);
    journal.append(f);
  }
}

Packing initial_packing(const Config& cfg, Rng& rng, std::string& source) {
  const std::string& file = cfg.packing.file;
  if (file.empty()) {
    source = "random";
    return random_packing(cfg, rng);
  }
  source = file;
  return read_packing_file(cfg);
}

System start_system(const Config& cfg, Packing p) {
  const double r_min = *std::min_element(p.grains.radius.begin(), p.grains.radius.end());
  const double r_max = *std::max_element(p.grains.radius.begin(), p.grains.radius.end());
  sort_spatially(p.grains, p.walls, 2.0 * r_max);
  System s = make_system(make_model(cfg, r_min), std::move(p.grains), p.walls);
  s.mu = cfg.compaction.friction;
  return s;
}

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

ckpt::WriterLock lock_run_directory(const fs::path& run_dir) {
  try {
    return ckpt::WriterLock::acquire(run_dir);
  } catch (const ckpt::RunLocked& e) {
    throw RunBusy(e.what());
  } catch (const ckpt::LockError& e) {
    throw UsageError(e.what());
  }
}

namespace {

// Past a file-size limit (ulimit -f) a write should fail with EFBIG and take the ordinary
// failure path (exit 1, last checkpoint kept) instead of SIGXFSZ killing the process.
void ignore_file_size_signal() { std::signal(SIGXFSZ, SIG_IGN); }

// A second `run`, `resume` or sweep worker on a run directory is refused here.
std::optional<ckpt::WriterLock> take_writer_lock(const fs::path& run_dir, const RunOptions& opt) {
  if (opt.writer_lock_held) return std::nullopt;
  return lock_run_directory(run_dir);
}

}  // namespace

int run_new(const Config& cfg, const fs::path& run_dir, const RunOptions& opt) {
  ignore_file_size_signal();
  const auto refuse_existing = [&] {
    if (!ckpt::holds_no_run(run_dir))
      throw UsageError(run_dir.string() + ": exists and is not empty; choose a new --out or continue it with "
                       "'granular-sim resume " + run_dir.string() + "'");
  };
  refuse_existing();
  set_threads(opt.threads);
  // Generate before touching the disk, so a packing that cannot be made leaves nothing behind.
  Rng rng(cfg.packing.seed);
  std::string source;
  Packing packing = initial_packing(cfg, rng, source);

  fs::create_directories(run_dir / ckpt::kCheckpointsDir);
  const std::optional<ckpt::WriterLock> lock = take_writer_lock(run_dir, opt);
  refuse_existing();  // another `run --out` may have begun here between the first look and the lock
  const std::string toml = to_toml(cfg);
  ckpt::write_text_durably(run_dir / ckpt::kRunConfigFile, toml);
  const RunInfo info{toml, run_id_of(toml)};
  Driver driver(cfg, run_dir, info, opt);
  ckpt::Event started = make_event("run_started");
  started.with("producer", std::string(kProducer)).with("run_id", info.run_id).with("threads", static_cast<std::int64_t>(threads()))
      .with("kernel_variant", std::string(kernel_variant())).with("cpu", cpu_model()).with("config", to_json(cfg));
  driver.journal().append(started);

  System s = start_system(cfg, std::move(packing));
  driver.set_rng_state(rng.state());
  ckpt::Event gen = make_event("packing_generated");
  gen.with("source", source).with("grains", static_cast<std::int64_t>(s.grains.size())).with("porosity", porosity(s))
      .with("smallest_radius", *std::min_element(s.grains.radius.begin(), s.grains.radius.end()))
      .with("dt", s.model.dt).with("damping_ratio", s.model.zeta);
  driver.journal().append(gen);
  char buf[200];
  std::snprintf(buf, sizeof buf, "run %s: %zu grains (%s), porosity %.3f, dt %.3e s", run_dir.c_str(), s.grains.size(),
                source.c_str(), porosity(s), s.model.dt);
  driver.view().line(buf);
  Protocol proto(cfg, s);
  return driver.loop(s, proto);
}

int resume_run(const fs::path& run_dir, const RunOptions& opt) {
  ignore_file_size_signal();
  const fs::path toml_file = run_dir / ckpt::kRunConfigFile;
  const std::string toml = read_text(toml_file);
  const Config cfg = parse_config(toml, toml_file.string());
  const RunInfo info{toml, run_id_of(toml)};
  const std::optional<ckpt::WriterLock> lock = take_writer_lock(run_dir, opt);
  set_threads(opt.threads);
  Driver driver(cfg, run_dir, info, opt);

  // The newest checkpoint that reads, verifies and belongs to this run; skipped ones are
  // journaled with the reason and kept (renamed) as evidence.
  const std::vector<ckpt::ListedCheckpoint> found = ckpt::list_checkpoints(run_dir);
  std::optional<Restored> restored;
  fs::path from;
  for (auto newest = found.rbegin(); newest != found.rend(); ++newest) {
    const fs::path& file = newest->file;
    try {
      ckpt::Checkpoint c = ckpt::read(file);
      const auto id = c.root.find(ckpt::names::root::run_id);
      const std::string* run_id = id == c.root.end() ? nullptr : std::get_if<std::string>(&id->second);
      if (!run_id || *run_id != info.run_id)
        throw ckpt::CheckpointError(file.string(), "/run_id", "belongs to another run (run_id differs from run.toml's)");
      restored = restore(std::move(c), cfg, file.string());
      from = file;
      break;
    } catch (const ckpt::CheckpointError& err) {
      // Keep the evidence: the file is renamed, never overwritten by the cycle run again.
      const fs::path kept = set_aside(file);
      ckpt::Event skip = make_event("checkpoint_skipped");
      skip.with("checkpoint", ckpt::checkpoint_relative(file.filename().string())).with("reason", std::string(err.what()))
          .with("kept_as", ckpt::checkpoint_relative(kept.filename().string()));
      driver.journal().append(skip);
      std::cerr << "granular-sim: skipping " << file.string() << ": " << err.what() << " (kept as "
                << kept.filename().string() << ")\n";
    }
  }
  if (restored) {
    Restored& r = *restored;
    const std::string name = ckpt::checkpoint_relative(from.filename().string());
    // A finished run whose journal says so is left as it is: resuming it again writes nothing.
    if (r.protocol.phase == Phase::Finished) {
      const JournalRecord j = journal_record(driver.journal().path(), name);
      if (j.named && j.finished) {
        driver.view().line("run already finished (" + r.protocol.finish_reason + ") at cycle " +
                           std::to_string(r.protocol.cycle) + ": nothing to do");
        return 0;
      }
    }
    ckpt::Event e = make_event("run_resumed");
    e.with("checkpoint", name).with("cycle", r.protocol.cycle)
        .with("step", r.system.step).with("threads", static_cast<std::int64_t>(threads()))
        .with("kernel_variant", std::string(kernel_variant()));
    driver.journal().append(e);
    complete_journal(driver.journal(), name, from, r);
    if (r.protocol.phase == Phase::Finished) {
      driver.view().line("run already finished (" + r.protocol.finish_reason + ") at cycle " + std::to_string(r.protocol.cycle));
      return 0;
    }
    driver.view().line("resumed " + run_dir.string() + " from " + from.filename().string());
    driver.set_rng_state(r.protocol.rng_state);
    driver.set_last_checkpoint(r.protocol.cycle, name);
    Protocol proto(cfg, r.protocol);
    return driver.loop(r.system, proto);
  }
  // No usable checkpoint: the run died before compaction ended; start it again from the
  // configuration (generation is deterministic, so this is the same run).
  ckpt::Event e = make_event("run_resumed");
  e.with("checkpoint", std::string("none")).with("cycle", static_cast<std::int64_t>(-1)).with("step", static_cast<std::int64_t>(0));
  driver.journal().append(e);
  Rng rng(cfg.packing.seed);
  std::string source;
  System s = start_system(cfg, initial_packing(cfg, rng, source));
  driver.set_rng_state(rng.state());
  Protocol proto(cfg, s);
  return driver.loop(s, proto);
}

}  // namespace gs
