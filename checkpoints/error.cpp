#include "checkpoints/error.hpp"

#include <utility>

namespace gs::ckpt {
namespace {

// "checkpoint FILE: OBJECT: WHAT", leaving out what is unknown.
std::string compose_message(const std::string& file, const std::string& object, const std::string& what) {
  std::string m = "checkpoint";
  if (!file.empty()) m += " " + file;
  if (!object.empty()) m += ": " + object;
  return m + ": " + what;
}

}  // namespace

CheckpointError::CheckpointError(std::string file, std::string object, const std::string& what)
    : std::runtime_error(compose_message(file, object, what)), file_(std::move(file)), object_(std::move(object)) {}

}  // namespace gs::ckpt
