#include "checkpoints/persist.hpp"

#include <chrono>

#include "checkpoints/xdmf.hpp"

namespace gs::ckpt {

WriteReceipt write_verified(Checkpoint c, const std::filesystem::path& h5) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  WriteReceipt r;
  write_atomic(std::move(c), h5);
  r.write_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  const Checkpoint written = read(h5);  // what is on disk reads back and verifies
  write_xdmf(written, h5, std::filesystem::path(h5).replace_extension(".xmf"));
  r.digest = std::get<std::string>(written.root.at("state_digest"));
  r.bytes = static_cast<std::int64_t>(std::filesystem::file_size(h5));
  r.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return r;
}

}  // namespace gs::ckpt
