#include "checkpoints/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <thread>

namespace fs = std::filesystem;

namespace gs::ckpt {

std::string run_id_of(const std::string& config_toml) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(config_toml.data(), config_toml.size())));
  return buf;
}

std::string checkpoint_file_name(std::int64_t cycle) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "cycle-%04lld.h5", static_cast<long long>(cycle));
  return buf;
}

std::optional<std::int64_t> checkpoint_cycle(const std::string& name) {
  static constexpr std::size_t kPrefix = 6, kSuffix = 3;  // "cycle-", ".h5"
  if (name.size() < kPrefix + 4 + kSuffix || name.compare(0, kPrefix, "cycle-") != 0 ||
      name.compare(name.size() - kSuffix, kSuffix, ".h5") != 0)
    return std::nullopt;
  const std::string digits = name.substr(kPrefix, name.size() - kPrefix - kSuffix);
  // 18 digits fit an int64 with room; max_cycles is far below.
  if (digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const std::int64_t cycle = std::stoll(digits);
  // One spelling per cycle: "cycle-00012.h5" is not cycle 12's name, which has no extra zero.
  if (checkpoint_file_name(cycle) != name) return std::nullopt;
  return cycle;
}

fs::path checkpoint_path(const fs::path& run_dir, std::int64_t cycle) {
  return run_dir / kCheckpointsDir / checkpoint_file_name(cycle);
}

fs::path frames_path(const fs::path& run_dir, std::int64_t cycle) {
  return run_dir / kFramesDir / checkpoint_file_name(cycle);
}

std::string checkpoint_relative(const std::string& file_name) { return std::string(kCheckpointsDir) + "/" + file_name; }

std::string checkpoint_relative(std::int64_t cycle) { return checkpoint_relative(checkpoint_file_name(cycle)); }

std::vector<ListedCheckpoint> list_checkpoints(const fs::path& run_dir) {
  std::vector<ListedCheckpoint> out;
  std::error_code ec;
  const fs::path dir = run_dir / kCheckpointsDir;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (const auto cycle = checkpoint_cycle(e.path().filename().string())) out.push_back({*cycle, e.path()});
  std::sort(out.begin(), out.end(), [](const ListedCheckpoint& a, const ListedCheckpoint& b) { return a.cycle < b.cycle; });
  return out;
}

bool holds_no_run(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::exists(run_dir, ec)) return true;
  if (!fs::is_directory(run_dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(run_dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n == kWriterLockFile) continue;
    if (n == kCheckpointsDir && fs::is_directory(e.path(), ec) && fs::is_empty(e.path(), ec)) continue;
    return false;
  }
  return true;
}

LockError::LockError(const fs::path& file, const std::string& what) : std::runtime_error(file.string() + ": " + what) {}

namespace {

std::string describe_holder() {
  char host[256] = "?";
  if (gethostname(host, sizeof host) != 0) std::snprintf(host, sizeof host, "?");
  host[sizeof host - 1] = '\0';
  char since[32] = "?";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  if (gmtime_r(&now, &utc)) std::strftime(since, sizeof since, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return "pid " + std::to_string(getpid()) + " on " + host + " since " + since;
}

std::string read_holder(int fd) {
  // The holder writes its line right after taking the lock; a reader that comes in between
  // sees an empty file, so it looks again a few times before giving up.
  for (int attempt = 0; attempt < 20; ++attempt) {
    char buf[512];
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n > 0) {
      std::string s(buf, static_cast<std::size_t>(n));
      while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "unknown (the holder has not written its name)";
}

}  // namespace

RunLocked::RunLocked(const fs::path& file, const std::string& who)
    : LockError(file, "the run is being written by " + who +
                          "; one process writes a run directory at a time: wait for it to end (or stop it) and "
                          "run the command again"),
      holder(who) {}

WriterLock WriterLock::acquire(const fs::path& run_dir) {
  const fs::path file = run_dir / kWriterLockFile;
  // A releasing holder removes the file, so the file opened here may be gone by the time the
  // lock is granted: then the lock is on a dead inode and does not exclude a newcomer. Such a
  // lock is dropped and the fresh file tried again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw LockError(file, std::string("cannot create the writer lock: ") + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const std::string who = read_holder(fd);
        ::close(fd);
        throw RunLocked(file, who);
      }
      ::close(fd);
      throw LockError(file, std::string("cannot lock: ") + std::strerror(err) +
                                " (an NFS mount without locking, 'nolock'? see docs/CHECKPOINT.md)");
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) != 0 || ::stat(file.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
        held.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string line = describe_holder() + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
      const int err = errno;
      ::close(fd);
      throw LockError(file, std::string("cannot write the writer lock: ") + std::strerror(err));
    }
    return WriterLock(fd, file);
  }
  throw LockError(file, "the writer lock keeps being replaced; is another process removing it?");
}

WriterLock::WriterLock(WriterLock&& other) noexcept : fd_(other.fd_), file_(std::move(other.file_)) { other.fd_ = -1; }

WriterLock::~WriterLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that a newcomer either sees it held or finds it gone.
  ::unlink(file_.c_str());
  ::close(fd_);
}

}  // namespace gs::ckpt
