#include "app/snapshot.hpp"

#include <algorithm>
#include <limits>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "checkpoints/names.hpp"
#include "checkpoints/schema.hpp"
#include "gs/version.hpp"
#include "sim/generate.hpp"
#include "sim/measure.hpp"
#include "app/packing_input.hpp"
#include "sim/neighbors.hpp"

namespace gs {

namespace {

// The checkpoint's names (checkpoints/names.hpp), spelled as paths: state::grains::x is the
// dataset /state/grains/x, peak::sigma_yy the attribute sigma_yy of /peak.
namespace root = ckpt::names::root;
namespace state = ckpt::names::state;
namespace samples = ckpt::names::samples;
namespace peak = ckpt::names::peak;
using ckpt::names::hdf5_path;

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
  g.columns = {{samples::step, step},
               {samples::phase, phase},
               {samples::time, t},
               {samples::eps_yy, e},
               {samples::sigma_xx, sxx},
               {samples::sigma_yy, syy},
               {samples::sigma_xy, sxy},
               {samples::wall_force_bottom, wb},
               {samples::wall_force_top, wt},
               {samples::porosity, por},
               {samples::coordination, z},
               {samples::kinetic_energy, ke},
               {samples::strain_rate, rate}};
  return g;
}

// The /peak groups of a cycle's checkpoint (docs/CHECKPOINT.md).
void add_peak_groups(ckpt::Checkpoint& c, const PeakState& p, double mean_radius) {
  ckpt::Group top;
  top.attributes = {{peak::cycle, p.cycle},
                    {peak::step, p.step},
                    {peak::time, p.time},
                    {peak::eps_yy, p.sample.eps_yy},
                    {peak::sigma_xx, p.sample.sigma_xx},
                    {peak::sigma_yy, p.sample.sigma_yy},
                    {peak::sigma_xy, p.sample.sigma_xy},
                    {peak::mean_radius, mean_radius},
                    {peak::width, p.walls.width},
                    {peak::y_bottom, p.walls.y_bottom},
                    {peak::y_top, p.walls.y_top}};
  ckpt::Group grains;
  grains.columns = {{peak::grains::id, p.id}, {peak::grains::x, p.x}, {peak::grains::y, p.y},
                    {peak::grains::radius, p.radius}};
  const PeakState::Contacts& pc = p.contacts;
  ckpt::Group contacts;
  contacts.columns = {{peak::contacts::i, pc.i},
                      {peak::contacts::j, pc.j},
                      {peak::contacts::normal_force, pc.normal_force},
                      {peak::contacts::tangential_force, pc.tangential_force},
                      {peak::contacts::overlap, pc.overlap},
                      {peak::contacts::branch_x, pc.branch_x},
                      {peak::contacts::branch_y, pc.branch_y},
                      {peak::contacts::normal_x, pc.normal_x},
                      {peak::contacts::normal_y, pc.normal_y}};
  const PeakState::WallContacts& pw = p.wall_contacts;
  ckpt::Group walls;
  walls.columns = {{peak::wall_contacts::grain, pw.grain},
                   {peak::wall_contacts::wall, pw.wall},
                   {peak::wall_contacts::normal_force, pw.normal_force},
                   {peak::wall_contacts::tangential_force, pw.tangential_force},
                   {peak::wall_contacts::overlap, pw.overlap}};
  c.groups[peak::kGroup] = std::move(top);
  c.groups[peak::grains::kGroup] = std::move(grains);
  c.groups[peak::contacts::kGroup] = std::move(contacts);
  c.groups[peak::wall_contacts::kGroup] = std::move(walls);
}

}  // namespace

