// The checkpoint schema (checkpoints/schema.hpp): one table of every column and attribute.
#include "checkpoints/schema.hpp"

#include <stdexcept>

#include "checkpoints/names.hpp"

namespace gs::ckpt {
namespace {

// Short names for the groups, so that a row reads like its path: grains::x is /state/grains/x,
// peak::grains::x is /peak/grains/x.
namespace root = names::root;
namespace grains = names::state::grains;
namespace contacts = names::state::contacts;
namespace walls = names::state::walls;
namespace protocol = names::state::protocol;
namespace samples = names::samples;
namespace peak = names::peak;

constexpr FieldKind C = FieldKind::Column;
constexpr FieldKind A = FieldKind::Attribute;
constexpr FieldType F = FieldType::Float64;
constexpr FieldType I = FieldType::Int64;
constexpr FieldType S = FieldType::String;

// Meanings shared by several rows (docs/CHECKPOINT.md shows rows with one unit and one meaning
// as one row).
constexpr const char* kWallContact =
    "the grain's contact with each wall at this step (grains farther than the skin from both walls at the last "
    "neighbour rebuild hold 0)";
constexpr const char* kWallOverlap = "overlap with each wall at this step (<= 0: no contact; as above)";
constexpr const char* kWallForce =
    "force the grains exert on each wall (so `force_bottom_y` < 0 and `force_top_y` > 0 under compression)";

const Field kSchema[] = {
    // The root
    {root::kGroup, root::format, A, S, "-", "always `granular-solids-checkpoint`"},
    {root::kGroup, root::format_version, A, I, "1", "`2` (version 1 files are read too: Versioning)"},
    {root::kGroup, root::state_digest, A, S, "-", "XXH3-128 of the content, 32 lower-case hex digits (see Digest)"},
    {root::kGroup, root::producer, A, S, "-", "program and version that wrote the file, e.g. `granular-solids 0.1.0`"},
    {root::kGroup, root::run_id, A, S, "-", "identifier of the run (derived from the resolved configuration)"},
    {root::kGroup, root::cycle, A, I, "1", "cycles completed; `0` = after compaction"},
    {root::kGroup, root::step, A, I, "1", "time step index"},
    {root::kGroup, root::time, A, F, "s", "simulated time"},
    {root::kGroup, root::config, A, S, "-", "the resolved TOML configuration (same text as `RUN/run.toml`)"},

    // /state/grains
    {grains::kGroup, grains::id, C, I, "1", "stable grain id"},
    {grains::kGroup, grains::x, C, F, "m", "position (x periodic in [0, width))"},
    {grains::kGroup, grains::y, C, F, "m", "position (x periodic in [0, width))"},
    {grains::kGroup, grains::vx, C, F, "m/s", "velocity"},
    {grains::kGroup, grains::vy, C, F, "m/s", "velocity"},
    {grains::kGroup, grains::omega, C, F, "rad/s", "angular velocity"},
    {grains::kGroup, grains::radius, C, F, "m", "radius"},
    {grains::kGroup, grains::mass, C, F, "kg/m", "mass per unit thickness"},
    {grains::kGroup, grains::inertia, C, F, "kg m", "moment of inertia per unit thickness"},
    {grains::kGroup, grains::fx, C, F, "N/m", "force at this step (needed by velocity Verlet)"},
    {grains::kGroup, grains::fy, C, F, "N/m", "force at this step (needed by velocity Verlet)"},
    {grains::kGroup, grains::torque, C, F, "N", "torque per unit thickness"},
    {grains::kGroup, grains::wall_spring_bottom, C, F, "m", "tangential spring of the contact with each wall"},
    {grains::kGroup, grains::wall_spring_top, C, F, "m", "tangential spring of the contact with each wall"},
    {grains::kGroup, grains::wall_normal_force_bottom, C, F, "N/m", kWallContact},
    {grains::kGroup, grains::wall_tangential_force_bottom, C, F, "N/m", kWallContact},
    {grains::kGroup, grains::wall_normal_force_top, C, F, "N/m", kWallContact},
    {grains::kGroup, grains::wall_tangential_force_top, C, F, "N/m", kWallContact},
    {grains::kGroup, grains::wall_overlap_bottom, C, F, "m", kWallOverlap},
    {grains::kGroup, grains::wall_overlap_top, C, F, "m", kWallOverlap},

    // /state/contacts
    {contacts::kGroup, contacts::i, C, I, "1", "row indices into `/state/grains`"},
    {contacts::kGroup, contacts::j, C, I, "1", "row indices into `/state/grains`"},
    {contacts::kGroup, contacts::spring, C, F, "m", "tangential spring (contact history)"},
    {contacts::kGroup, contacts::normal_force, C, F, "N/m", "force on grain i along n and t = (-n_y, n_x)"},
    {contacts::kGroup, contacts::tangential_force, C, F, "N/m", "force on grain i along n and t = (-n_y, n_x)"},
    {contacts::kGroup, contacts::overlap, C, F, "m", "interpenetration (> 0)"},
    {contacts::kGroup, contacts::normal_x, C, F, "1", "unit normal from grain j to grain i"},
    {contacts::kGroup, contacts::normal_y, C, F, "1", "unit normal from grain j to grain i"},

    // /state/walls
    {walls::kGroup, walls::width, A, F, "m", "box period in x"},
    {walls::kGroup, walls::y_bottom, A, F, "m", "wall positions"},
    {walls::kGroup, walls::y_top, A, F, "m", "wall positions"},
    {walls::kGroup, walls::v_bottom, A, F, "m/s", "wall velocities"},
    {walls::kGroup, walls::v_top, A, F, "m/s", "wall velocities"},
    {walls::kGroup, walls::force_bottom_x, A, F, "N/m", kWallForce},
    {walls::kGroup, walls::force_bottom_y, A, F, "N/m", kWallForce},
    {walls::kGroup, walls::force_top_x, A, F, "N/m", kWallForce},
    {walls::kGroup, walls::force_top_y, A, F, "N/m", kWallForce},

    // /state/protocol: the protocol state machine's own state (sim/protocol.hpp)
    {protocol::kGroup, protocol::phase, A, S, "-", "the protocol state: `compaction`, `relaxation`, `loading`, `unloading`, `finished`"},
    {protocol::kGroup, protocol::cycle, A, I, "1", "0 before cycling; k during and after cycle k"},
    {protocol::kGroup, protocol::phase_step, A, I, "1", "steps taken in the current phase or branch"},
    {protocol::kGroup, protocol::step, A, I, "1", "time step index"},
    {protocol::kGroup, protocol::time, A, F, "s", "simulated time"},
    {protocol::kGroup, protocol::dt, A, F, "s", "time step"},
    {protocol::kGroup, protocol::friction, A, F, "1", "micro friction mu of the cycles"},
    {protocol::kGroup, protocol::mu_now, A, F, "1", "micro friction in force now (0 during compaction)"},
    {protocol::kGroup, protocol::compaction_y_bottom, A, F, "m", "compaction: each wall's position at the start of the stage (approach, then the final compaction)"},
    {protocol::kGroup, protocol::compaction_y_top, A, F, "m", "compaction: each wall's position at the start of the stage (approach, then the final compaction)"},
    {protocol::kGroup, protocol::compaction_speed, A, F, "m/s", "compaction: the walls' speed in the stage"},
    {protocol::kGroup, protocol::approach_done, A, I, "1", "compaction: 1 once the walls slowed down from their approach"},
    {protocol::kGroup, protocol::approach_step, A, I, "1", "compaction: step at which the walls slowed down (-1: not yet; int64 has no NaN)"},
    {protocol::kGroup, protocol::relax_kinetic0, A, F, "J/m", "relaxation: kinetic energy when the walls stopped"},
    {protocol::kGroup, protocol::height0, A, F, "m", "cycling: reference height H0 of the strain"},
    {protocol::kGroup, protocol::center, A, F, "m", "cycling: the y the walls move about, symmetrically"},
    {protocol::kGroup, protocol::strain_rate, A, F, "1/s", "cycling: strain rate of the current sample interval"},
    {protocol::kGroup, protocol::branch_steps, A, I, "1", "cycling: steps of a branch at the constant rate of loading.reference_pressure"},
    {protocol::kGroup, protocol::interval, A, I, "1", "cycling: the branch's current sample interval (0-based)"},
    {protocol::kGroup, protocol::interval_start, A, I, "1", "cycling: phase_step at which that interval began"},
    {protocol::kGroup, protocol::interval_steps, A, I, "1", "cycling: steps that interval takes"},
    {protocol::kGroup, protocol::last_loop_distance, A, F, "1", "loop distance between the last two loops; NaN before two loops exist (version 1: -1)"},
    {protocol::kGroup, protocol::rng_state, A, S, "-", "the serialised state of the run's one random generator"},
    {protocol::kGroup, protocol::finish_reason, A, S, "-", "`limit_cycle` or `max_cycles` once finished, else empty"},
    {protocol::kGroup, protocol::previous_loop_sigma_yy, C, F, "Pa", "sigma_yy of the last complete loop, loading then unloading (the loop-distance test)"},
    {protocol::kGroup, protocol::cycle_loop_area, C, F, "J/m^3", "loop area of each completed cycle, entry k - 1 for cycle k (the statistical test)"},
    {protocol::kGroup, protocol::cycle_sigma_yy_peak, C, F, "Pa", "peak sigma_yy of each completed cycle (the statistical test)"},
    {protocol::kGroup, protocol::cycle_residual_porosity, C, F, "1", "residual porosity of each completed cycle (the statistical test)"},

    // /samples
    {samples::kGroup, samples::step, C, I, "1", "time step"},
    {samples::kGroup, samples::time, C, F, "s", "simulated time"},
    {samples::kGroup, samples::eps_yy, C, F, "1", "strain, compression positive"},
    {samples::kGroup, samples::sigma_xx, C, F, "Pa", "stress tensor, compression positive"},
    {samples::kGroup, samples::sigma_yy, C, F, "Pa", "stress tensor, compression positive"},
    {samples::kGroup, samples::sigma_xy, C, F, "Pa", "stress tensor, compression positive"},
    {samples::kGroup, samples::wall_force_bottom, C, F, "N/m", "normal force the grains exert on each wall, compression positive"},
    {samples::kGroup, samples::wall_force_top, C, F, "N/m", "normal force the grains exert on each wall, compression positive"},
    {samples::kGroup, samples::porosity, C, F, "1", "void fraction: box area not covered by disks, each contact's overlap lens counted once (docs/MODEL.md)"},
    {samples::kGroup, samples::coordination, C, F, "1", "2 x grain-grain contacts in force / N (walls excluded, rattlers included)"},
    {samples::kGroup, samples::kinetic_energy, C, F, "J/m", "total kinetic energy"},
    {samples::kGroup, samples::phase, C, I, "1", "0 compaction/relaxation, 1 loading, 2 unloading"},
    {samples::kGroup, samples::strain_rate, C, F, "1/s", "strain rate of the interval that ends at this sample (0 outside the cycles)"},

    // /peak
    {peak::kGroup, peak::cycle, A, I, "1", "the cycle"},
    {peak::kGroup, peak::step, A, I, "1", "time step of the peak"},
    {peak::kGroup, peak::time, A, F, "s", "simulated time of the peak"},
    {peak::kGroup, peak::eps_yy, A, F, "1", "strain at the peak"},
    {peak::kGroup, peak::sigma_xx, A, F, "Pa", "stress at the peak"},
    {peak::kGroup, peak::sigma_yy, A, F, "Pa", "stress at the peak"},
    {peak::kGroup, peak::sigma_xy, A, F, "Pa", "stress at the peak"},
    {peak::kGroup, peak::mean_radius, A, F, "m", "Rav (packing.mean_radius)"},
    {peak::kGroup, peak::width, A, F, "m", "the box at the peak"},
    {peak::kGroup, peak::y_bottom, A, F, "m", "the box at the peak"},
    {peak::kGroup, peak::y_top, A, F, "m", "the box at the peak"},
    {peak::grains::kGroup, peak::grains::id, C, I, "1", "grain id"},
    {peak::grains::kGroup, peak::grains::x, C, F, "m", "position and radius"},
    {peak::grains::kGroup, peak::grains::y, C, F, "m", "position and radius"},
    {peak::grains::kGroup, peak::grains::radius, C, F, "m", "position and radius"},
    {peak::contacts::kGroup, peak::contacts::i, C, I, "1", "row indices into `/peak/grains`"},
    {peak::contacts::kGroup, peak::contacts::j, C, I, "1", "row indices into `/peak/grains`"},
    {peak::contacts::kGroup, peak::contacts::normal_force, C, F, "N/m", "contact forces"},
    {peak::contacts::kGroup, peak::contacts::tangential_force, C, F, "N/m", "contact forces"},
    {peak::contacts::kGroup, peak::contacts::overlap, C, F, "m", "interpenetration"},
    {peak::contacts::kGroup, peak::contacts::branch_x, C, F, "m", "branch vector l = x_i - x_j (minimum image), from grain j to grain i; its length is the contact length of Sec. IV.A"},
    {peak::contacts::kGroup, peak::contacts::branch_y, C, F, "m", "branch vector l = x_i - x_j (minimum image), from grain j to grain i; its length is the contact length of Sec. IV.A"},
    {peak::contacts::kGroup, peak::contacts::normal_x, C, F, "1", "unit normal from grain j to grain i (l / abs(l))"},
    {peak::contacts::kGroup, peak::contacts::normal_y, C, F, "1", "unit normal from grain j to grain i (l / abs(l))"},
    {peak::wall_contacts::kGroup, peak::wall_contacts::grain, C, I, "1", "row index into `/peak/grains`"},
    {peak::wall_contacts::kGroup, peak::wall_contacts::wall, C, I, "1", "0 bottom, 1 top"},
    {peak::wall_contacts::kGroup, peak::wall_contacts::normal_force, C, F, "N/m", "contact forces"},
    {peak::wall_contacts::kGroup, peak::wall_contacts::tangential_force, C, F, "N/m", "contact forces"},
    {peak::wall_contacts::kGroup, peak::wall_contacts::overlap, C, F, "m", "interpenetration"},
};

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::Float64: return "float64";
    case FieldType::Int64: return "int64";
    case FieldType::String: return "string";
  }
  return "?";
}

