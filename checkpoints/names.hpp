#pragma once
// Every name in a checkpoint (docs/CHECKPOINT.md "Schema"): the root attributes, each group's
// path, and each group's columns and attributes. The writer and restore (app/snapshot.cpp),
// the analyzer (analyzer/run_data.cpp), the XDMF sidecar (checkpoints/xdmf.cpp), the
// schema table of types, units and meanings (checkpoints/schema.cpp) and the Python package
// (python/core.cpp hands granular_solids the names it uses) spell them from here; no other
// source spells a checkpoint name as a string literal.
//
// One namespace per HDF5 group, nested as the groups are, so a name reads as its path:
// names::state::grains::x is the dataset /state/grains/x, names::peak::sigma_yy the attribute
// sigma_yy of /peak, names::root::cycle the root attribute cycle. Each constant is spelled
// exactly like the name it holds, so code reads like h5dump's listing and a search for a
// dataset's name finds its uses; kGroup is the group's key in Checkpoint::groups (no leading
// slash). A name shared by two groups (x in /state/grains and /peak/grains) is listed in each,
// as the schema lists it: each group says what it holds. Group-independent names of the
// format (the `units` attribute, the NAME_units suffix) are in checkpoints/checkpoint.hpp.
#include <string>
#include <string_view>

namespace gs::ckpt::names {

// A group as HDF5 and the messages name it: "state/grains" -> "/state/grains". Appended piece
// by piece: GCC 12 warns (-Wrestrict, wrongly) about "/" + std::string inlined here.
inline std::string hdf5_path(std::string_view group) {
  std::string path(1, '/');
  path += group;
  return path;
}
// A column or attribute of a group: ("state/grains", "x") -> "/state/grains/x"; of the root
// (group "") -> "/x".
inline std::string hdf5_path(std::string_view group, std::string_view name) {
  std::string path = hdf5_path(group);
  if (!group.empty()) path += '/';
  path += name;
  return path;
}

// The root's attributes (Checkpoint::root). format, format_version and state_digest are set by
// write_atomic; the rest by the producer.
namespace root {
inline constexpr char kGroup[] = "";  // the schema's key for the root, which is no group
inline constexpr char format[] = "format";
inline constexpr char format_version[] = "format_version";
inline constexpr char state_digest[] = "state_digest";
inline constexpr char producer[] = "producer";
inline constexpr char run_id[] = "run_id";
inline constexpr char cycle[] = "cycle";
inline constexpr char step[] = "step";
inline constexpr char time[] = "time";
inline constexpr char config[] = "config";
}  // namespace root

// /state: exactly what the step needs to continue bit for bit.
namespace state {

// /state/grains: one row per grain.
namespace grains {
inline constexpr char kGroup[] = "state/grains";
inline constexpr char id[] = "id";
inline constexpr char x[] = "x";
inline constexpr char y[] = "y";
inline constexpr char vx[] = "vx";
inline constexpr char vy[] = "vy";
inline constexpr char omega[] = "omega";
inline constexpr char radius[] = "radius";
inline constexpr char mass[] = "mass";
inline constexpr char inertia[] = "inertia";
inline constexpr char fx[] = "fx";
inline constexpr char fy[] = "fy";
inline constexpr char torque[] = "torque";
inline constexpr char wall_spring_bottom[] = "wall_spring_bottom";
inline constexpr char wall_spring_top[] = "wall_spring_top";
inline constexpr char wall_normal_force_bottom[] = "wall_normal_force_bottom";
inline constexpr char wall_tangential_force_bottom[] = "wall_tangential_force_bottom";
inline constexpr char wall_normal_force_top[] = "wall_normal_force_top";
inline constexpr char wall_tangential_force_top[] = "wall_tangential_force_top";
inline constexpr char wall_overlap_bottom[] = "wall_overlap_bottom";
inline constexpr char wall_overlap_top[] = "wall_overlap_top";
}  // namespace grains

// /state/contacts: one row per contact of the contact history.
namespace contacts {
inline constexpr char kGroup[] = "state/contacts";
inline constexpr char i[] = "i";
inline constexpr char j[] = "j";
inline constexpr char spring[] = "spring";
inline constexpr char normal_force[] = "normal_force";
inline constexpr char tangential_force[] = "tangential_force";
inline constexpr char overlap[] = "overlap";
inline constexpr char normal_x[] = "normal_x";
inline constexpr char normal_y[] = "normal_y";
}  // namespace contacts

// /state/walls: attributes only.
namespace walls {
inline constexpr char kGroup[] = "state/walls";
inline constexpr char width[] = "width";
inline constexpr char y_bottom[] = "y_bottom";
inline constexpr char y_top[] = "y_top";
inline constexpr char v_bottom[] = "v_bottom";
inline constexpr char v_top[] = "v_top";
inline constexpr char force_bottom_x[] = "force_bottom_x";
inline constexpr char force_bottom_y[] = "force_bottom_y";
inline constexpr char force_top_x[] = "force_top_x";
inline constexpr char force_top_y[] = "force_top_y";
}  // namespace walls

// /state/protocol: the protocol state machine's attributes and its per-cycle columns.
namespace protocol {
inline constexpr char kGroup[] = "state/protocol";
inline constexpr char phase[] = "phase";
inline constexpr char cycle[] = "cycle";
inline constexpr char phase_step[] = "phase_step";
inline constexpr char step[] = "step";
inline constexpr char time[] = "time";
inline constexpr char dt[] = "dt";
inline constexpr char friction[] = "friction";
inline constexpr char mu_now[] = "mu_now";
inline constexpr char compaction_y_bottom[] = "compaction_y_bottom";
inline constexpr char compaction_y_top[] = "compaction_y_top";
inline constexpr char compaction_speed[] = "compaction_speed";
inline constexpr char approach_done[] = "approach_done";
inline constexpr char approach_step[] = "approach_step";
inline constexpr char relax_kinetic0[] = "relax_kinetic0";
inline constexpr char height0[] = "height0";
inline constexpr char center[] = "center";
inline constexpr char strain_rate[] = "strain_rate";
inline constexpr char branch_steps[] = "branch_steps";
inline constexpr char interval[] = "interval";
inline constexpr char interval_start[] = "interval_start";
inline constexpr char interval_steps[] = "interval_steps";
inline constexpr char last_loop_distance[] = "last_loop_distance";
inline constexpr char rng_state[] = "rng_state";
inline constexpr char finish_reason[] = "finish_reason";
// columns
inline constexpr char previous_loop_sigma_yy[] = "previous_loop_sigma_yy";
inline constexpr char cycle_loop_area[] = "cycle_loop_area";
inline constexpr char cycle_sigma_yy_peak[] = "cycle_sigma_yy_peak";
inline constexpr char cycle_residual_porosity[] = "cycle_residual_porosity";
}  // namespace protocol

}  // namespace state

// /samples: one row per sample of the cycle that just ended.
namespace samples {
inline constexpr char kGroup[] = "samples";
inline constexpr char step[] = "step";
inline constexpr char time[] = "time";
inline constexpr char eps_yy[] = "eps_yy";
inline constexpr char sigma_xx[] = "sigma_xx";
inline constexpr char sigma_yy[] = "sigma_yy";
inline constexpr char sigma_xy[] = "sigma_xy";
inline constexpr char wall_force_bottom[] = "wall_force_bottom";
inline constexpr char wall_force_top[] = "wall_force_top";
inline constexpr char porosity[] = "porosity";
inline constexpr char coordination[] = "coordination";
inline constexpr char kinetic_energy[] = "kinetic_energy";
inline constexpr char phase[] = "phase";
inline constexpr char strain_rate[] = "strain_rate";
}  // namespace samples

// /peak: the cycle's maximum compression; its own attributes, and three tables below it.
namespace peak {
inline constexpr char kGroup[] = "peak";
inline constexpr char cycle[] = "cycle";
inline constexpr char step[] = "step";
inline constexpr char time[] = "time";
inline constexpr char eps_yy[] = "eps_yy";
inline constexpr char sigma_xx[] = "sigma_xx";
inline constexpr char sigma_yy[] = "sigma_yy";
inline constexpr char sigma_xy[] = "sigma_xy";
inline constexpr char mean_radius[] = "mean_radius";
inline constexpr char width[] = "width";
inline constexpr char y_bottom[] = "y_bottom";
inline constexpr char y_top[] = "y_top";

// /peak/grains
namespace grains {
inline constexpr char kGroup[] = "peak/grains";
inline constexpr char id[] = "id";
inline constexpr char x[] = "x";
inline constexpr char y[] = "y";
inline constexpr char radius[] = "radius";
}  // namespace grains

// /peak/contacts: rows index /peak/grains.
namespace contacts {
inline constexpr char kGroup[] = "peak/contacts";
inline constexpr char i[] = "i";
inline constexpr char j[] = "j";
inline constexpr char normal_force[] = "normal_force";
inline constexpr char tangential_force[] = "tangential_force";
inline constexpr char overlap[] = "overlap";
inline constexpr char branch_x[] = "branch_x";
inline constexpr char branch_y[] = "branch_y";
inline constexpr char normal_x[] = "normal_x";
inline constexpr char normal_y[] = "normal_y";
}  // namespace contacts

// /peak/wall_contacts: rows index /peak/grains.
namespace wall_contacts {
inline constexpr char kGroup[] = "peak/wall_contacts";
inline constexpr char grain[] = "grain";
inline constexpr char wall[] = "wall";
inline constexpr char normal_force[] = "normal_force";
inline constexpr char tangential_force[] = "tangential_force";
inline constexpr char overlap[] = "overlap";
}  // namespace wall_contacts

}  // namespace peak

}  // namespace gs::ckpt::names
