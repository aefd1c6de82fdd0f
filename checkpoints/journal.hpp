#pragma once
// The run's event journal (docs/CHECKPOINT.md): RUN/journal.jsonl, append-only, one flat JSON
// object per line, flushed and fsynced per event. Events are the protocol's transitions.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "checkpoints/event.hpp"

namespace gs::ckpt {

// Appends events to RUN/journal.jsonl. Each line is {"seq":n,"event":type,"wall_time":ISO-8601
// UTC, ...fields}; seq continues from the lines already in the file. wall_time is informational
// and never enters a checkpoint. Throws std::runtime_error naming the file on I/O failure.
class Journal {
 public:
  explicit Journal(std::filesystem::path file);
  void append(const Event& e);
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  std::int64_t next_seq_ = 0;
};

struct JournalRead {
  std::vector<Event> events;      // every complete, parseable line (seq and wall_time included
                                  // as fields "seq" and "wall_time")
  bool truncated_tail = false;    // last line cut (no newline / unparseable) and ignored
  std::string problem;            // description of the first problem found, empty if none
};

// Reads a journal; a cut last line is reported, not fatal. A bad line elsewhere throws
// std::runtime_error naming the file and line number.
JournalRead read_journal(const std::filesystem::path& file);

}  // namespace gs::ckpt
