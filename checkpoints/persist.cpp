#include "checkpoints/persist.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "checkpoints/durable.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/xdmf.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

// Atomic replacement, as for the checkpoint: tmp, fsync, rename, fsync the directory.
[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(errno));
}

// Writes and fsyncs tmp; failures are reported for file, the name the user knows.
void write_and_sync(const fs::path& tmp, const std::string& text, const fs::path& file) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(file, "cannot create " + tmp.string());
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int saved = errno;  // close() may change it
      ::close(fd);
      errno = saved;
      fail(file, "cannot write " + tmp.string());
    }
    done += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd);
  const int saved = errno;
  const int closed = ::close(fd);
  if (synced != 0) errno = saved;
  if (closed != 0 || synced != 0) fail(file, "cannot sync " + tmp.string());
}

void sync_directory(const fs::path& file) {
  switch (sync_path(directory_of(file), true)) {
    case SyncStep::Open: fail(file, "cannot open its directory");
    case SyncStep::Sync: fail(file, "cannot sync its directory");
    case SyncStep::Done: return;
  }
}

}  // namespace

void write_text_durably(const fs::path& file, const std::string& text) {
  fs::path tmp = file;
  tmp += ".tmp";
  try {
    write_and_sync(tmp, text, file);
    if (::rename(tmp.c_str(), file.c_str()) != 0) fail(file, "cannot rename " + tmp.string());
  } catch (...) {
    remove_temporary(tmp);
    throw;
  }
  sync_directory(file);
}

void write_xdmf(const Checkpoint& c, const fs::path& h5, const fs::path& xmf) {
  write_text_durably(xmf, xdmf_text(c, h5, xmf));
}

WriteReceipt write_verified(Checkpoint c, const std::filesystem::path& h5) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  WriteReceipt r;
  write_atomic(std::move(c), h5);
  r.write_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  const Checkpoint written = read(h5);  // what is on disk reads back and verifies
  write_xdmf(written, h5, std::filesystem::path(h5).replace_extension(".xmf"));
  r.digest = std::get<std::string>(written.root.at(names::root::state_digest));
  r.bytes = static_cast<std::int64_t>(std::filesystem::file_size(h5));
  r.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return r;
}

}  // namespace gs::ckpt
