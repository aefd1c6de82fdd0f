#pragma once
// The on-disk checkpoint contract (docs/CHECKPOINT.md): a self-describing HDF5 file made of
// named groups, each holding 1-D columns (datasets) and scalar attributes. This layer knows
// the format (names, version, digest, atomic writes) but nothing of the engine's types:
// sim/ maps its state into columns, the analyzer reads columns by name.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "checkpoints/error.hpp"  // CheckpointError, which every operation here throws

namespace gs::ckpt {

inline constexpr const char* kFormatName = "granular-solids-checkpoint";
inline constexpr std::int64_t kFormatVersion = 2;
// Version 2 put a unit on every dataset (its `units` attribute) and beside every float64
// attribute (`NAME_units`), and writes NaN where version 1 wrote -1 for "no value yet"
// (/state/protocol last_loop_distance). read() accepts 1..kFormatVersion.
inline constexpr const char* kUnitsAttribute = "units";  // on each dataset
inline constexpr const char* kUnitsSuffix = "_units";     // NAME_units beside attribute NAME

using Column = std::variant<std::vector<double>, std::vector<std::int64_t>>;
using Attribute = std::variant<double, std::int64_t, std::string>;

// One HDF5 group: equal-length columns are the norm (a table) but not required.
struct Group {
  std::map<std::string, Column> columns;
  std::map<std::string, Attribute> attributes;
  // column name -> its unit ("m", "N/m", "1"), the dataset's `units` attribute. Every column
  // of a version-2 checkpoint has one (checkpoints/schema.hpp); version-1 files have none.
  std::map<std::string, std::string> units;

  // Typed access that throws CheckpointError naming the group and dataset when missing or
  // of the wrong type. `where` is the group path used in messages (e.g. "/state/grains").
  const std::vector<double>& doubles(const std::string& name, const std::string& where) const;
  const std::vector<std::int64_t>& integers(const std::string& name, const std::string& where) const;
  double real(const std::string& name, const std::string& where) const;
  std::int64_t integer(const std::string& name, const std::string& where) const;
  const std::string& text(const std::string& name, const std::string& where) const;
  // The unit of column or attribute `name` ("" when the file gives none): the column's
  // `units` attribute, else the attribute NAME_units.
  std::string unit(const std::string& name) const;

  bool empty() const { return columns.empty() && attributes.empty(); }
};

// A whole file. Group keys are slash paths without the leading slash ("state/grains").
// Root attributes hold the metadata: format, format_version, state_digest (written by
// write_atomic, checked by read) and whatever the producer adds (cycle, step, time,
// producer, config).
struct Checkpoint {
  std::map<std::string, Attribute> root;
  std::map<std::string, Group> groups;

  const Group& group(const std::string& path) const;  // throws naming the file's group
};

// XXH3-128 over a canonical byte stream of every root attribute except state_digest and every
// group, attribute and column in name order (type tag, length and little-endian bytes; a
// column's unit right after the column), as 32 lower-case hex digits. Independent of HDF5
// layout, so equal content means equal digest.
std::string digest(const Checkpoint& c);

// Write atomically: PATH.tmp is written, flushed and fsynced, then renamed over PATH and the
// directory fsynced. Sets root attributes format, format_version and state_digest. HDF5 object
// timestamps are off, so equal content gives byte-identical files. Throws CheckpointError and
// leaves any existing PATH untouched on failure.
void write_atomic(Checkpoint c, const std::filesystem::path& path);

// Seals a checkpoint file in place: writes the length and XXH3-128 of its bytes into the
// 512-byte user block at its start, which read() checks before HDF5 parses anything. For
// files edited on purpose (repair tools, tests); write_atomic seals what it writes.
void seal(const std::filesystem::path& path);

// Read and verify: the seal (a damaged or truncated file is refused before HDF5 reads it), format name, a known format version (<= kFormatVersion), and the digest.
// Throws CheckpointError naming the file and the offending dataset/attribute.
Checkpoint read(const std::filesystem::path& path);

}  // namespace gs::ckpt
