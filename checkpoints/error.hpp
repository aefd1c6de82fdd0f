#pragma once
// The checkpoint layer's error. A header of its own so that the pieces checkpoint.cpp is built
// from (the seal, checkpoints/seal.cpp) can throw it without including the checkpoint contract
// they are part of: the dependency runs one way, checkpoint -> seal -> error.
#include <stdexcept>
#include <string>

namespace gs::ckpt {

// Every failure names the file and, where known, the dataset or attribute.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::string file, std::string object, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& object() const { return object_; }

 private:
  std::string file_;
  std::string object_;
};

}  // namespace gs::ckpt
