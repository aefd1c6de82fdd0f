// The event journal (docs/CHECKPOINT.md): JSON Lines written with the rapidjson that cereal
// ships (or, on Debian, depends on), one open-write-fsync-close per event because events
// are rare and each one must survive a crash that follows it.
#include "checkpoints/journal.hpp"

#include "checkpoints/durable.hpp"
#include "checkpoints/fault.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "checkpoints/json.hpp"

namespace gs::ckpt {
namespace {

namespace rj = json::rj;

namespace fs = std::filesystem;

// Keys the journal writes itself; an event field with one of these names would shadow them.
constexpr const char* kReservedKeys[] = {"seq", "event", "wall_time"};

using json::LineWriter;  // strict UTF-8: a journal line must be valid JSON for any reader

// Full precision so that every double written by Grisu2 reads back to the same bits.
constexpr unsigned kParseFlags = rj::kParseFullPrecisionFlag | rj::kParseNanAndInfFlag;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error("journal " + file.string() + ": " + what);
}

[[noreturn]] void fail_errno(const fs::path& file, const std::string& what) {
  fail(file, what + ": " + std::strerror(errno));
}

// "2026-12-13T15:00:00Z": informational only, it never enters a checkpoint.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

void write_string(LineWriter& w, const std::string& s, const fs::path& file,
                  const std::string& key) {
  if (!w.String(s.data(), static_cast<rj::SizeType>(s.size())))
    fail(file, "field \"" + key + "\": not valid UTF-8");
}

void write_key(LineWriter& w, const std::string& key, const fs::path& file) {
  if (!w.Key(key.data(), static_cast<rj::SizeType>(key.size())))
    fail(file, "field name \"" + key + "\": not valid UTF-8");
}

// JSON has no NaN or infinity; null is the portable spelling and reads back as NaN.
void write_value(LineWriter& w, const EventValue& v, const fs::path& file, const std::string& key) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) {
    w.Int64(*i);
  } else if (const auto* d = std::get_if<double>(&v)) {
    if (std::isfinite(*d)) w.Double(*d);
    else w.Null();
  } else if (const auto* b = std::get_if<bool>(&v)) {
    w.Bool(*b);
  } else {
    write_string(w, std::get<std::string>(v), file, key);
  }
}

void check_keys(const Event& e, const fs::path& file) {
  for (std::size_t k = 0; k < e.fields.size(); ++k) {
    const std::string& key = e.fields[k].first;
    for (const char* reserved : kReservedKeys)
      if (key == reserved) fail(file, "event \"" + e.type + "\": field \"" + key + "\" is reserved");
    for (std::size_t m = 0; m < k; ++m)
      if (e.fields[m].first == key)
        fail(file, "event \"" + e.type + "\": field \"" + key + "\" appears twice");
  }
}

// One event as one line: {"seq":n,"event":type,"wall_time":...,fields in order}\n
std::string encode_line(std::int64_t seq, const Event& e, const std::string& wall_time,
                        const fs::path& file) {
  check_keys(e, file);
  rj::StringBuffer buffer;
  LineWriter w(buffer);
  w.StartObject();
  w.Key("seq");
  w.Int64(seq);
  w.Key("event");
  write_string(w, e.type, file, "event");
  w.Key("wall_time");
  write_string(w, wall_time, file, "wall_time");
  for (const auto& [key, value] : e.fields) {
    write_key(w, key, file);
    write_value(w, value, file, key);
  }
  w.EndObject();
  return std::string(buffer.GetString(), buffer.GetSize()) + "\n";
}

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_errno(file, "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail_errno(file, "cannot read");
  return s.str();
}

void write_fully(int fd, const std::string& bytes, const fs::path& file) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_errno(file, "cannot write");
    done += static_cast<std::size_t>(n);
  }
}

void fsync_directory(const fs::path& file) {
  switch (sync_path(directory_of(file), true)) {
    case SyncStep::Open: fail_errno(file, "cannot open its directory to sync it");
    case SyncStep::Sync: fail_errno(file, "cannot sync its directory");
    case SyncStep::Done: return;
  }
}