FieldType type_of(const Column& c) {
  return std::holds_alternative<std::vector<double>>(c) ? FieldType::Float64 : FieldType::Int64;
}

FieldType type_of(const Attribute& a) {
  if (std::holds_alternative<double>(a)) return FieldType::Float64;
  if (std::holds_alternative<std::int64_t>(a)) return FieldType::Int64;
  return FieldType::String;
}

std::string label(const std::string& group, const std::string& name, FieldKind kind) {
  return std::string(kind == FieldKind::Column ? "dataset /" : "attribute /") + (group.empty() ? "" : group + "/") + name;
}

// The schema's field for a column or attribute about to be written, checked for its type.
template <class Value>
const Field& listed(const std::string& group, const std::string& name, FieldKind kind, const Value& v) {
  const Field* f = find_field(group, name, kind);
  if (!f)
    throw std::logic_error("checkpoint schema: " + label(group, name, kind) +
                           " is not in the schema (checkpoints/schema.cpp, docs/CHECKPOINT.md)");
  if (f->type != type_of(v))
    throw std::logic_error("checkpoint schema: " + label(group, name, kind) + " is " + type_name(type_of(v)) +
                           ", the schema says " + type_name(f->type));
  return *f;
}

bool is_companion(const std::map<std::string, Attribute>& attributes, const std::string& name) {
  const std::string suffix = kUnitsSuffix;
  if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  return attributes.count(name.substr(0, name.size() - suffix.size())) > 0;
}

