#include "app/snapshot.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <xxhash.h>

#include "checkpoints/schema.hpp"
#include "gs/version.hpp"
#include "sim/generate.hpp"
#include "sim/measure.hpp"
#include "app/packing_input.hpp"
#include "sim/neighbors.hpp"

namespace gs {

std::string run_id_of(const std::string& config_toml) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(XXH3_64bits(config_toml.data(), config_toml.size())));
  return buf;
}

namespace {

std::vector<std::int64_t> widen(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

// A float64 column that must have as many rows as the group's key column (`key`, e.g.
// /state/grains/id); a mismatch names the dataset.
const std::vector<double>& checked_column(const ckpt::Group& g, const std::string& where, const char* name,
                                          std::size_t rows, const std::string& key, const std::string& file) {
  const auto& v = g.doubles(name, where);
  if (v.size() != rows)
    throw ckpt::CheckpointError(file, where + "/" + name,
                                "expected " + std::to_string(rows) + " rows like " + key + ", found " +
                                    std::to_string(v.size()));
  return v;
}

// Frees a column of a checkpoint the caller gave up (restore(&&)) once the state holds it.
template <class T>
void give_up(const std::vector<T>& v) {
  std::vector<T>().swap(const_cast<std::vector<T>&>(v));
}

// The same column copied into the engine's storage (sim/column.hpp); from a checkpoint the
// caller gave up (take: restore(&&)), the checkpoint's copy is freed at once, so a large
// restore holds the state once plus one column, not twice.
Column<double> sized_column(const ckpt::Group& g, bool take, const std::string& where, const char* name,
                            std::size_t rows, const std::string& key, const std::string& file) {
  const auto& v = checked_column(g, where, name, rows, key, file);
  Column<double> out = to_column(v);
  if (take) give_up(v);
  return out;
}

// The same column moved out of a checkpoint the caller gave up, or copied from one it keeps
// (for the contact history, whose std::vector columns the checkpoint's match).
std::vector<double> moved_column(const ckpt::Group& g, bool take, const std::string& where, const char* name,
                                 std::size_t rows, const std::string& key, const std::string& file) {
  const auto& v = checked_column(g, where, name, rows, key, file);
  return take ? std::move(const_cast<std::vector<double>&>(v)) : v;
}

Column<double> sized_doubles(const ckpt::Group& g, const std::string& where, const char* name,
                             std::size_t rows, const std::string& key, const std::string& file) {
  return sized_column(g, false, where, name, rows, key, file);
}

ckpt::Group samples_group(const std::vector<Sample>& smp) {
  std::vector<std::int64_t> step, phase;
  std::vector<double> t, e, sxx, syy, sxy, wb, wt, por, z, ke, rate;
  for (const Sample& m : smp) {
    step.push_back(m.step);
    phase.push_back(m.phase);
    t.push_back(m.time);
    e.push_back(m.eps_yy);
    sxx.push_back(m.sigma_xx);
    syy.push_back(m.sigma_yy);
    sxy.push_back(m.sigma_xy);
    wb.push_back(m.wall_force_bottom);
    wt.push_back(m.wall_force_top);
    por.push_back(m.porosity);
    z.push_back(m.coordination);
    ke.push_back(m.kinetic_energy);
    rate.push_back(m.strain_rate);
  }
  ckpt::Group g;
  g.columns = {{"step", step}, {"phase", phase}, {"time", t}, {"eps_yy", e}, {"sigma_xx", sxx},
               {"sigma_yy", syy}, {"sigma_xy", sxy}, {"wall_force_bottom", wb}, {"wall_force_top", wt},
               {"porosity", por}, {"coordination", z}, {"kinetic_energy", ke}, {"strain_rate", rate}};
  return g;
}

// The /peak groups of a cycle's checkpoint (docs/CHECKPOINT.md).
void add_peak_groups(ckpt::Checkpoint& c, const PeakState& p, double mean_radius) {
  ckpt::Group top;
  top.attributes = {{"cycle", p.cycle}, {"step", p.step}, {"time", p.time}, {"eps_yy", p.sample.eps_yy},
                    {"sigma_xx", p.sample.sigma_xx}, {"sigma_yy", p.sample.sigma_yy}, {"sigma_xy", p.sample.sigma_xy},
                    {"mean_radius", mean_radius}, {"width", p.walls.width},
                    {"y_bottom", p.walls.y_bottom}, {"y_top", p.walls.y_top}};
  ckpt::Group grains;
  grains.columns = {{"id", p.id}, {"x", p.x}, {"y", p.y}, {"radius", p.radius}};
  const PeakState::Contacts& pc = p.contacts;
  ckpt::Group contacts;
  contacts.columns = {{"i", pc.i}, {"j", pc.j}, {"normal_force", pc.normal_force},
                      {"tangential_force", pc.tangential_force}, {"overlap", pc.overlap},
                      {"branch_x", pc.branch_x}, {"branch_y", pc.branch_y}, {"normal_x", pc.normal_x},
                      {"normal_y", pc.normal_y}};
  const PeakState::WallContacts& pw = p.wall_contacts;
  ckpt::Group walls;
  walls.columns = {{"grain", pw.grain}, {"wall", pw.wall}, {"normal_force", pw.normal_force},
                   {"tangential_force", pw.tangential_force}, {"overlap", pw.overlap}};
  c.groups["peak"] = std::move(top);
  c.groups["peak/grains"] = std::move(grains);
  c.groups["peak/contacts"] = std::move(contacts);
  c.groups["peak/wall_contacts"] = std::move(walls);
}

}  // namespace

ckpt::Checkpoint make_checkpoint(const System& s, const ProtocolState& p, const CycleRecord& rec,
                                 const RunInfo& info) {
  ckpt::Checkpoint c;
  c.root = {{"producer", std::string(kProducer)}, {"run_id", info.run_id}, {"cycle", p.cycle},
            {"step", s.step}, {"time", s.time}, {"config", info.config_toml}};
  const Grains& g = s.grains;
  ckpt::Group grains;
  const auto v = [](const auto& c) { return to_vector(c); };
  grains.columns = {{"id", v(g.id)}, {"x", v(g.x)}, {"y", v(g.y)}, {"vx", v(g.vx)}, {"vy", v(g.vy)},
                    {"omega", v(g.omega)}, {"radius", v(g.radius)}, {"mass", v(g.mass)},
                    {"inertia", v(g.inertia)}, {"fx", v(g.fx)}, {"fy", v(g.fy)}, {"torque", v(g.torque)},
                    {"wall_spring_bottom", v(g.wall_spring_bottom)}, {"wall_spring_top", v(g.wall_spring_top)},
                    {"wall_normal_force_bottom", v(s.wall.fn_bottom)},
                    {"wall_tangential_force_bottom", v(s.wall.ft_bottom)},
                    {"wall_overlap_bottom", v(s.wall.overlap_bottom)}, {"wall_normal_force_top", v(s.wall.fn_top)},
                    {"wall_tangential_force_top", v(s.wall.ft_top)}, {"wall_overlap_top", v(s.wall.overlap_top)}};
  const ContactHistory h = contact_history(s);
  ckpt::Group contacts;
  contacts.columns = {{"i", widen(h.i)}, {"j", widen(h.j)}, {"spring", h.spring}, {"normal_force", h.fn},
                      {"tangential_force", h.ft}, {"overlap", h.overlap}, {"normal_x", h.nx}, {"normal_y", h.ny}};
  ckpt::Group walls;
  // Forces the grains exert on the walls [N/m]: the opposite of the walls' forces on the grains
  // (bottom wall: (-ft, fn) on a grain; top wall: (ft, -fn)).
  const WallLoad load = wall_load(s);
  walls.attributes = {{"width", s.walls.width}, {"y_bottom", s.walls.y_bottom}, {"y_top", s.walls.y_top},
                      {"v_bottom", s.walls.v_bottom}, {"v_top", s.walls.v_top},
                      {"force_bottom_x", load.bottom_shear}, {"force_bottom_y", -load.bottom},
                      {"force_top_x", -load.top_shear}, {"force_top_y", load.top}};
  ckpt::Group proto;
  proto.attributes = {{"phase", std::string(phase_name(p.phase))}, {"cycle", p.cycle}, {"phase_step", p.phase_step},
                      {"step", s.step}, {"time", s.time}, {"dt", s.model.dt}, {"friction", p.friction},
                      {"mu_now", s.mu}, {"compaction_y_bottom", p.compaction_y_bottom},
                      {"compaction_y_top", p.compaction_y_top}, {"compaction_speed", p.compaction_speed},
                      {"approach_done", static_cast<std::int64_t>(p.approach_done)},
                      {"approach_step", p.approach_step},
                      {"relax_kinetic0", p.relax_kinetic0}, {"height0", p.height0}, {"center", p.center},
                      {"strain_rate", p.strain_rate}, {"branch_steps", p.branch_steps},
                      {"interval", p.interval}, {"interval_start", p.interval_start},
                      {"interval_steps", p.interval_steps},
                      {"last_loop_distance", p.last_loop_distance}, {"rng_state", p.rng_state},
                      {"finish_reason", p.finish_reason}};
  proto.columns = {{"previous_loop_sigma_yy", p.previous_loop}, {"cycle_loop_area", p.cycle_loop_area},
                   {"cycle_sigma_yy_peak", p.cycle_sigma_yy_peak},
                   {"cycle_residual_porosity", p.cycle_residual_porosity}};
  c.groups = {{"state/grains", grains}, {"state/contacts", contacts}, {"state/walls", walls},
              {"state/protocol", proto}, {"samples", samples_group(rec.samples)}};
  if (rec.peak) add_peak_groups(c, *rec.peak, s.model.mean_radius);
  ckpt::label_units(c);  // every column and float64 attribute with its unit (checkpoints/schema.cpp)
  return c;
}

namespace {

// take: the checkpoint is the caller's to give up (restore(Checkpoint&&)): its columns move
// into the system instead of being copied, so a large restore holds one copy of the state,
// not two (docs/PERFORMANCE.md, memory per grain).
Restored restore_from(const ckpt::Checkpoint& c, bool take, const Config& cfg, const std::string& file) {
  const ckpt::Group& gg = c.group("state/grains");
  const std::string gw = "/state/grains";
  Grains g;
  g.id = to_column(gg.integers("id", gw));
  if (take) give_up(gg.integers("id", gw));
  const std::size_t n = g.id.size();
  const auto column = [&](const char* name) { return sized_column(gg, take, gw, name, n, gw + "/id", file); };
  g.x = column("x");
  g.y = column("y");
  g.vx = column("vx");
  g.vy = column("vy");
  g.omega = column("omega");
  g.radius = column("radius");
  g.mass = column("mass");
  g.inertia = column("inertia");
  g.fx = column("fx");
  g.fy = column("fy");
  g.torque = column("torque");
  g.wall_spring_bottom = column("wall_spring_bottom");
  g.wall_spring_top = column("wall_spring_top");
  WallContacts wall;
  wall.fn_bottom = column("wall_normal_force_bottom");
  wall.ft_bottom = column("wall_tangential_force_bottom");
  wall.overlap_bottom = column("wall_overlap_bottom");
  wall.fn_top = column("wall_normal_force_top");
  wall.ft_top = column("wall_tangential_force_top");
  wall.overlap_top = column("wall_overlap_top");
  if (n == 0) throw ckpt::CheckpointError(file, gw, "no grains");

  const ckpt::Group& wg = c.group("state/walls");
  const std::string ww = "/state/walls";
  Walls walls;
  walls.width = wg.real("width", ww);
  walls.y_bottom = wg.real("y_bottom", ww);
  walls.y_top = wg.real("y_top", ww);
  walls.v_bottom = wg.real("v_bottom", ww);
  walls.v_top = wg.real("v_top", ww);

  const ckpt::Group& pg = c.group("state/protocol");
  const std::string pw = "/state/protocol";
  ProtocolState p;
  try {
    p.phase = phase_from_name(pg.text("phase", pw));
  } catch (const std::invalid_argument& e) {
    throw ckpt::CheckpointError(file, pw + "/phase", e.what());
  }
  p.cycle = pg.integer("cycle", pw);
  p.phase_step = pg.integer("phase_step", pw);
  p.friction = pg.real("friction", pw);
  p.compaction_y_bottom = pg.real("compaction_y_bottom", pw);
  p.compaction_y_top = pg.real("compaction_y_top", pw);
  p.compaction_speed = pg.real("compaction_speed", pw);
  p.approach_done = pg.integer("approach_done", pw) != 0;
  p.approach_step = pg.integer("approach_step", pw);
  p.relax_kinetic0 = pg.real("relax_kinetic0", pw);
  p.height0 = pg.real("height0", pw);
  p.center = pg.real("center", pw);
  p.strain_rate = pg.real("strain_rate", pw);
  p.branch_steps = pg.integer("branch_steps", pw);
  p.interval = pg.integer("interval", pw);
  p.interval_start = pg.integer("interval_start", pw);
  p.interval_steps = pg.integer("interval_steps", pw);
  // Format 1 wrote -1 for "no two loops yet", format 2 NaN.
  p.last_loop_distance = pg.real("last_loop_distance", pw);
  if (p.last_loop_distance < 0) p.last_loop_distance = std::numeric_limits<double>::quiet_NaN();
  p.rng_state = pg.text("rng_state", pw);
  p.finish_reason = pg.text("finish_reason", pw);
  p.previous_loop = pg.doubles("previous_loop_sigma_yy", pw);
  // The per-cycle series of the statistical limit-cycle test; a checkpoint written before
  // they were recorded has none, and the test then counts its window from the resume on.
  for (auto [name, series] : {std::pair{"cycle_loop_area", &p.cycle_loop_area},
                              std::pair{"cycle_sigma_yy_peak", &p.cycle_sigma_yy_peak},
                              std::pair{"cycle_residual_porosity", &p.cycle_residual_porosity}})
    if (pg.columns.count(name)) *series = pg.doubles(name, pw);

  // Masses and inertia are state, not recomputed: the checkpoint is the exact truth.
  const double r_min = *std::min_element(g.radius.begin(), g.radius.end());
  Model model = make_model(cfg, r_min);
  const double dt = pg.real("dt", pw);
  if (dt != model.dt)
    throw ckpt::CheckpointError(file, pw + "/dt", "time step differs from the one run.toml gives");

  Restored r;
  System& s = r.system;
  s.model = model;
  s.grains = std::move(g);
  s.walls = walls;
  s.wall = std::move(wall);
  s.mu = pg.real("mu_now", pw);
  s.step = pg.integer("step", pw);
  s.time = pg.real("time", pw);
  // The contact history first, in its compact form (int32 rows, no normals), with the
  // checkpoint's contact columns given up where the caller allows: the neighbour build below
  // is the restore's peak of memory, and these columns would double its contact part.
  const ckpt::Group& cg = c.group("state/contacts");
  const std::string cw = "/state/contacts";
  const auto& ci = cg.integers("i", cw);
  const auto& cj = cg.integers("j", cw);
  const auto contact_column = [&](const char* name) {
    return moved_column(cg, take, cw, name, ci.size(), cw + "/i", file);
  };
  ContactHistory h;
  h.spring = contact_column("spring");
  h.fn = contact_column("normal_force");
  h.ft = contact_column("tangential_force");
  h.overlap = contact_column("overlap");
  // The normals are part of the schema (the analyzer reads them) but follow from the
  // positions: checked for length, not loaded (set_history does not use them).
  for (const char* name : {"normal_x", "normal_y"}) checked_column(cg, cw, name, ci.size(), cw + "/i", file);
  if (cj.size() != ci.size()) throw ckpt::CheckpointError(file, cw + "/j", "length differs from /state/contacts/i");
  h.i.reserve(ci.size());
  h.j.reserve(ci.size());
  for (std::size_t q = 0; q < ci.size(); ++q) {
    if (ci[q] < 0 || cj[q] <= ci[q] || cj[q] >= static_cast<std::int64_t>(n) ||
        (q > 0 && (ci[q] < ci[q - 1] || (ci[q] == ci[q - 1] && cj[q] <= cj[q - 1]))))
      throw ckpt::CheckpointError(file, cw, "contact " + std::to_string(q) + " is not a sorted pair i < j < N");
    h.i.push_back(static_cast<std::int32_t>(ci[q]));
    h.j.push_back(static_cast<std::int32_t>(cj[q]));
  }
  if (take) {
    for (const char* name : {"i", "j"}) give_up(cg.integers(name, cw));
    for (const char* name : {"normal_x", "normal_y"}) give_up(cg.doubles(name, cw));
#if defined(__GLIBC__)
    // The columns just freed may sit inside malloc's heap (its mmap threshold grows with the
    // blocks it frees), which keeps them resident: give those pages back before the build.
    malloc_trim(0);
#endif
  }
  build_neighbors(s);
  try {
    set_history(s, h);
  } catch (const std::invalid_argument& e) {
    throw ckpt::CheckpointError(file, cw, e.what());
  }
  r.protocol = std::move(p);
  return r;
}

}  // namespace

Restored restore(const ckpt::Checkpoint& c, const Config& cfg, const std::string& file) {
  return restore_from(c, false, cfg, file);
}

Restored restore(ckpt::Checkpoint&& c, const Config& cfg, const std::string& file) {
  ckpt::Checkpoint owned = std::move(c);  // freed on return, whatever happens
  return restore_from(owned, true, cfg, file);
}

Packing packing_from_checkpoint(const ckpt::Checkpoint& c, const std::string& file) {
  const ckpt::Group& gg = c.group("state/grains");
  const ckpt::Group& wg = c.group("state/walls");
  const std::string gw = "/state/grains";
  Packing p;
  p.grains.id = to_column(gg.integers("id", gw));
  const std::size_t n = p.grains.id.size();
  p.grains.resize(n);
  for (auto [name, dst] : {std::pair{"x", &p.grains.x}, {"y", &p.grains.y}, {"radius", &p.grains.radius}}) {
    *dst = sized_doubles(gg, gw, name, n, gw + "/id", file);
  }
  p.walls.width = wg.real("width", "/state/walls");
  p.walls.y_bottom = wg.real("y_bottom", "/state/walls");
  p.walls.y_top = wg.real("y_top", "/state/walls");
  PackingOrigin& o = p.origin;
  o.file = file;
  o.rows = true;
  o.box = "the box of /state/walls";
  o.number.assign(p.grains.id.begin(), p.grains.id.end());
  o.place.resize(n);
  for (std::size_t k = 0; k < n; ++k) o.place[k] = static_cast<std::int64_t>(k);
  return p;
}

Packing packing_from_checkpoint(const ckpt::Checkpoint& c, const std::string& file, const Config& cfg) {
  Packing p = packing_from_checkpoint(c, file);
  check_packing(p, cfg);
  return p;
}

}  // namespace gs
