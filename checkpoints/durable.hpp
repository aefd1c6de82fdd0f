#pragma once
// The POSIX steps every durable write of the run directory shares (the checkpoint, the
// journal, the text files of persist.hpp): fsync a file or a directory, name the directory
// that holds a file, and remove a half-written temporary. Each caller words its own error
// (CheckpointError, std::runtime_error, the journal's), so these report, they do not throw.
#include <filesystem>

namespace gs::ckpt {

// Which step of sync_path failed; errno holds its reason.
enum class SyncStep { Done, Open, Sync };

// open(p) (a directory if `directory`), fsync, close; errno preserved across the close.
SyncStep sync_path(const std::filesystem::path& p, bool directory);

// The directory whose entry names `file` ("." for a bare name).
std::filesystem::path directory_of(const std::filesystem::path& file);

// Removes a half-written temporary; anything else of that name (a directory) is not ours.
void remove_temporary(const std::filesystem::path& tmp);

}  // namespace gs::ckpt
