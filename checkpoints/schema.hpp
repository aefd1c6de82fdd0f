#pragma once
// The checkpoint schema (docs/CHECKPOINT.md "Schema"): every column and attribute a simulator
// checkpoint holds, with its type, unit and meaning, in one table (the names themselves are
// checkpoints/names.hpp). The engine labels what it writes from it (label_units),
// docs/CHECKPOINT.md's schema tables are this table (tests/test_units.cpp compares them), and
// readers of a version-1 file, which carries no units, can look the units up here.
//
// Units are UDUNITS-2 strings, as in the configuration's parameter table (docs/CONFIG.md): SI
// symbols, a space for a product, "/" for a quotient, "^" for a power ("m/s", "kg m", "J/m^3");
// "1" is dimensionless (counts, indices and flags included); "-" marks a string (no unit). The
// disks have unit thickness, so masses, forces and energies are per metre of thickness.
#include <span>
#include <string>
#include <string_view>

#include "checkpoints/checkpoint.hpp"

namespace gs::ckpt {

enum class FieldKind { Column, Attribute };
enum class FieldType { Float64, Int64, String };

struct Field {
  const char* group;    // "state/grains"; "" for the root
  const char* name;     // "x"
  FieldKind kind;
  FieldType type;
  const char* unit;     // "m", "1"; "-" for strings
  const char* meaning;  // markdown, as docs/CHECKPOINT.md shows it
};

// Every field of a checkpoint, grouped by group and kind in the order docs/CHECKPOINT.md lists
// them. The attributes write_atomic sets (format, format_version, state_digest) are included.
std::span<const Field> checkpoint_schema();

// The field of `group` named `name`, or nullptr.
const Field* find_field(std::string_view group, std::string_view name, FieldKind kind);

// The unit the schema gives column or attribute `name` of `group` ("" when it lists none):
// what a version-1 file means, since it carries no units itself.
std::string schema_unit(std::string_view group, std::string_view name);

// Labels a checkpoint for writing: every column gets its unit (Group::units) and every float64
// attribute NAME its companion string attribute NAME_units, from the schema. Throws
// std::logic_error naming a column or attribute the schema does not list or types otherwise:
// a new field is added to the schema, and so to docs/CHECKPOINT.md, before it is written.
void label_units(Checkpoint& c);

}  // namespace gs::ckpt