// Appends `bytes` and makes them durable. A failed write is cut back off, so a full disk
// cannot leave half a line for the next event to be glued onto.
void append_durably(const fs::path& file, const std::string& bytes) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) fail_errno(file, "cannot open for appending");
  struct stat before{};
  if (::fstat(fd, &before) != 0) {
    ::close(fd);
    fail_errno(file, "cannot stat");
  }
  try {
    if (fault_point("journal.half_line")) {  // a crash in the middle of the write
      write_fully(fd, bytes.substr(0, bytes.size() / 2), file);
      ::fsync(fd);
      die();
    }
    write_fully(fd, bytes, file);
    if (::fsync(fd) != 0) fail_errno(file, "cannot sync");
  } catch (...) {
    // Best effort: if this fails too, the next Journal() cuts the partial line instead.
    if (::ftruncate(fd, before.st_size) != 0) errno = 0;
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) fail_errno(file, "cannot close");
}

// Creates the journal if needed and returns the number of complete lines. Bytes after the
// last newline are a write cut by a crash: they were never an event, and appending after
// them would glue the next event onto garbage, so they are cut off.
std::int64_t open_journal(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::close(fd);
    fsync_directory(file);  // the new name must survive a crash too
    return 0;
  }
  if (errno != EEXIST) fail_errno(file, "cannot create");
  const std::string text = read_all(file);
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) {
    std::error_code ec;
    fs::resize_file(file, complete, ec);
    if (ec) fail(file, "cannot cut the incomplete last line: " + ec.message());
  }
  std::int64_t lines = 0;
  for (std::size_t k = 0; k < complete; ++k) lines += text[k] == '\n';
  return lines;
}

// ---------------------------------------------------------------------------------------
// Reading

// Integers that fit int64 stay integers; every other number is a double. null is how
// append() writes a non-finite double, so it comes back as NaN.
bool decode_value(const rj::Value& v, EventValue& out) {
  if (v.IsInt64()) out = static_cast<std::int64_t>(v.GetInt64());
  else if (v.IsNumber()) out = v.GetDouble();
  else if (v.IsBool()) out = v.GetBool();
  else if (v.IsString()) out = std::string(v.GetString(), v.GetStringLength());
  else if (v.IsNull()) out = std::nan("");
  else return false;
  return true;
}

// Parses one line into `e`; returns an empty string on success, else what is wrong.
std::string decode_line(const std::string& line, Event& e) {
  rj::Document d;
  d.Parse<kParseFlags>(line.data(), line.size());
  if (d.HasParseError())
    return "not valid JSON at offset " + std::to_string(d.GetErrorOffset()) + ": " +
           rj::GetParseError_En(d.GetParseError());
  if (!d.IsObject()) return "not a JSON object";
  const auto type = d.FindMember("event");
  if (type == d.MemberEnd() || !type->value.IsString()) return "no string \"event\" member";
  e.type.assign(type->value.GetString(), type->value.GetStringLength());
  for (const auto& m : d.GetObject()) {
    std::string key(m.name.GetString(), m.name.GetStringLength());
    if (key == "event") continue;
    EventValue value;
    if (!decode_value(m.value, value)) return "field \"" + key + "\": nested values are not events";
    e.fields.emplace_back(std::move(key), std::move(value));
  }
  return {};
}

}  // namespace

Journal::Journal(std::filesystem::path file) : file_(std::move(file)) {
  next_seq_ = open_journal(file_);
}

void Journal::append(const Event& e) {
  append_durably(file_, encode_line(next_seq_, e, utc_now(), file_));
  ++next_seq_;
}

JournalRead read_journal(const std::filesystem::path& file) {
  const std::string text = read_all(file);
  JournalRead out;
  std::size_t begin = 0;
  for (std::int64_t number = 1; begin < text.size(); ++number) {
    const std::size_t newline = text.find('\n', begin);
    const bool complete = newline != std::string::npos;
    const std::size_t end = complete ? newline : text.size();
    const bool last = !complete || end + 1 == text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;

    Event e;
    std::string problem = complete ? decode_line(line, e) : "no trailing newline (cut write)";
    if (problem.empty()) {
      out.events.push_back(std::move(e));
      continue;
    }
    const std::string where = "line " + std::to_string(number) + ": " + problem;
    if (!last) fail(file, where);
    out.truncated_tail = true;
    out.problem = "journal " + file.string() + ": " + where + "; last line ignored";
  }
  return out;
}

}  // namespace gs::ckpt