// NAME_units beside every float64 attribute NAME of `attributes`.
void label_attributes(const std::string& group, std::map<std::string, Attribute>& attributes) {
  std::map<std::string, Attribute> companions;
  for (const auto& [name, value] : attributes) {
    if (is_companion(attributes, name)) continue;
    const Field& f = listed(group, name, FieldKind::Attribute, value);
    if (f.type == FieldType::Float64) companions[name + kUnitsSuffix] = std::string(f.unit);
  }
  for (auto& [name, unit] : companions) attributes[name] = std::move(unit);
}

}  // namespace

std::span<const Field> checkpoint_schema() { return kSchema; }

const Field* find_field(std::string_view group, std::string_view name, FieldKind kind) {
  for (const Field& f : kSchema)
    if (f.kind == kind && group == f.group && name == f.name) return &f;
  return nullptr;
}

std::string schema_unit(std::string_view group, std::string_view name) {
  for (FieldKind kind : {FieldKind::Column, FieldKind::Attribute})
    if (const Field* f = find_field(group, name, kind)) return f->unit;
  return {};
}

void label_units(Checkpoint& c) {
  label_attributes("", c.root);
  for (auto& [path, g] : c.groups) {
    label_attributes(path, g.attributes);
    for (const auto& [name, column] : g.columns) g.units[name] = listed(path, name, FieldKind::Column, column).unit;
  }
}

}  // namespace gs::ckpt
