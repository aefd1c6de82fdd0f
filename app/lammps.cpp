// LAMMPS data files and input scripts (docs/LAMMPS.md). The export writes this project's
// model in LAMMPS's terms; what cannot map exactly is said in the script's comments.
#include "app/lammps.hpp"

#include "checkpoints/persist.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "app/packing_input.hpp"
#include "app/runner.hpp"
#include "app/snapshot.hpp"

namespace gs {

namespace fs = std::filesystem;

namespace {

// Shortest text that reads back as the same double (17 significant digits).
std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// An output path that cannot be written is the user's to fix (exit code 2).
void write_text_atomic(const fs::path& file, const std::string& text) {
  try {
    ckpt::write_text_durably(file, text);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

// LAMMPS's gran/hooke/history (and fix wall/gran hooke/history) scale the dashpots by the
// contact's effective mass: F_n = k_n xi - m_eff gamma_n v_n, F_t = -k_t s - m_eff gamma_t v_t,
// with gamma in 1/time. This project's dashpot is per pair, gamma_n = gamma_n0 + 2 zeta
// sqrt(k_n m_eff) [kg/(m s)], so that every pair has one restitution. The two agree for one
// effective mass: two average grains (radius Rav, m_av = rho pi Rav^2, m_eff = m_av / 2),
//   gamma_n^LAMMPS = gamma_n0 / m_eff + 2 zeta sqrt(k_n / m_eff),
// and for the walls (m_eff = m, the wall is infinitely heavy) an average grain, m = m_av.
// A pair of masses m_eff differs from this project by the factor sqrt(m_eff / m_eff_av).
LammpsModel lammps_model(const System& s, const Config& cfg, const LammpsOptions& o) {
  const Model& m = s.model;
  const double m_av = m.density * std::numbers::pi * m.mean_radius * m.mean_radius;
  const auto per_mass = [&](double m_eff, double gamma0, double fraction) {
    return gamma0 / m_eff + fraction * 2.0 * m.zeta * std::sqrt(m.kn / m_eff);
  };
  LammpsModel l;
  l.kn = m.kn;
  l.kt = m.kt;
  l.gamma_n = per_mass(0.5 * m_av, m.gamma_n0, 1.0);
  l.gamma_t = per_mass(0.5 * m_av, m.gamma_t0, m.tfrac);
  l.wall_gamma_n = per_mass(m_av, m.gamma_n0, 1.0);
  l.wall_gamma_t = per_mass(m_av, m.gamma_t0, m.tfrac);
  l.mu = o.friction.value_or(cfg.contact.friction);
  l.dt = m.dt;
  l.skin = m.skin;
  l.v_bottom = o.wall_speed ? *o.wall_speed : s.walls.v_bottom;
  l.v_top = o.wall_speed ? -*o.wall_speed : s.walls.v_top;
  return l;
}

LammpsFiles lammps_export(const System& s, const Config& cfg, const LammpsOptions& o,
                          const std::string& source) {
  const Grains& g = s.grains;
  const std::size_t n = g.size();
  const LammpsModel l = lammps_model(s, cfg, o);
  const double r_max = *std::max_element(g.radius.begin(), g.radius.end());

  // Data file. Atom IDs are row + 1 (LAMMPS IDs start at 1), so an import sorted by ID gives
  // back the rows in order. The z extent only has to hold z = 0 (2D: periodic in z).
  std::ostringstream d;
  d << "LAMMPS data file from granular-sim: " << source << " (" << n
    << " disks of unit thickness; walls at ylo and yhi; in.granular holds the model)\n\n";
  d << n << " atoms\n1 atom types\n\n";
  d << exact(0.0) << " " << exact(s.walls.width) << " xlo xhi\n";
  d << exact(s.walls.y_bottom) << " " << exact(s.walls.y_top) << " ylo yhi\n";
  d << exact(-r_max) << " " << exact(r_max) << " zlo zhi\n\n";
  // Columns of atom_style sphere: id type diameter density x y z. LAMMPS gives a sphere's mass
  // from this density; in.granular resets it to a disk's with set density/disc.
  d << "Atoms # sphere\n\n";
  for (std::size_t k = 0; k < n; ++k)
    d << k + 1 << " 1 " << exact(2.0 * g.radius[k]) << " " << exact(s.model.density) << " "
      << exact(g.x[k]) << " " << exact(g.y[k]) << " 0\n";
  // Velocities of atom_style sphere: id vx vy vz wx wy wz; in 2D the spin is wz.
  d << "\nVelocities\n\n";
  for (std::size_t k = 0; k < n; ++k)
    d << k + 1 << " " << exact(g.vx[k]) << " " << exact(g.vy[k]) << " 0 0 0 " << exact(g.omega[k]) << "\n";

  // Input script.
  std::ostringstream in;
  in << "# LAMMPS input written by granular-sim export --lammps from " << source << "\n"
     << "# (" << n << " grains). This project's model in LAMMPS's terms; docs/LAMMPS.md derives\n"
     << "# every number. Run: lmp -in in.granular [-var steps N] [-var tile K]\n"
     << "#\n"
     << "# Maps exactly: disks of unit thickness (SI, per metre of thickness: masses kg/m, forces\n"
     << "#   N/m; set density/disc gives m = rho pi r^2 and nve/sphere disc I = m r^2 / 2), kn, kt,\n"
     << "#   mu, the normal force clamped at zero (limit_damping), the tangential spring s += vt dt\n"
     << "#   erased when the grains part, torques -r ft with the full radii, velocity Verlet with\n"
     << "#   the dashpots seeing the half-step velocities, dt, the skin and rebuild criterion, the\n"
     << "#   periodic x and two flat walls moving at constant velocity.\n"
     << "# Does not map exactly:\n"
     << "#   - damping: LAMMPS scales gamma by the contact's effective mass (1/s); this project\n"
     << "#     sets one damping ratio per pair (zeta = " << exact(s.model.zeta) << "), gamma = 2 zeta\n"
     << "#     sqrt(kn m_eff). gamma_n below is exact for two average grains (radius Rav); a pair of\n"
     << "#     effective mass m_eff is damped sqrt(m_eff / m_eff_av) times this project's.\n"
     << "#   - sliding: on the Coulomb limit LAMMPS rescales spring + dashpot to mu fn, this\n"
     << "#     project the spring alone (s = -ft / kt): the springs differ by gamma_t vt / kt.\n"
     << "#   - LAMMPS projects the 3-vector spring onto the new tangent plane each step (its length\n"
     << "#     shrinks by the cosine of the contact's rotation); here the spring is a scalar along t.\n"
     << "#   - walls: fix wall/gran has no limit_damping in this LAMMPS: the wall dashpot may pull.\n"
     << "#   - history: a data file cannot carry contact springs; they start at zero (exact for a\n"
     << "#     compacted packing, whose mu = 0 keeps every spring at zero). Masses are recomputed\n"
     << "#     from the density (to the last bit) and forces at setup from the full-step velocities.\n"
     << "\n"
     << "variable steps index " << o.steps << "\n"
     << "variable tile index 1      # copies of the packing along x (replicate)\n"
     << "variable vb index " << exact(l.v_bottom) << "   # bottom wall velocity along +y [m/s]\n"
     << "variable vt index " << exact(l.v_top) << "   # top wall velocity along +y [m/s]\n"
     << "variable yb0 equal " << exact(s.walls.y_bottom) << "\n"
     << "variable yt0 equal " << exact(s.walls.y_top) << "\n"
     << "variable rho equal " << exact(s.model.density) << "   # [kg/m^3], disks of unit thickness\n"
     << "\n"
     << "units si\n"
     << "dimension 2\n"
     << "# x periodic; y closed by the walls (m: the box may grow if the walls move apart)\n"
     << "boundary p m p\n"
     << "atom_style sphere\n"
     << "comm_modify vel yes\n"
     << "read_data " << o.data_name << "\n"
     << "replicate ${tile} 1 1\n"
     << "set group all density/disc ${rho}\n"
     << "\n"
     << "# Contact law (docs/MODEL.md): kn [N/m per m], kt, gamma_n, gamma_t [1/s per effective\n"
     << "# mass], mu, tangential damping on, the normal force never attractive.\n"
     << "pair_style gran/hooke/history " << exact(l.kn) << " " << exact(l.kt) << " " << exact(l.gamma_n)
     << " " << exact(l.gamma_t) << " " << exact(l.mu) << " 1 limit_damping\n"
     << "pair_coeff * *\n"
     << "timestep " << exact(l.dt) << "\n"
     << "neighbor " << exact(l.skin) << " bin\n"
     << "neigh_modify every 1 delay 0 check yes\n"
     << "\n"
     << "fix integrate all nve/sphere disc\n"
     << "fix plane all enforce2d\n"
     << "\n"
     << "# Walls: planes moving at constant velocity, y(t) = y0 + v t, as this project prescribes\n"
     << "# them; grain-wall damping per grain mass, exact for an average grain on a wall.\n"
     << "variable db equal v_vb*time\n"
     << "variable dt equal v_vt*time\n"
     << "region bottom plane 0 ${yb0} 0 0 1 0 side in move NULL v_db NULL units box\n"
     << "region top plane 0 ${yt0} 0 0 -1 0 side in move NULL v_dt NULL units box\n"
     << "fix bottom all wall/gran/region hooke/history " << exact(l.kn) << " " << exact(l.kt) << " "
     << exact(l.wall_gamma_n) << " " << exact(l.wall_gamma_t) << " " << exact(l.mu)
     << " 1 region bottom contacts\n"
     << "fix top all wall/gran/region hooke/history " << exact(l.kn) << " " << exact(l.kt) << " "
     << exact(l.wall_gamma_n) << " " << exact(l.wall_gamma_t) << " " << exact(l.mu)
     << " 1 region top contacts\n"
     << "\n"
     << "# Outputs in this project's conventions (compression positive): the normal force the\n"
     << "# grains exert on each wall [N/m], and the grain-grain part of the contact stress\n"
     << "# sigma = (1/A) sum f (x) l [Pa], A = W (y_top - y_bottom); stress/atom is minus the virial.\n"
     << "compute wall all reduce sum f_bottom[3] f_top[3]\n"
     << "compute pairstress all stress/atom NULL pair\n"
     << "compute virial all reduce sum c_pairstress[1] c_pairstress[2] c_pairstress[4]\n"
     << "variable gap equal (v_yt0+v_vt*time)-(v_yb0+v_vb*time)\n"
     << "variable area equal lx*v_gap\n"
     << "variable wall_bottom equal c_wall[1]\n"
     << "variable wall_top equal -c_wall[2]\n"
     << "variable sigma_xx_pairs equal -c_virial[1]/v_area\n"
     << "variable sigma_yy_pairs equal -c_virial[2]/v_area\n"
     << "thermo_style custom step time v_wall_bottom v_wall_top v_sigma_xx_pairs v_sigma_yy_pairs ke\n"
     << "thermo_modify format float %.10g\n"
     << "thermo " << std::max<std::int64_t>(1, o.steps / 10) << "\n"
     << "run ${steps}\n";
  return {d.str(), in.str()};
}

std::string export_lammps(const std::string& checkpoint, const std::string& dir, const LammpsOptions& o) {
  const ckpt::Checkpoint c = ckpt::read(checkpoint);
  const auto config = c.root.find(ckpt::names::root::config);
  if (config == c.root.end() || !std::holds_alternative<std::string>(config->second))
    throw ckpt::CheckpointError(checkpoint, "/config", "missing the run's configuration (root attribute config)");
  const Config cfg = parse_config(std::get<std::string>(config->second), checkpoint + ":/config");
  // The script writes gran/hooke/history: only the linear law maps onto it.
  if (cfg.contact.law != "linear")
    throw ConfigError(checkpoint + ":/config: contact.law = \"" + cfg.contact.law +
                      "\": export --lammps writes LAMMPS's gran/hooke/history, the linear law only");
  const Restored r = restore(c, cfg, checkpoint);
  const LammpsFiles files = lammps_export(r.system, cfg, o, fs::path(checkpoint).filename().string());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw UsageError(dir + ": cannot create the output directory");
  const fs::path data = fs::path(dir) / o.data_name, input = fs::path(dir) / "in.granular";
  write_text_atomic(data, files.data);
  write_text_atomic(input, files.input);
  return data.string() + ", " + input.string();
}

// ------------------------------------------------------------------------------------------
// Import.

bool is_lammps_data_file(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".data" || ext == ".lmp";
}

namespace {

struct Line {
  int number;
  std::string text;     // without the comment
  std::string comment;  // after '#', trimmed
};

std::vector<std::string> words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> w;
  for (std::string t; is >> t;) w.push_back(t);
  return w;
}

// A number of the file: the whole word must be one (no "1.5x").
bool number(const std::string& w, double& x) {
  char* end = nullptr;
  x = std::strtod(w.c_str(), &end);
  return end != w.c_str() && *end == '\0' && std::isfinite(x);
}
bool integer(const std::string& w, long long& x) {
  char* end = nullptr;
  x = std::strtoll(w.c_str(), &end, 10);
  return end != w.c_str() && *end == '\0';
}

// Section keywords of the LAMMPS data format (read_data); only Atoms is read, Velocities and
// Masses are skipped, the others belong to molecular or other atom styles.
bool is_section(const std::string& w) {
  static const char* const kSections[] = {
      "Atoms", "Velocities", "Masses", "Ellipsoids", "Lines", "Triangles", "Bodies", "Bonds",
      "Angles", "Dihedrals", "Impropers", "Pair", "PairIJ", "Bond", "Angle", "Dihedral",
      "Improper", "BondBond", "BondAngle", "MiddleBondTorsion", "EndBondTorsion",
      "AngleTorsion", "AngleAngleTorsion", "BondBond13", "AngleAngle"};
  return std::find(std::begin(kSections), std::end(kSections), w) != std::end(kSections);
}

// The file's lines after the title, blank and comment-only lines left out.
std::vector<Line> data_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PackingError(path + ": cannot open LAMMPS data file");
  std::vector<Line> lines;
  std::string raw;
  for (int k = 1; std::getline(in, raw); ++k) {
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (k == 1) continue;  // the title line
    const auto hash = raw.find('#');
    Line l{k, raw.substr(0, hash), ""};
    if (hash != std::string::npos) {
      const auto w = words(raw.substr(hash + 1));
      l.comment = w.empty() ? "" : w[0];
    }
    if (words(l.text).empty()) continue;
    lines.push_back(std::move(l));
  }
  return lines;
}

std::string at(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

struct Header {
  long long atoms = -1;
  double lo[3] = {NAN, NAN, NAN}, hi[3] = {NAN, NAN, NAN};
};

// The header, lines[0 .. q) up to the first section keyword: the atom count and the box.
Header parse_header(const std::vector<Line>& lines, std::size_t& q, const std::string& path) {
  Header h;
  for (; q < lines.size(); ++q) {
    const Line& l = lines[q];
    const auto w = words(l.text);
    if (is_section(w[0])) break;
    long long count;
    double a, b;
    if (w.size() == 2 && w[1] == "atoms" && integer(w[0], count)) {
      if (count < 1) throw PackingError(at(path, l.number) + "expected a positive number of atoms");
      h.atoms = count;
    } else if (w.size() >= 2 && integer(w[0], count) && !number(w[1], a)) {
      continue;  // another count (atom types, bonds, ...): not needed for a packing
    } else if (w.size() == 4 && number(w[0], a) && number(w[1], b) && w[2].size() == 3 &&
               w[3].size() == 3 && w[2][1] == 'l' && w[3][1] == 'h' && w[2][0] == w[3][0] &&
               w[2][0] >= 'x' && w[2][0] <= 'z') {
      const int axis = w[2][0] - 'x';
      if (!(a < b)) throw PackingError(at(path, l.number) + w[2] + " must be below " + w[3]);
      h.lo[axis] = a;
      h.hi[axis] = b;
    } else if (w.size() >= 4 && w[w.size() - 3] == "xy") {
      throw PackingError(at(path, l.number) + "a triclinic box (xy xz yz) is not a packing of this code: the "
                         "box must be rectangular, periodic in x and closed by walls in y");
    } else {
      throw PackingError(at(path, l.number) + "unrecognised header line '" + l.text +
                         "' (expected e.g. 'N atoms', 'xlo xhi', 'ylo yhi', 'zlo zhi')");
    }
  }
  if (h.atoms < 0) throw PackingError(path + ": header has no 'N atoms' line");
  for (int axis = 0; axis < 2; ++axis)
    if (std::isnan(h.lo[axis]))
      throw PackingError(path + ": header has no '" + std::string(1, char('x' + axis)) + "lo " +
                         std::string(1, char('x' + axis)) + "hi' line");
  return h;
}

struct Atom {
  long long id;
  double x, y, r;  // x from the box's left edge [m]
  int line;
};

// One line of an Atoms section of atom_style sphere: id type diameter density x y z [ix iy iz].
Atom parse_atom(const Line& l, const Header& h, const std::string& path) {
  const auto w = words(l.text);
  const std::string where = at(path, l.number);
  if (w.size() != 7 && w.size() != 10)
    throw PackingError(where + std::to_string(w.size()) + " columns, expected an atom of atom_style sphere: "
                       "id type diameter density x y z [ix iy iz] (7 or 10)");
  // The integer columns: id, type and the image flags (parsed, then ignored: wrapped, x is
  // the same place whatever image it is in).
  static const std::pair<std::size_t, const char*> kIntegers[] = {
      {0, "id"}, {1, "type"}, {7, "ix"}, {8, "iy"}, {9, "iz"}};
  long long id = 0;
  for (const auto& [col, column] : kIntegers) {
    long long v;
    if (col >= w.size()) break;
    if (!integer(w[col], v))
      throw PackingError(where + "column " + std::to_string(col + 1) + " (" + column + "): '" + w[col] +
                         "' is not an integer");
    if (col == 0) id = v;
  }
  const double dia = parse_field(w[2], 3, "diameter", where);
  parse_field(w[3], 4, "density", where);  // ignored, but a number of the file
  const double x = parse_field(w[4], 5, "x", where), y = parse_field(w[5], 6, "y", where);
  const double z = parse_field(w[6], 7, "z", where);
  if (id < 1) throw PackingError(where + "atom ID must be positive");
  if (z != 0.0) throw PackingError(where + "z = " + w[6] + ": a 2D packing needs z = 0");
  return {id, x - h.lo[0], y, 0.5 * dia, l.number};
}

// The sections after the header, lines[q ..): each keyword line is followed by its entries
// (one per atom for Atoms and Velocities); only the atoms are kept, in the order of their IDs.
std::vector<Atom> parse_atoms(const std::vector<Line>& lines, std::size_t q, const Header& h, const std::string& path) {
  std::vector<Atom> read;
  bool have_atoms = false;
  while (q < lines.size()) {
    const Line& head = lines[q];
    const std::string name = words(head.text)[0];
    if (!is_section(name) || words(head.text).size() != 1)
      throw PackingError(at(path, head.number) + "expected a section keyword (Atoms, Velocities, ...), found '" +
                         head.text + "'");
    ++q;
    if (name == "Masses") {
      while (q < lines.size() && !is_section(words(lines[q].text)[0])) ++q;
      continue;
    }
    if (name != "Atoms" && name != "Velocities")
      throw PackingError(at(path, head.number) + "section " + name + " is not part of a packing of disks "
                         "(atom_style sphere: Atoms, Velocities)");
    const bool atoms_section = name == "Atoms";
    if (atoms_section && !head.comment.empty() && head.comment != "sphere")
      throw PackingError(at(path, head.number) + "atom style '" + head.comment +
                         "': expected sphere (id type diameter density x y z)");
    if (atoms_section && have_atoms) throw PackingError(at(path, head.number) + "a second Atoms section");
    for (long long k = 0; k < h.atoms; ++k, ++q) {
      if (q >= lines.size() || (is_section(words(lines[q].text)[0])))
        throw PackingError(path + ": " + name + " (line " + std::to_string(head.number) + ") has " +
                           std::to_string(k) + " entries, the header says " + std::to_string(h.atoms) + " atoms");
      if (atoms_section) read.push_back(parse_atom(lines[q], h, path));
    }
    if (atoms_section) have_atoms = true;
  }
  if (!have_atoms) throw PackingError(path + ": no Atoms section");
  std::stable_sort(read.begin(), read.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < read.size(); ++k)
    if (read[k].id == read[k - 1].id)
      throw PackingError(at(path, read[k].line) + "atom ID " + std::to_string(read[k].id) + " repeats line " +
                         std::to_string(read[k - 1].line));
  return read;
}

}  // namespace

Packing read_lammps_packing(const std::string& path, const Config& c) {
  const std::vector<Line> lines = data_lines(path);
  std::size_t q = 0;
  const Header h = parse_header(lines, q, path);
  const std::vector<Atom> read = parse_atoms(lines, q, h, path);
  Packing p;
  p.walls.width = h.hi[0] - h.lo[0];
  p.walls.y_bottom = h.lo[1];
  p.walls.y_top = h.hi[1];
  p.origin.file = path;
  p.origin.label = "atom";
  p.origin.box = "the file's box: xlo xhi, ylo yhi";
  p.grains.resize(read.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    p.grains.id[k] = static_cast<std::int64_t>(k);
    p.grains.x[k] = read[k].x;
    p.grains.y[k] = read[k].y;
    p.grains.radius[k] = read[k].r;
    p.origin.number.push_back(read[k].id);
    p.origin.place.push_back(read[k].line);
  }
  check_packing(p, c);
  return p;
}

}  // namespace gs