ckpt::Checkpoint make_checkpoint(const System& s, const ProtocolState& p, const CycleRecord& rec,
                                 const RunInfo& info) {
  ckpt::Checkpoint c;
  c.root = {{root::producer, std::string(kProducer)}, {root::run_id, info.run_id}, {root::cycle, p.cycle},
            {root::step, s.step}, {root::time, s.time}, {root::config, info.config_toml}};
  const Grains& g = s.grains;
  ckpt::Group grains;
  const auto v = [](const auto& c) { return to_vector(c); };
  grains.columns = {{state::grains::id, v(g.id)}, {state::grains::x, v(g.x)}, {state::grains::y, v(g.y)},
                    {state::grains::vx, v(g.vx)}, {state::grains::vy, v(g.vy)}, {state::grains::omega, v(g.omega)},
                    {state::grains::radius, v(g.radius)}, {state::grains::mass, v(g.mass)},
                    {state::grains::inertia, v(g.inertia)}, {state::grains::fx, v(g.fx)},
                    {state::grains::fy, v(g.fy)}, {state::grains::torque, v(g.torque)},
                    {state::grains::wall_spring_bottom, v(g.wall_spring_bottom)},
                    {state::grains::wall_spring_top, v(g.wall_spring_top)},
                    {state::grains::wall_normal_force_bottom, v(s.wall.fn_bottom)},
                    {state::grains::wall_tangential_force_bottom, v(s.wall.ft_bottom)},
                    {state::grains::wall_overlap_bottom, v(s.wall.overlap_bottom)},
                    {state::grains::wall_normal_force_top, v(s.wall.fn_top)},
                    {state::grains::wall_tangential_force_top, v(s.wall.ft_top)},
                    {state::grains::wall_overlap_top, v(s.wall.overlap_top)}};
  const ContactHistory h = contact_history(s);
  ckpt::Group contacts;
  contacts.columns = {{state::contacts::i, widen(h.i)}, {state::contacts::j, widen(h.j)},
                      {state::contacts::spring, h.spring}, {state::contacts::normal_force, h.fn},
                      {state::contacts::tangential_force, h.ft}, {state::contacts::overlap, h.overlap},
                      {state::contacts::normal_x, h.nx}, {state::contacts::normal_y, h.ny}};
  ckpt::Group walls;
  // Forces the grains exert on the walls [N/m]: the opposite of the walls' forces on the grains
  // (bottom wall: (-ft, fn) on a grain; top wall: (ft, -fn)).
  const WallLoad load = wall_load(s);
  walls.attributes = {{state::walls::width, s.walls.width}, {state::walls::y_bottom, s.walls.y_bottom},
                      {state::walls::y_top, s.walls.y_top}, {state::walls::v_bottom, s.walls.v_bottom},
                      {state::walls::v_top, s.walls.v_top}, {state::walls::force_bottom_x, load.bottom_shear},
                      {state::walls::force_bottom_y, -load.bottom}, {state::walls::force_top_x, -load.top_shear},
                      {state::walls::force_top_y, load.top}};
  ckpt::Group proto;
  proto.attributes = {{state::protocol::phase, std::string(phase_name(p.phase))}, {state::protocol::cycle, p.cycle},
                      {state::protocol::phase_step, p.phase_step}, {state::protocol::step, s.step},
                      {state::protocol::time, s.time}, {state::protocol::dt, s.model.dt},
                      {state::protocol::friction, p.friction}, {state::protocol::mu_now, s.mu},
                      {state::protocol::compaction_y_bottom, p.compaction_y_bottom},
                      {state::protocol::compaction_y_top, p.compaction_y_top},
                      {state::protocol::compaction_speed, p.compaction_speed},
                      {state::protocol::approach_done, static_cast<std::int64_t>(p.approach_done)},
                      {state::protocol::approach_step, p.approach_step},
                      {state::protocol::relax_kinetic0, p.relax_kinetic0}, {state::protocol::height0, p.height0},
                      {state::protocol::center, p.center}, {state::protocol::strain_rate, p.strain_rate},
                      {state::protocol::branch_steps, p.branch_steps}, {state::protocol::interval, p.interval},
                      {state::protocol::interval_start, p.interval_start},
                      {state::protocol::interval_steps, p.interval_steps},
                      {state::protocol::last_loop_distance, p.last_loop_distance},
                      {state::protocol::rng_state, p.rng_state}, {state::protocol::finish_reason, p.finish_reason}};
  proto.columns = {{state::protocol::previous_loop_sigma_yy, p.previous_loop},
                   {state::protocol::cycle_loop_area, p.cycle_loop_area},
                   {state::protocol::cycle_sigma_yy_peak, p.cycle_sigma_yy_peak},
                   {state::protocol::cycle_residual_porosity, p.cycle_residual_porosity}};
  c.groups = {{state::grains::kGroup, grains},
              {state::contacts::kGroup, contacts},
              {state::walls::kGroup, walls},
              {state::protocol::kGroup, proto},
              {samples::kGroup, samples_group(rec.samples)}};
  if (rec.peak) add_peak_groups(c, *rec.peak, s.model.mean_radius);
  ckpt::label_units(c);  // every column and float64 attribute with its unit (checkpoints/schema.cpp)
  return c;
}

