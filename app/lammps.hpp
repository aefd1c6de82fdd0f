#pragma once
// Moving packings between this code and LAMMPS (docs/LAMMPS.md): export of a system as a LAMMPS
// data file (atom_style sphere, 2D) plus an input script with this project's contact model, and
// import of a LAMMPS data file as a starting packing (packing.file = *.data or *.lmp).
#include <cstdint>
#include <optional>
#include <string>

#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "sim/system.hpp"

namespace gs {

struct LammpsOptions {
  std::int64_t steps = 1000;          // `run` length written into the script (variable steps)
  // Each wall's speed towards the centre [m/s]; unset: the walls keep the velocities they have
  // in the system (v_bottom, v_top), e.g. at rest in a cycle-0000 checkpoint.
  std::optional<double> wall_speed;
  std::optional<double> friction;     // unset: contact.friction, the mu of the cycles
  std::string data_name = "granular.data";  // the data file's name, as read_data sees it
};

// The LAMMPS parameters that stand for this project's model (docs/LAMMPS.md derives them).
struct LammpsModel {
  double kn, kt;          // [N/m per m of thickness]; LAMMPS force/distance with masses per m
  double gamma_n, gamma_t;            // pair damping per effective mass [1/s]
  double wall_gamma_n, wall_gamma_t;  // grain-wall damping per grain mass [1/s]
  double mu;
  double dt, skin;        // [s], [m]
  double v_bottom, v_top; // wall velocities along +y [m/s]
};
LammpsModel lammps_model(const System& s, const Config& cfg, const LammpsOptions& o);

struct LammpsFiles {
  std::string data;   // LAMMPS data file: box, Atoms (sphere), Velocities
  std::string input;  // input script: units, model, walls, integrator, outputs, run
};
LammpsFiles lammps_export(const System& s, const Config& cfg, const LammpsOptions& o,
                          const std::string& source);

// `granular-sim export --lammps CHECKPOINT --out DIR`: restores the checkpoint's /state and
// writes DIR/granular.data and DIR/in.granular, each atomically (temporary file, then rename).
// Returns the paths written. Throws ckpt::CheckpointError / ConfigError / UsageError.
std::string export_lammps(const std::string& checkpoint, const std::string& dir, const LammpsOptions& o);

// A LAMMPS data file (atom_style sphere: id type diameter density x y z [ix iy iz]) as a
// starting packing. The box comes from the file: x periodic over [xlo, xhi) (shifted to start
// at 0, then wrapped as LAMMPS's read_data does), the walls at y = ylo and y = yhi. Every atom
// line has 7 or 10 columns, each a whole number, and z = 0 (2D). Rows are sorted by atom ID;
// velocities, image flags and the density column are ignored (masses follow packing.density).
// The packing is then checked as every packing from a file (check_packing,
// app/packing_input.hpp: radii, walls, overlaps named by atom ID and line). Errors name the
// file and the line (PackingError, exit code 2).
Packing read_lammps_packing(const std::string& path, const Config& c);
// Whether packing.file names a LAMMPS data file (extension .data or .lmp).
bool is_lammps_data_file(const std::string& path);

}  // namespace gs
