#pragma once
// The run directory's layout, in one place: the names of its files, the listing of its
// checkpoints, and the lock that lets only one process write it (docs/CHECKPOINT.md):
//
//   RUN/run.toml                  the resolved configuration (its XXH3-64 is the run_id)
//   RUN/journal.jsonl             the append-only event journal
//   RUN/checkpoints/cycle-N.h5    one checkpoint per cycle, N zero-padded to at least 4 digits
//   RUN/writer.lock               held (flock) by the one process writing the run; absent or
//                                 stale when none is
//   RUN/frames/cycle-N.h5         states inside cycle N (output.frames_per_branch), with
//                                 cycle-N.xmf, cycle-N.pvd and cycle-N/*.vtu beside it
//
// The writer (app/runner.cpp), the analyzer, the sweep and the XDMF writer all name files
// through this header; nothing else spells these names. The names inside a checkpoint are
// checkpoints/names.hpp.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gs::ckpt {

inline constexpr const char* kRunConfigFile = "run.toml";
inline constexpr const char* kJournalFile = "journal.jsonl";
inline constexpr const char* kCheckpointsDir = "checkpoints";
inline constexpr const char* kWriterLockFile = "writer.lock";
inline constexpr const char* kFramesDir = "frames";

// The run_id of the run whose resolved configuration (run.toml) is `config_toml`: its XXH3-64
// as 16 lower-case hex digits. Every checkpoint of the run carries it (root attribute run_id),
// which tells checkpoints of different runs apart.
std::string run_id_of(const std::string& config_toml);

// "cycle-0007.h5", "cycle-12345.h5": at least four digits, as many as the number needs.
std::string checkpoint_file_name(std::int64_t cycle);
// The cycle a file name denotes, or nothing: "cycle-" + at least four digits + ".h5" exactly
// (so "cycle-0003.h5.tmp", "cycle-0003.h5.rejected" and "cycle-3.h5" are not checkpoints).
std::optional<std::int64_t> checkpoint_cycle(const std::string& file_name);

// RUN/checkpoints/cycle-N.h5, and "checkpoints/cycle-N.h5" (or "checkpoints/FILE_NAME"), the
// name relative to RUN that events and reports use.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::int64_t cycle);
std::string checkpoint_relative(std::int64_t cycle);
std::string checkpoint_relative(const std::string& file_name);

// RUN/frames/cycle-N.h5: cycle N's frames, named as its checkpoint is (checkpoints/frames.hpp).
std::filesystem::path frames_path(const std::filesystem::path& run_dir, std::int64_t cycle);

struct ListedCheckpoint {
  std::int64_t cycle;
  std::filesystem::path file;
};
// The complete checkpoints of RUN in increasing cycle (a checkpoint is renamed into place
// only once written and sealed, so a listing never sees half a file). Empty if RUN has no
// checkpoints/ directory.
std::vector<ListedCheckpoint> list_checkpoints(const std::filesystem::path& run_dir);

// True when RUN does not exist or holds nothing of a run: at most an empty checkpoints/ and
// a writer.lock (what a run leaves that died before writing run.toml, or is just starting).
bool holds_no_run(const std::filesystem::path& run_dir);

// The writer lock cannot be taken (FILE: what went wrong).
class LockError : public std::runtime_error {
 public:
  LockError(const std::filesystem::path& file, const std::string& what);
};

// Another process holds the lock: `holder` is what it wrote into the lock file ("pid 4242 on
// node17 since 2026-12-17T16:05:11Z").
class RunLocked : public LockError {
 public:
  RunLocked(const std::filesystem::path& file, const std::string& holder);
  std::string holder;
};

// An exclusive advisory lock (flock(2)) on RUN/writer.lock, held for the object's lifetime.
// The kernel drops it when the holder exits in any way (kill -9 included), so a dead writer
// never blocks the next one; the stale file it leaves is taken over. On release the file is
// removed. acquire() never waits: a held lock throws RunLocked at once.
class WriterLock {
 public:
  static WriterLock acquire(const std::filesystem::path& run_dir);
  WriterLock(WriterLock&& other) noexcept;
  WriterLock& operator=(WriterLock&&) = delete;
  WriterLock(const WriterLock&) = delete;
  ~WriterLock();

 private:
  WriterLock(int fd, std::filesystem::path file) : fd_(fd), file_(std::move(file)) {}
  int fd_;
  std::filesystem::path file_;
};

}  // namespace gs::ckpt