namespace {

// The grains' columns of /state/grains and their wall contacts.
struct RestoredGrains {
  Grains grains;
  WallContacts wall;
};
RestoredGrains restore_grains(const ckpt::Checkpoint& c, bool take, const std::string& file) {
  RestoredGrains out;
  const ckpt::Group& gg = c.group(state::grains::kGroup);
  const std::string gw = hdf5_path(state::grains::kGroup);
  out.grains.id = to_column(gg.integers(state::grains::id, gw));
  if (take) give_up(gg.integers(state::grains::id, gw));
  const std::size_t n = out.grains.id.size();
  const std::string key = hdf5_path(state::grains::kGroup, state::grains::id);  // every column has its rows
  const auto column = [&](const char* name) { return sized_column(gg, take, gw, name, n, key, file); };
  out.grains.x = column(state::grains::x);
  out.grains.y = column(state::grains::y);
  out.grains.vx = column(state::grains::vx);
  out.grains.vy = column(state::grains::vy);
  out.grains.omega = column(state::grains::omega);
  out.grains.radius = column(state::grains::radius);
  out.grains.mass = column(state::grains::mass);
  out.grains.inertia = column(state::grains::inertia);
  out.grains.fx = column(state::grains::fx);
  out.grains.fy = column(state::grains::fy);
  out.grains.torque = column(state::grains::torque);
  out.grains.wall_spring_bottom = column(state::grains::wall_spring_bottom);
  out.grains.wall_spring_top = column(state::grains::wall_spring_top);
  out.wall.fn_bottom = column(state::grains::wall_normal_force_bottom);
  out.wall.ft_bottom = column(state::grains::wall_tangential_force_bottom);
  out.wall.overlap_bottom = column(state::grains::wall_overlap_bottom);
  out.wall.fn_top = column(state::grains::wall_normal_force_top);
  out.wall.ft_top = column(state::grains::wall_tangential_force_top);
  out.wall.overlap_top = column(state::grains::wall_overlap_top);
  if (n == 0) throw ckpt::CheckpointError(file, gw, "no grains");
  return out;
}

Walls restore_walls(const ckpt::Checkpoint& c) {
  const ckpt::Group& wg = c.group(state::walls::kGroup);
  const std::string ww = hdf5_path(state::walls::kGroup);
  Walls walls;
  walls.width = wg.real(state::walls::width, ww);
  walls.y_bottom = wg.real(state::walls::y_bottom, ww);
  walls.y_top = wg.real(state::walls::y_top, ww);
  walls.v_bottom = wg.real(state::walls::v_bottom, ww);
  walls.v_top = wg.real(state::walls::v_top, ww);
  return walls;
}

ProtocolState restore_protocol_state(const ckpt::Checkpoint& c, const std::string& file) {
  const ckpt::Group& pg = c.group(state::protocol::kGroup);
  const std::string pw = hdf5_path(state::protocol::kGroup);
  ProtocolState p;
  try {
    p.phase = phase_from_name(pg.text(state::protocol::phase, pw));
  } catch (const std::invalid_argument& e) {
    throw ckpt::CheckpointError(file, hdf5_path(state::protocol::kGroup, state::protocol::phase), e.what());
  }
  p.cycle = pg.integer(state::protocol::cycle, pw);
  p.phase_step = pg.integer(state::protocol::phase_step, pw);
  p.friction = pg.real(state::protocol::friction, pw);
  p.compaction_y_bottom = pg.real(state::protocol::compaction_y_bottom, pw);
  p.compaction_y_top = pg.real(state::protocol::compaction_y_top, pw);
  p.compaction_speed = pg.real(state::protocol::compaction_speed, pw);
  p.approach_done = pg.integer(state::protocol::approach_done, pw) != 0;
  p.approach_step = pg.integer(state::protocol::approach_step, pw);
  p.relax_kinetic0 = pg.real(state::protocol::relax_kinetic0, pw);
  p.height0 = pg.real(state::protocol::height0, pw);
  p.center = pg.real(state::protocol::center, pw);
  p.strain_rate = pg.real(state::protocol::strain_rate, pw);
  p.branch_steps = pg.integer(state::protocol::branch_steps, pw);
  p.interval = pg.integer(state::protocol::interval, pw);
  p.interval_start = pg.integer(state::protocol::interval_start, pw);
  p.interval_steps = pg.integer(state::protocol::interval_steps, pw);
  // Format 1 wrote -1 for "no two loops yet", format 2 NaN.
  p.last_loop_distance = pg.real(state::protocol::last_loop_distance, pw);
  if (p.last_loop_distance < 0) p.last_loop_distance = std::numeric_limits<double>::quiet_NaN();
  p.rng_state = pg.text(state::protocol::rng_state, pw);
  p.finish_reason = pg.text(state::protocol::finish_reason, pw);
  p.previous_loop = pg.doubles(state::protocol::previous_loop_sigma_yy, pw);
  // The per-cycle series of the statistical limit-cycle test; a checkpoint written before
  // they were recorded has none, and the test then counts its window from the resume on.
  for (auto [name, series] : {std::pair{state::protocol::cycle_loop_area, &p.cycle_loop_area},
                              std::pair{state::protocol::cycle_sigma_yy_peak, &p.cycle_sigma_yy_peak},
                              std::pair{state::protocol::cycle_residual_porosity, &p.cycle_residual_porosity}})
    if (pg.columns.count(name)) *series = pg.doubles(name, pw);
  return p;
}

// The contact history of /state/contacts in its compact form (int32 rows, no normals), the
// pairs checked to be sorted pairs i < j < n.
ContactHistory restore_contact_history(const ckpt::Checkpoint& c, bool take, std::size_t n, const std::string& file) {
  const ckpt::Group& cg = c.group(state::contacts::kGroup);
  const std::string cw = hdf5_path(state::contacts::kGroup);
  const auto& ci = cg.integers(state::contacts::i, cw);
  const auto& cj = cg.integers(state::contacts::j, cw);
  const std::string key_i = hdf5_path(state::contacts::kGroup, state::contacts::i);  // every column has its rows
  const auto contact_column = [&](const char* name) {
    return moved_column(cg, take, cw, name, ci.size(), key_i, file);
  };
  ContactHistory h;
  h.spring = contact_column(state::contacts::spring);
  h.fn = contact_column(state::contacts::normal_force);
  h.ft = contact_column(state::contacts::tangential_force);
  h.overlap = contact_column(state::contacts::overlap);
  // The normals are part of the schema (the analyzer reads them) but follow from the
  // positions: checked for length, not loaded (set_history does not use them).
  for (const char* name : {state::contacts::normal_x, state::contacts::normal_y})
    checked_column(cg, cw, name, ci.size(), key_i, file);
  if (cj.size() != ci.size())
    throw ckpt::CheckpointError(file, hdf5_path(state::contacts::kGroup, state::contacts::j),
                                "length differs from " + key_i);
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
    for (const char* name : {state::contacts::i, state::contacts::j}) give_up(cg.integers(name, cw));
    for (const char* name : {state::contacts::normal_x, state::contacts::normal_y}) give_up(cg.doubles(name, cw));
#if defined(__GLIBC__)
    // The columns just freed may sit inside malloc's heap (its mmap threshold grows with the
    // blocks it frees), which keeps them resident: give those pages back before the build.
    malloc_trim(0);
#endif
  }
  return h;
}

