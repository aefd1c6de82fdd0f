#include "checkpoints/durable.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace gs::ckpt {

namespace fs = std::filesystem;

SyncStep sync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (fd < 0) return SyncStep::Open;
  const int status = ::fsync(fd);
  const int saved = errno;  // close() may change it
  ::close(fd);
  errno = saved;
  return status == 0 ? SyncStep::Done : SyncStep::Sync;
}

fs::path directory_of(const fs::path& file) { return file.has_parent_path() ? file.parent_path() : fs::path("."); }

void remove_temporary(const fs::path& tmp) {
  std::error_code ignored;
  if (fs::is_regular_file(fs::symlink_status(tmp, ignored))) fs::remove(tmp, ignored);
}

}  // namespace gs::ckpt