// take: the checkpoint is the caller's to give up (restore(Checkpoint&&)): its columns move
// into the system instead of being copied, so a large restore holds one copy of the state,
// not two (docs/PERFORMANCE.md, memory per grain).
Restored restore_from(const ckpt::Checkpoint& c, bool take, const Config& cfg, const std::string& file) {
  RestoredGrains g = restore_grains(c, take, file);
  const Walls walls = restore_walls(c);
  ProtocolState p = restore_protocol_state(c, file);
  const ckpt::Group& pg = c.group(state::protocol::kGroup);
  const std::string pw = hdf5_path(state::protocol::kGroup);
  // Masses and inertia are state, not recomputed: the checkpoint is the exact truth.
  const double r_min = *std::min_element(g.grains.radius.begin(), g.grains.radius.end());
  Model model = make_model(cfg, r_min);
  const double dt = pg.real(state::protocol::dt, pw);
  if (dt != model.dt)
    throw ckpt::CheckpointError(file, hdf5_path(state::protocol::kGroup, state::protocol::dt),
                                "time step differs from the one run.toml gives");
  Restored r;
  System& s = r.system;
  s.model = model;
  const std::size_t n = g.grains.size();
  s.grains = std::move(g.grains);
  s.walls = walls;
  s.wall = std::move(g.wall);
  s.mu = pg.real(state::protocol::mu_now, pw);
  s.step = pg.integer(state::protocol::step, pw);
  s.time = pg.real(state::protocol::time, pw);
  // The contact history before the neighbour build, with the checkpoint's contact columns
  // given up where the caller allows: the build is the restore's peak of memory, and these
  // columns would double its contact part.
  const ContactHistory h = restore_contact_history(c, take, n, file);
  const std::string cw = hdf5_path(state::contacts::kGroup);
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
  const ckpt::Group& gg = c.group(state::grains::kGroup);
  const ckpt::Group& wg = c.group(state::walls::kGroup);
  const std::string gw = hdf5_path(state::grains::kGroup);
  const std::string ww = hdf5_path(state::walls::kGroup);
  Packing p;
  p.grains.id = to_column(gg.integers(state::grains::id, gw));
  const std::size_t n = p.grains.id.size();
  p.grains.resize(n);
  for (auto [name, dst] : {std::pair{state::grains::x, &p.grains.x}, {state::grains::y, &p.grains.y},
                          {state::grains::radius, &p.grains.radius}}) {
    *dst = sized_doubles(gg, gw, name, n, hdf5_path(state::grains::kGroup, state::grains::id), file);
  }
  p.walls.width = wg.real(state::walls::width, ww);
  p.walls.y_bottom = wg.real(state::walls::y_bottom, ww);
  p.walls.y_top = wg.real(state::walls::y_top, ww);
  PackingOrigin& o = p.origin;
  o.file = file;
  o.rows = true;
  o.box = "the box of " + ww;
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
