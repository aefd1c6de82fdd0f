// The run configuration. One table, kParameters, names every key once with its type, unit,
// range and meaning; parsing, validation, run.toml, JSON and docs/CONFIG.md all iterate it, so
// a new parameter is one row here (plus its field in config.hpp) and nothing can drift apart.
#include "sim/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "checkpoints/json.hpp"
#include "sim/material.hpp"

namespace gs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

// ------------------------------------------------------------------------------------------
// The parameter table's vocabulary.

// Reads and writes one Config field. Both directions are generated from the same member
// pointers, so readers never need a const_cast and writers never see a copy.
template <class T>
struct Accessor {
  T& (*ref)(Config&);
  const T& (*get)(const Config&);
};

template <auto Section, auto Member>
constexpr auto accessor() {
  using T = std::remove_cvref_t<decltype((std::declval<Config&>().*Section).*Member)>;
  return Accessor<T>{[](Config& c) -> T& { return (c.*Section).*Member; },
                     [](const Config& c) -> const T& { return (c.*Section).*Member; }};
}

// The key string and the field are spelt by one macro argument pair, so a key is always
// exactly "section.field" of Config: a renamed field cannot leave a stale key behind.
#define GS_KEY(section, field) \
  #section "." #field, accessor<&Config::section, &decltype(Config::section)::field>()

// One end of a real interval.
struct Bound {
  double value;
  bool closed;
};
constexpr Bound at_least(double x) { return {x, true}; }
constexpr Bound above(double x) { return {x, false}; }
constexpr Bound at_most(double x) { return {x, true}; }
constexpr Bound below(double x) { return {x, false}; }
constexpr Bound kUnbounded = below(kInf);

// TOML integers are signed 64-bit, so an unsigned field (the seed) is read through int64 and
// its range stays within [0, 2^63-1]. Integer ranges are closed.
template <class T>
struct IntegerKind {
  Accessor<T> at;
  std::int64_t lo, hi;
};

struct RealKind {
  Accessor<double> at;
  Bound lo, hi;
};

// A string; when choices is not empty, it must be one of them.
struct StringKind {
  Accessor<std::string> at;
  std::span<const std::string_view> choices;
};

template <class E>
struct EnumName {
  std::string_view name;
  E value;
};

// A TOML boolean (true or false).
struct BoolKind {
  Accessor<bool> at;
};

// An enumeration written as one of its names.
template <class E>
struct EnumKind {
  Accessor<E> at;
  std::span<const EnumName<E>> names;
};

using Kind = std::variant<IntegerKind<std::int64_t>, IntegerKind<std::uint64_t>, RealKind,
                          StringKind, BoolKind, EnumKind<DampingMode>, EnumKind<IntegratorMethod>>;

struct Parameter {
  std::string_view key;
  std::string_view unit;
  std::string_view meaning;
  std::string_view note;  // a constraint involving other keys, checked after parsing
  Kind kind;
};

constexpr Parameter integer(std::string_view key, Accessor<std::int64_t> at, std::int64_t lo,
                            std::int64_t hi, std::string_view unit, std::string_view meaning,
                            std::string_view note = {}) {
  return {key, unit, meaning, note, IntegerKind<std::int64_t>{at, lo, hi}};
}
constexpr Parameter integer(std::string_view key, Accessor<std::uint64_t> at, std::int64_t lo,
                            std::int64_t hi, std::string_view unit, std::string_view meaning,
                            std::string_view note = {}) {
  return {key, unit, meaning, note, IntegerKind<std::uint64_t>{at, lo, hi}};
}
constexpr Parameter real(std::string_view key, Accessor<double> at, Bound lo, Bound hi,
                         std::string_view unit, std::string_view meaning,
                         std::string_view note = {}) {
  return {key, unit, meaning, note, RealKind{at, lo, hi}};
}
constexpr Parameter text(std::string_view key, Accessor<std::string> at,
                         std::span<const std::string_view> choices, std::string_view unit,
                         std::string_view meaning, std::string_view note = {}) {
  return {key, unit, meaning, note, StringKind{at, choices}};
}
constexpr Parameter boolean(std::string_view key, Accessor<bool> at, std::string_view meaning) {
  return {key, "-", meaning, {}, BoolKind{at}};
}
template <class E>
constexpr Parameter choice(std::string_view key, Accessor<E> at,
                           std::span<const EnumName<E>> names, std::string_view unit,
                           std::string_view meaning, std::string_view note = {}) {
  return {key, unit, meaning, note, EnumKind<E>{at, names}};
}

// ------------------------------------------------------------------------------------------
// The table.

// Contact laws the engine implements (sim/contact_law.hpp, sim/hertz_mindlin.hpp).
constexpr std::string_view kContactLaws[] = {"linear", "linear_scaled", "hertz_mindlin"};

// How the strain rate of the cycles is set (sim/protocol.cpp, steer_interval).
constexpr std::string_view kRateControls[] = {"inertial", "constant"};

// How the limit cycle is recognised (sim/stationarity.hpp; sim/protocol.cpp, branch).
constexpr std::string_view kStationarityTests[] = {"statistical", "loop_distance"};

constexpr EnumName<DampingMode> kDampingModes[] = {
    {"restitution", DampingMode::Restitution},
    {"coefficient", DampingMode::Coefficient},
};

// A clamped linear spring-dashpot contact that stays underdamped cannot bring the normal
// restitution below exp(-2) ~ 0.135 (Schwager & Poeschel, PRE 78, 051304 (2008)); the engine
// maps restitution to an underdamped damping ratio, so lower values are refused here.
constexpr double kMinRestitution = 0.14;

constexpr EnumName<IntegratorMethod> kIntegratorMethods[] = {
    {"verlet", IntegratorMethod::Verlet},
    {"arkode", IntegratorMethod::Arkode},
    {"cvode", IntegratorMethod::Cvode},
};

struct Section {
  std::string_view name;
  std::string_view about;
};

constexpr Section kSections[] = {
    {"packing",
     "The grains and the box (Sec. II): N disks with radii uniform in Rav [1 - delta, 1 + delta], "
     "in a box periodic in x and closed by two walls in y."},
    {"contact", "The contact law between two grains (Table I)."},
    {"damping",
     "Dissipation. Table I's coefficient is negligible against critical damping, so the default "
     "prescribes a normal restitution instead; mode \"coefficient\" keeps the paper's value."},
    {"time", "The fixed time step of the velocity Verlet integrator."},
    {"integrator",
     "What advances the system by one time step: velocity Verlet (the production default), or a "
     "SUNDIALS adaptive, error-controlled stepper advancing the same system as its reference "
     "(docs/INTEGRATORS.md). With a SUNDIALS stepper the time step above is the output "
     "interval, at which the protocol moves the walls, samples and checks; the stepper "
     "chooses its own internal steps."},
    {"neighbors", "Neighbour search: a cell list feeding a Verlet list with a skin."},
    {"compaction",
     "Phase 1 (Sec. II): frictionless grains, both walls move towards the centre until the "
     "porosity falls below the target, then the packing relaxes."},
    {"loading",
     "Phase 2 (Sec. II): uniaxial loading to eps_yy^max and unloading to eps_yy = 0, repeated "
     "until the hysteresis loop is stationary (the limit cycle)."},
    {"safety", "Checks that stop a failing run early, keeping the last good checkpoint."},
    {"output",
     "What a run writes beside its checkpoints, for viewing only: a resumed run never reads it "
     "(docs/CHECKPOINT.md, \"Frames inside a cycle\")."},
};

constexpr Parameter kParameters[] = {
    integer(GS_KEY(packing, grains), 1, 10'000'000, "1", "number of grains N (Sec. II: 1000)",
            "area fraction <= 0.5 for random placement"),
    real(GS_KEY(packing, polydispersity), at_least(0), below(1), "1",
         "polydispersity delta: radii uniform in Rav [1 - delta, 1 + delta] (Sec. II: 0 to 0.7)"),
    real(GS_KEY(packing, mean_radius), above(0), kUnbounded, "m",
         "mean grain radius Rav (Sec. II: 0.02 m)"),
    real(GS_KEY(packing, width), above(0), kUnbounded, "Rav",
         "box width W, periodic in x (Sec. II: 50 Rav)",
         ">= 2 (2 (1 + delta) + neighbors.skin)"),
    real(GS_KEY(packing, height), above(0), kUnbounded, "Rav",
         "initial gap H between the walls (Sec. II: 150 Rav)"),
    real(GS_KEY(packing, density), above(0), kUnbounded, "kg/m^3",
         "grain density rho_g, disks of unit thickness (Table I: 2.65 g/cm^3)"),
    integer(GS_KEY(packing, seed), 0, kInt64Max, "-", "seed of the random placement"),
    text(GS_KEY(packing, file), {}, "-",
         "initial packing: \"\" = random placement, else a CSV file (x,y,r), a checkpoint (*.h5) "
         "or a LAMMPS data file (*.data, *.lmp; atom_style sphere, its box as the box); checked before "
         "anything is written (\"Packings from files\" below)"),
    real(GS_KEY(packing, max_initial_overlap), at_least(0), at_most(2), "1",
         "packing.file: the largest overlap accepted between two grains, as a fraction of the smaller radius "
         "of the pair, and between a grain and a wall, of its radius; grains at one centre are refused "
         "whatever it is (0.25: this project's checkpoints reach 0.09)",
         "<= safety.max_overlap"),

    text(GS_KEY(contact, law), kContactLaws, "-",
         "contact law: \"linear\" spring-dashpot (Table I); \"linear_scaled\", the same with k_n "
         "and k_s times 2 R* / Rav (R* = r_i r_j / (r_i + r_j), a wall: R* = r), so Table I's for two "
         "grains of radius Rav; or \"hertz_mindlin\" (the sphere law per unit thickness); "
         "docs/CONTACT_LAWS.md",
         "linear_scaled and hertz_mindlin need integrator.method = \"verlet\""),
    real(GS_KEY(contact, normal_stiffness), above(0), kUnbounded, "Pa",
         "normal stiffness k_n, N/m per m of thickness (Table I: 191.30 GPa)"),
    real(GS_KEY(contact, tangential_stiffness), above(0), kUnbounded, "Pa",
         "tangential stiffness k_s, N/m per m of thickness (Table I: 183.32 GPa)"),
    real(GS_KEY(contact, friction), at_least(0), kUnbounded, "1",
         "micro friction mu during cycling, Coulomb limit mu F_n (Table I: 0.1, 0.3, 0.5)"),
    real(GS_KEY(contact, poisson_ratio), at_least(-1), below(0.5), "1",
         "Poisson ratio nu (Table I: 0.08); unused by the linear law"),
    real(GS_KEY(contact, young_modulus), above(0), kUnbounded, "Pa",
         "Young modulus E of grains and walls (hertz_mindlin; quartz: G = 44 GPa gives Table "
         "I's k_n = 4 G / (1 - nu), and E = 2 G (1 + nu))"),
    real(GS_KEY(contact, match_overlap), at_least(0), at_most(2), "Rav",
         "hertz_mindlin: 0 = E from contact.young_modulus; > 0 = E such that the Hertz normal "
         "stiffness of two grains of radius Rav at this overlap equals contact.normal_stiffness"),

    choice(GS_KEY(damping, mode), std::span<const EnumName<DampingMode>>(kDampingModes), "-",
           "\"restitution\": every pair has damping.restitution; \"coefficient\": fixed "
           "gamma_n, gamma_s"),
    real(GS_KEY(damping, restitution), at_least(kMinRestitution), at_most(1), "1",
         "normal coefficient of restitution of every pair (mode restitution)",
         "an underdamped linear contact cannot go below exp(-2)"),
    real(GS_KEY(damping, normal_coefficient), at_least(0), kUnbounded, "kg/(m s)",
         "normal damping gamma_n (mode coefficient; Table I: 2e-6 g/(cm s))"),
    real(GS_KEY(damping, tangential_coefficient), at_least(0), kUnbounded, "kg/(m s)",
         "tangential damping gamma_s (mode coefficient; Table I: 2e-6 g/(cm s))"),
    real(GS_KEY(damping, tangential_fraction), at_least(0), kUnbounded, "1",
         "gamma_s / gamma_n (mode restitution)"),
    real(GS_KEY(damping, background), at_least(0), kUnbounded, "1/s",
         "drag rate on velocities relative to the affine field; 0 = none"),

    real(GS_KEY(time, step_fraction), above(0), at_most(0.1), "1",
         "time step dt / t_c, t_c = contact duration of the two smallest grains (0.1: the production "
         "step, docs/MODEL.md \"Time step\"; 0.02: the paper's resolution, 50 steps per contact)"),
    real(GS_KEY(time, step), at_least(0), kUnbounded, "s",
         "explicit time step dt; 0 = time.step_fraction x t_c", "<= 0.1 t_c when > 0"),

    choice(GS_KEY(integrator, method),
           std::span<const EnumName<IntegratorMethod>>(kIntegratorMethods), "-",
           "\"verlet\": velocity Verlet at time.step; \"arkode\": ARKODE ERKStep (explicit "
           "Runge-Kutta, Dormand-Prince 5(4)); \"cvode\": CVODE Adams-Moulton",
           "arkode and cvode need a build with SUNDIALS"),
    real(GS_KEY(integrator, relative_tolerance), above(0), below(1), "1",
         "SUNDIALS steppers: relative tolerance of the local error test"),
    real(GS_KEY(integrator, absolute_tolerance), above(0), kUnbounded, "1",
         "SUNDIALS steppers: absolute tolerance, in units of Rav (displacements, springs), "
         "Rav/t_c (velocities) and 1/t_c (spins)"),
    real(GS_KEY(integrator, max_step_fraction), above(0), at_most(1), "1",
         "SUNDIALS steppers: largest internal step / t_c, so that no collision fits between "
         "two force evaluations"),

    real(GS_KEY(neighbors, skin), above(0), at_most(2), "Rav",
         "Verlet skin: pairs closer than r_i + r_j + skin are listed"),

    real(GS_KEY(compaction, wall_speed), above(0), kUnbounded, "m/s",
         "speed of each wall towards the centre"),
    real(GS_KEY(compaction, approach_speed), above(0), kUnbounded, "m/s",
         "speed of each wall while the porosity is above compaction.approach_porosity (the "
         "dilute approach; the final compaction runs at compaction.wall_speed)"),
    real(GS_KEY(compaction, approach_porosity), above(0), below(1), "1",
         "porosity at which the walls slow from approach_speed to wall_speed; at or below "
         "target_porosity the approach covers the whole compaction"),
    real(GS_KEY(compaction, target_porosity), above(0), below(1), "1",
         "walls stop when the porosity falls below this (Sec. II: 0.15)"),
    real(GS_KEY(compaction, friction), at_least(0), kUnbounded, "1",
         "micro friction mu during compaction (Sec. II: 0)"),
    real(GS_KEY(compaction, relax_energy_fraction), above(0), below(1), "1",
         "relaxation ends when the kinetic energy falls below this x its value at the wall stop"),
    real(GS_KEY(compaction, relax_max_time), above(0), kUnbounded, "s",
         "relaxation ends at the latest after this time"),

    real(GS_KEY(loading, max_strain), above(0), at_most(0.5), "1",
         "vertical strain eps_yy^max at the peak of each cycle (Sec. II: 0.1)"),
    real(GS_KEY(loading, inertial_number), above(0), at_most(1), "1",
         "target inertial number I = strain rate x 2 Rav sqrt(rho_g / P); sets the strain rate "
         "(loading.rate_control)"),
    real(GS_KEY(loading, reference_pressure), above(0), kUnbounded, "Pa",
         "pressure P_ref: the pressure of the constant rate, and the floor of P in the inertial "
         "rate control"),
    text(GS_KEY(loading, rate_control), kRateControls, "-",
         "\"inertial\": between two samples the strain rate holds the target inertial number at "
         "the last sample's pressure P = (sigma_xx + sigma_yy) / 2, never below P_ref (fast at high "
         "pressure, gentle near unloading); \"constant\": the rate of P_ref throughout"),
    integer(GS_KEY(loading, samples_per_branch), 2, 1'000'000, "1",
            "stress-strain samples per loading or unloading branch"),
    integer(GS_KEY(loading, max_cycles), 1, 1'000'000, "1",
            "cycles at most, stationary loop or not"),
    integer(GS_KEY(loading, min_cycles), 1, 1'000'000, "1",
            "cycles at least before a limit cycle may be declared", "<= loading.max_cycles"),
    text(GS_KEY(loading, stationarity), kStationarityTests, "-",
         "how the limit cycle is recognised: \"statistical\": over the last "
         "loading.stationarity_window cycles (cycle 1 excluded), neither a linear drift nor a step of the "
         "loop area, the peak sigma_yy or the residual porosity is significant against the cycles' scatter "
         "(1 % level) unless it is below loading.stationarity_tolerance relative (docs/MODEL.md); "
         "\"loop_distance\": successive loops differ by less than loading.loop_tolerance"),
    integer(GS_KEY(loading, stationarity_window), 4, 12, "1",
            "cycles in the window of the statistical limit-cycle test"),
    real(GS_KEY(loading, stationarity_tolerance), above(0), at_most(1), "1",
         "statistical test: a drift or step across the window below this fraction of the series' mean is "
         "negligible whatever the scatter"),
    real(GS_KEY(loading, loop_tolerance), above(0), kUnbounded, "1",
         "loop_distance test: limit cycle when successive loops differ by less than this: RMS of the "
         "sigma_yy difference on the strain grid / peak sigma_yy"),

    real(GS_KEY(safety, max_overlap), above(0), at_most(2), "1",
         "the run fails if an overlap exceeds this x the smaller radius of the pair (2: one disk inside the other)"),
    integer(GS_KEY(safety, check_interval), 1, 1'000'000'000, "steps",
            "steps between the NaN, overlap and escape checks"),

    integer(GS_KEY(output, frames_per_branch), 0, 1'000'000, "1",
            "states written per loading and per unloading branch into RUN/frames/cycle-NNNN.h5 (with "
            "XDMF and VTK files for ParaView): frame k = 1..N of a branch at the sample that ends "
            "interval ceil(k S / N) of its S = loading.samples_per_branch, the branch's end included; "
            "0 = no frames",
            "<= loading.samples_per_branch"),
    boolean(GS_KEY(output, checkpoint_vtk),
            "write each checkpoint's VTK sidecar (checkpoints/cycle-NNNN.pvd and cycle-NNNN-*.vtu, "
            "for ParaView without its XDMF readers; about 0.8 MB per cycle at 1000 grains beside a "
            "0.55 MB checkpoint); false: the checkpoint and its XDMF only (`granular-sim export "
            "--vtk` writes the sidecar of any checkpoint later)"),
};

#undef GS_KEY

constexpr std::string_view section_of(std::string_view key) {
  return key.substr(0, key.find('.'));
}
constexpr std::string_view field_of(std::string_view key) {
  const auto dot = key.find('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

// Sections appear in kSections order, each once and contiguous, so run.toml and the docs
// group keys the same way whatever the order of rows.
constexpr bool sections_follow_kSections() {
  std::size_t s = 0;
  for (const Parameter& p : kParameters) {
    while (s < std::size(kSections) && kSections[s].name != section_of(p.key)) ++s;
    if (s == std::size(kSections)) return false;
  }
  return true;
}
static_assert(sections_follow_kSections(), "kParameters: sections out of kSections order");

constexpr bool keys_are_unique() {
  for (std::size_t i = 0; i < std::size(kParameters); ++i)
    for (std::size_t j = i + 1; j < std::size(kParameters); ++j)
      if (kParameters[i].key == kParameters[j].key) return false;
  return true;
}
static_assert(keys_are_unique(), "kParameters: duplicate key");

const Parameter* find_parameter(std::string_view key) {
  for (const Parameter& p : kParameters)
    if (p.key == key) return &p;
  return nullptr;
}

bool is_section(std::string_view name) {
  return std::any_of(std::begin(kSections), std::end(kSections),
                     [&](const Section& s) { return s.name == name; });
}

// ------------------------------------------------------------------------------------------
// Text of values.

// Shortest text that reads back as the same double; whole numbers get ".0" so that TOML
// reads a float ("5" would be an integer). Exponent forms like 1e-07 are valid TOML floats.
std::string real_text(double x) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  std::string s(buf, end);
  if (s.find_first_not_of("+-0123456789") == std::string::npos) s += ".0";
  return s;
}

// Shortest text of a number for messages and ranges (no ".0": "50", "0.5", "inf").
std::string number_text(double x) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

// A derived quantity in a message: two significant digits are what a reader compares.
std::string approx_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", x);
  return buf;
}

std::string integer_bound_text(std::int64_t x) {
  return x == kInt64Max ? "2^63-1" : std::to_string(x);
}

std::string choices_text(std::span<const std::string_view> names) {
  std::string out = names.size() == 1 ? "" : "one of ";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + toml_string(names[i]);
  return out;
}

template <class E>
std::vector<std::string_view> names_of(std::span<const EnumName<E>> names) {
  std::vector<std::string_view> out;
  for (const auto& n : names) out.push_back(n.name);
  return out;
}

// ---- per kind: type name, range text, value text

template <class T>
std::string_view type_name(const IntegerKind<T>&) { return "integer"; }
std::string_view type_name(const RealKind&) { return "real"; }
std::string_view type_name(const StringKind&) { return "string"; }
std::string_view type_name(const BoolKind&) { return "boolean"; }
template <class E>
std::string_view type_name(const EnumKind<E>&) { return "string"; }

template <class T>
std::string range_text(const IntegerKind<T>& k) {
  return "[" + integer_bound_text(k.lo) + ", " + integer_bound_text(k.hi) + "]";
}
std::string range_text(const RealKind& k) {
  return (k.lo.closed ? "[" : "(") + number_text(k.lo.value) + ", " + number_text(k.hi.value) +
         (k.hi.closed ? "]" : ")");
}
std::string range_text(const StringKind& k) {
  return k.choices.empty() ? "any" : choices_text(k.choices);
}
std::string range_text(const BoolKind&) { return "true or false"; }
template <class E>
std::string range_text(const EnumKind<E>& k) { return choices_text(names_of(k.names)); }

template <class T>
std::string value_text(const IntegerKind<T>& k, const Config& c) {
  return std::to_string(k.at.get(c));
}
std::string value_text(const RealKind& k, const Config& c) { return real_text(k.at.get(c)); }
std::string value_text(const StringKind& k, const Config& c) { return toml_string(k.at.get(c)); }
std::string value_text(const BoolKind& k, const Config& c) { return k.at.get(c) ? "true" : "false"; }

template <class E>
std::string_view name_of(const EnumKind<E>& k, E value) {
  for (const auto& n : k.names)
    if (n.value == value) return n.name;
  throw std::logic_error("config: enumeration value without a name");
}
template <class E>
std::string value_text(const EnumKind<E>& k, const Config& c) {
  return toml_string(name_of(k, k.at.get(c)));
}

std::string type_name(const Parameter& p) {
  return std::string(std::visit([](const auto& k) { return type_name(k); }, p.kind));
}
std::string range_text(const Parameter& p) {
  return std::visit([](const auto& k) { return range_text(k); }, p.kind);
}
std::string value_text(const Parameter& p, const Config& c) {
  return std::visit([&](const auto& k) { return value_text(k, c); }, p.kind);
}
std::string full_range_text(const Parameter& p) {
  return p.note.empty() ? range_text(p) : range_text(p) + "; " + std::string(p.note);
}

// ------------------------------------------------------------------------------------------
// Did you mean: Levenshtein distance.

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

// A suggestion must be close relative to the word, or "x" would suggest "law". For keys the
// word is the last component: a shared section name must not make "packing.date" look like
// "packing.file".
std::size_t max_distance(std::string_view word) {
  return std::min<std::size_t>(3, std::max<std::size_t>(1, word.size() / 2));
}

std::optional<std::string_view> closest_word(std::string_view word,
                                             std::span<const std::string_view> candidates) {
  std::optional<std::string_view> best;
  std::size_t best_distance = 0;
  for (const std::string_view c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d <= max_distance(word) && (!best || d < best_distance)) best = c, best_distance = d;
  }
  return best;
}

// The closest full key, comparing both the whole key ("packing.grain") and its last component
// ("grains" at top level, "pack.grains"); ties go to the closer whole key, then table order.
std::optional<std::string_view> closest_key(std::string_view key) {
  const std::string_view field = field_of(key);
  std::optional<std::string_view> best;
  std::tuple<std::size_t, std::size_t> best_score{};
  for (const Parameter& p : kParameters) {
    const std::size_t whole = edit_distance(key, p.key);
    const std::size_t d = std::min(whole, edit_distance(field, field_of(p.key)));
    const std::tuple<std::size_t, std::size_t> score{d, whole};
    if (d <= max_distance(field) && (!best || score < best_score)) best = p.key, best_score = score;
  }
  return best;
}

std::string did_you_mean(std::optional<std::string_view> suggestion, std::string_view quote) {
  if (!suggestion) return "";
  return " (did you mean " + std::string(quote) + std::string(*suggestion) + std::string(quote) +
         "?)";
}

// ------------------------------------------------------------------------------------------
// Reading values.

// Errors about one key: every message starts "FILE: key 'section.field'".
struct Where {
  std::string_view file;
  const Parameter& p;

  ConfigError error(const std::string& what) const {
    return ConfigError(std::string(file) + ": key '" + std::string(p.key) + "' " + what);
  }
  ConfigError wrong_type(std::string_view expected, const toml::node& got) const;
  ConfigError out_of_range(const std::string& value, const std::string& range) const {
    return error("= " + value + " is out of range: expected " + range + " (" +
                 std::string(p.meaning) + ")");
  }
};

// "string \"abc\"", "float 10.0", "table": what the file holds, in TOML's words.
std::string describe(const toml::node& n) {
  std::ostringstream out;
  switch (n.type()) {
    case toml::node_type::string: return "string " + toml_string(n.as_string()->get());
    case toml::node_type::integer: return "integer " + std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point:
      return "float " + real_text(n.as_floating_point()->get());
    case toml::node_type::boolean: return n.as_boolean()->get() ? "boolean true" : "boolean false";
    case toml::node_type::date: out << "date " << n.as_date()->get(); return out.str();
    case toml::node_type::time: out << "time " << n.as_time()->get(); return out.str();
    case toml::node_type::date_time:
      out << "date-time " << n.as_date_time()->get();
      return out.str();
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    case toml::node_type::none: break;
  }
  return "nothing";
}

ConfigError Where::wrong_type(std::string_view expected, const toml::node& got) const {
  return error("must be " + std::string(expected) + ", got " + describe(got));
}

template <class T>
void read(const IntegerKind<T>& k, const toml::node& node, Config& c, const Where& where) {
  const auto* v = node.as_integer();
  if (!v) throw where.wrong_type("an integer", node);
  const std::int64_t x = v->get();
  if (x < k.lo || x > k.hi) throw where.out_of_range(std::to_string(x), range_text(k));
  k.at.ref(c) = static_cast<T>(x);
}

void read(const RealKind& k, const toml::node& node, Config& c, const Where& where) {
  double x = 0.0;
  if (const auto* f = node.as_floating_point()) {
    x = f->get();
  } else if (const auto* i = node.as_integer()) {
    x = static_cast<double>(i->get());  // "radius = 1" means 1.0: nobody should need to write 1.0
  } else {
    throw where.wrong_type("a real number", node);
  }
  if (!std::isfinite(x)) throw where.error("= " + real_text(x) + " must be a finite number");
  const bool above_lo = k.lo.closed ? x >= k.lo.value : x > k.lo.value;
  const bool below_hi = k.hi.closed ? x <= k.hi.value : x < k.hi.value;
  if (!above_lo || !below_hi) throw where.out_of_range(number_text(x), range_text(k));
  k.at.ref(c) = x;
}

void read(const StringKind& k, const toml::node& node, Config& c, const Where& where) {
  const auto* v = node.as_string();
  if (!v) throw where.wrong_type("a string", node);
  const std::string& s = v->get();
  if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end())
    throw where.error("= " + toml_string(s) + " is not " + choices_text(k.choices) +
                      did_you_mean(closest_word(s, k.choices), "\""));
  k.at.ref(c) = s;
}

void read(const BoolKind& k, const toml::node& node, Config& c, const Where& where) {
  const auto* v = node.as_boolean();
  if (!v) throw where.wrong_type("a boolean (true or false, unquoted)", node);
  k.at.ref(c) = v->get();
}

template <class E>
void read(const EnumKind<E>& k, const toml::node& node, Config& c, const Where& where) {
  const std::vector<std::string_view> names = names_of(k.names);
  const auto* v = node.as_string();
  if (!v) throw where.wrong_type("a string, " + choices_text(names), node);
  for (const auto& n : k.names) {
    if (n.name == v->get()) {
      k.at.ref(c) = n.value;
      return;
    }
  }
  throw where.error("= " + toml_string(v->get()) + " is not " + choices_text(names) +
                    did_you_mean(closest_word(v->get(), names), "\""));
}

// ------------------------------------------------------------------------------------------
// Walking the document.

// One thing the file sets: a "section.field" value, or a top-level entry that is not a
// section table (a misplaced key or an empty unknown section).
struct Entry {
  std::string key;
  const toml::node* node;
  bool top_level;
};

// Every entry of the document in the order of the file, so the first error reported is the
// first one a reader meets (toml::table itself iterates in key order).
std::vector<Entry> entries_in_file_order(const toml::table& doc) {
  std::vector<Entry> entries;
  for (const auto& [name, node] : doc) {
    const std::string section(name.str());
    const auto* table = node.as_table();
    if (table && !table->empty()) {
      // A section's keys, known or not: each unknown key gets a suggestion of its own.
      for (const auto& [field, value] : *table)
        entries.push_back({section + "." + std::string(field.str()), &value, false});
    } else if (!(table && is_section(section))) {
      // A value outside any section, or an empty unknown section (an empty known one sets
      // nothing).
      entries.push_back({section, &node, true});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    const auto& pa = a.node->source().begin;
    const auto& pb = b.node->source().begin;
    return std::tie(pa.line, pa.column) < std::tie(pb.line, pb.column);
  });
  return entries;
}

[[noreturn]] void unknown(const Entry& e, std::string_view file) {
  const std::string prefix = std::string(file) + ": ";
  if (e.top_level && is_section(e.key))
    throw ConfigError(prefix + "section '" + e.key + "' must be a table ([" + e.key +
                      "]), got " + describe(*e.node));
  const auto* table = e.node->as_table();
  if (e.top_level && table && table->empty()) {
    std::vector<std::string_view> names;
    for (const Section& s : kSections) names.push_back(s.name);
    throw ConfigError(prefix + "unknown section '" + e.key + "'" +
                      did_you_mean(closest_word(e.key, names), "'"));
  }
  throw ConfigError(prefix + "unknown key '" + e.key + "'" + did_you_mean(closest_key(e.key), "'"));
}

void assign(const Entry& e, Config& c, std::string_view file) {
  const Parameter* p = find_parameter(e.key);
  if (!p) unknown(e, file);
  const Where where{file, *p};
  std::visit([&](const auto& k) { read(k, *e.node, c, where); }, p->kind);
}

toml::table parse_toml(const std::string& text, const std::string& file_name) {
  try {
    return toml::parse(text, file_name);
  } catch (const toml::parse_error& err) {
    const auto& at = err.source().begin;
    throw ConfigError(file_name + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                      ": TOML syntax error: " + std::string(err.description()));
  }
}

// ------------------------------------------------------------------------------------------
// Checks across keys: each names every key it involves and the numbers it compared.

// Random sequential placement of disks jams near an area fraction of 0.55; 0.5 leaves room.
constexpr double kMaxPlacementFraction = 0.5;

// Radii uniform in Rav [1 - delta, 1 + delta] give <r^2> = Rav^2 (1 + delta^2 / 3); width and
// height are in units of Rav, so the expected area fraction is free of Rav.
double expected_area_fraction(const Config::Packing& p) {
  const double delta = p.polydispersity;
  return static_cast<double>(p.grains) * std::numbers::pi * (1.0 + delta * delta / 3.0) /
         (p.width * p.height);
}

void check_grains_fit(const Config& c, const std::string& file) {
  if (!c.packing.file.empty()) return;  // a given packing was placed by someone else
  const double phi0 = expected_area_fraction(c.packing);
  if (phi0 <= kMaxPlacementFraction) return;
  throw ConfigError(file + ": packing.grains = " + std::to_string(c.packing.grains) +
                    " do not fit: expected area fraction " + approx_text(phi0) + " in a " +
                    number_text(c.packing.width) + " x " + number_text(c.packing.height) +
                    " Rav box (packing.polydispersity = " +
                    number_text(c.packing.polydispersity) + ") exceeds " +
                    number_text(kMaxPlacementFraction) +
                    " for random placement; enlarge packing.width/packing.height or lower "
                    "packing.grains");
}

// The minimum image convention finds every listed pair only if no pair cutoff (two largest
// radii plus the skin) exceeds half the period.
void check_periodic_width(const Config& c, const std::string& file) {
  const double cutoff = 2.0 * (1.0 + c.packing.polydispersity) + c.neighbors.skin;
  if (c.packing.width >= 2.0 * cutoff) return;
  throw ConfigError(file + ": packing.width = " + number_text(c.packing.width) +
                    " Rav is too narrow for the periodic minimum image: it must be >= 2 (2 (1 + "
                    "packing.polydispersity) + neighbors.skin) = " + number_text(2.0 * cutoff) +
                    " Rav (packing.polydispersity = " + number_text(c.packing.polydispersity) +
                    ", neighbors.skin = " + number_text(c.neighbors.skin) + ")");
}

void check_time_step(const Config& c, const std::string& file) {
  if (c.time.step == 0.0) return;  // derived from time.step_fraction, whose range is the limit
  const double tc = contact_time_min(c);
  const double limit = kMaxStepOverContactTime * tc;
  if (c.time.step <= limit) return;
  throw ConfigError(file + ": time.step = " + number_text(c.time.step) +
                    " s exceeds the stability limit 0.1 t_c = " + approx_text(limit) +
                    " s (t_c = " + approx_text(tc) +
                    " s = contact duration of the two smallest grains, from packing.mean_radius, "
                    "packing.polydispersity, packing.density and contact.normal_stiffness (for "
                    "linear_scaled times 2 r_min / Rav), or for hertz_mindlin contact.young_modulus, contact.match_overlap, "
                    "contact.poisson_ratio and safety.max_overlap); "
                    "lower time.step or set it to 0 to use time.step_fraction");
}

void check_integrator(const Config& c, const std::string& file) {
  if (c.integrator.method == IntegratorMethod::Verlet || sundials_available()) return;
  throw ConfigError(file + ": integrator.method = \"" + integrator_name(c.integrator.method) +
                    "\" needs the SUNDIALS integrators, which this build does not have "
                    "(configured with GS_WITH_SUNDIALS=OFF or SUNDIALS not found); install "
                    "libsundials-dev and rebuild, or use integrator.method = \"verlet\"");
}

// The ODE integrators' rate form (contact_law.hpp) exists for the linear law only.
void check_contact_law(const Config& c, const std::string& file) {
  if (c.contact.law == "linear" || c.integrator.method == IntegratorMethod::Verlet) return;
  throw ConfigError(file + ": contact.law = " + toml_string(c.contact.law) + " needs integrator.method = "
                    "\"verlet\", not \"" + integrator_name(c.integrator.method) +
                    "\" (the SUNDIALS integrators have the linear law's rate form only)");
}

// An initial overlap beyond safety.max_overlap would fail the run at its first check.
void check_initial_overlap(const Config& c, const std::string& file) {
  if (c.packing.max_initial_overlap <= c.safety.max_overlap) return;
  throw ConfigError(file + ": packing.max_initial_overlap = " + number_text(c.packing.max_initial_overlap) +
                    " exceeds safety.max_overlap = " + number_text(c.safety.max_overlap) +
                    ", where a run fails: such a packing could not start");
}

// Frames sit on samples, at most one per sample interval.
void check_frames(const Config& c, const std::string& file) {
  if (c.output.frames_per_branch <= c.loading.samples_per_branch) return;
  throw ConfigError(file + ": output.frames_per_branch = " + std::to_string(c.output.frames_per_branch) +
                    " exceeds loading.samples_per_branch = " + std::to_string(c.loading.samples_per_branch) +
                    ": frames are taken at samples, one per sample interval at most");
}

void check_cycles(const Config& c, const std::string& file) {
  if (c.loading.min_cycles <= c.loading.max_cycles) return;
  throw ConfigError(file + ": loading.min_cycles = " + std::to_string(c.loading.min_cycles) +
                    " exceeds loading.max_cycles = " + std::to_string(c.loading.max_cycles));
}

// Every check across keys with its entry in docs/CONFIG.md: the page lists exactly the checks
// that run, in the order they run.
struct CrossCheck {
  void (*check)(const Config&, const std::string&);
  std::string_view doc;  // one Markdown list item, without the leading "- "
};

constexpr CrossCheck kCrossChecks[] = {
    {check_grains_fit,
     "**Grains fit the box** (random placement, `packing.file` empty): the expected area fraction "
     "`N pi (1 + delta^2 / 3) / (W H)` must be at most 0.5, since random sequential placement jams near "
     "0.55 (`<r^2> = Rav^2 (1 + delta^2 / 3)` for radii uniform in `Rav [1 - delta, 1 + delta]`; `W`, "
     "`H` in units of `Rav`)."},
    {check_periodic_width,
     "**Periodic width**: `packing.width >= 2 (2 (1 + delta) + neighbors.skin)`, so that the minimum "
     "image convention holds for every pair within the neighbour cutoff."},
    {check_time_step,
     "**Stable time step**: an explicit `time.step` must be at most `0.1 t_c`, where "
     "`t_c = pi sqrt(m_eff / k_n)` is the undamped contact duration of the two smallest grains, "
     "`m_eff = m_min / 2`, `m_min = rho_g pi (Rav (1 - delta))^2`. With the defaults of Table I, "
     "`t_c = 4.63e-6 s`."},
    {check_integrator,
     "**Integrator available**: `integrator.method = \"arkode\"` or `\"cvode\"` needs a build with "
     "SUNDIALS (CMake option `GS_WITH_SUNDIALS`, on when SUNDIALS is found)."},
    {check_contact_law,
     "**Contact law and integrator**: `contact.law = \"linear_scaled\"` or `\"hertz_mindlin\"` needs "
     "`integrator.method = \"verlet\"`; the SUNDIALS integrators have the rate form of the linear law "
     "only."},
    {check_cycles, "**Cycles**: `loading.min_cycles <= loading.max_cycles`."},
    {check_initial_overlap,
     "**Initial overlap**: `packing.max_initial_overlap <= safety.max_overlap`, since a packing "
     "overlapping more would fail the run at its first check."},
    {check_frames,
     "**Frames**: `output.frames_per_branch <= loading.samples_per_branch`, since frames are taken "
     "at samples."},
};

void check_across_keys(const Config& c, const std::string& file) {
  for (const CrossCheck& k : kCrossChecks) k.check(c, file);
}

std::string cross_checks_markdown() {
  std::string out = "## Checks across keys\n\nAfter every key is read:\n\n";
  for (const CrossCheck& k : kCrossChecks) out += "- " + std::string(k.doc) + "\n";
  return out + "\n";
}

// ------------------------------------------------------------------------------------------
// Writing.

void write_json(json::LineWriter& w, const IntegerKind<std::int64_t>& k, const Config& c) { w.Int64(k.at.get(c)); }
void write_json(json::LineWriter& w, const IntegerKind<std::uint64_t>& k, const Config& c) { w.Uint64(k.at.get(c)); }
void write_json(json::LineWriter& w, const RealKind& k, const Config& c) { w.Double(k.at.get(c)); }
void write_json(json::LineWriter& w, const StringKind& k, const Config& c) { json::string(w, k.at.get(c)); }
void write_json(json::LineWriter& w, const BoolKind& k, const Config& c) { w.Bool(k.at.get(c)); }
template <class E>
void write_json(json::LineWriter& w, const EnumKind<E>& k, const Config& c) {
  json::string(w, name_of(k, k.at.get(c)));
}

std::span<const Parameter> parameters_of(std::string_view section) {
  const auto first = std::find_if(std::begin(kParameters), std::end(kParameters),
                                  [&](const Parameter& p) { return section_of(p.key) == section; });
  const auto last = std::find_if(first, std::end(kParameters),
                                 [&](const Parameter& p) { return section_of(p.key) != section; });
  return {first, last};
}

// Markdown table cells must not contain an unescaped '|'.
std::string cell(std::string_view s) {
  std::string out;
  for (const char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string code(std::string_view s) { return "`" + std::string(s) + "`"; }

constexpr std::string_view kMarkdownIntro =
    "# Configuration reference\n"
    "\n"
    "A run is described by one TOML file whose sections are listed below. Every key is "
    "optional: a missing key takes the default shown here. Units are SI (m, kg, s, Pa), except "
    "lengths marked `Rav`, which are in units of the mean grain radius `packing.mean_radius`; "
    "`1` marks a dimensionless number and `-` a name. The grains are disks of unit thickness, "
    "so masses, stiffnesses and damping coefficients are per metre of thickness.\n"
    "\n"
    "`granular-sim run` writes the resolved configuration, every default filled in, to "
    "`RUN/run.toml` and into every checkpoint: a stored run records the values it used even if "
    "a default changes later. `granular-sim check CONFIG.toml` validates a file and prints that "
    "resolved form.\n"
    "\n"
    "A file is rejected, naming the file and the key, for a TOML syntax error (with line and "
    "column), an unknown section or key (with the closest known key), a value of the wrong type "
    "or out of its range, a non-finite number, or a failed check across keys (below). A TOML "
    "integer is accepted where a real is expected (`1` reads as `1.0`), not the reverse.\n"
    "\n"
    "This page is generated from the parameter table in `sim/config.cpp` by "
    "`granular-sim check --defaults --markdown > docs/CONFIG.md`; a test fails when they "
    "differ.\n";

constexpr std::string_view kMarkdownPackingFiles =
    "## Packings from files\n"
    "\n"
    "`packing.file` names a CSV of `x, y, r` [m] in the configured box (`W = packing.width Rav` "
    "periodic in x, walls at `y = 0` and `packing.height Rav`), a checkpoint (`*.h5`: the grains and "
    "walls of its `/state`) or a LAMMPS data file (`*.data`, `*.lmp`: its box; docs/LAMMPS.md). A CSV "
    "line holds exactly three numbers, separated by commas or else by blanks; the first line may name "
    "the three columns; `#` starts a comment. Each number is read whole (`0.02abc` is refused).\n"
    "\n"
    "Whatever the format, the packing is then checked, before anything is written (`granular-sim run` "
    "and `granular-sim check CONFIG.toml` alike):\n"
    "\n"
    "- every coordinate and radius finite, every radius positive;\n"
    "- every radius within `Rav [1 - delta, 1 + delta]` of `packing.mean_radius` and "
    "`packing.polydispersity` (to a relative 1e-5, six printed digits), on which the time step and "
    "every length in `Rav` rest; the message gives the values of the two keys that would match the "
    "file;\n"
    "- x wrapped into `[0, W)`: x is periodic, so a lattice whose last column sits at `x = W` starts at "
    "`x = 0`;\n"
    "- every centre strictly between the walls, and no grain through a wall by more than "
    "`packing.max_initial_overlap` of its radius;\n"
    "- the box wide enough for the periodic minimum image, `W >= 2 (2 r_max + neighbors.skin Rav)`;\n"
    "- no two grains at one centre, and no two overlapping by more than `packing.max_initial_overlap` "
    "of the smaller radius (the message names both grains, their lines and the overlap, and how many "
    "pairs exceed it).\n"
    "\n"
    "A refused packing exits with code 2, a message `FILE:LINE: ...` (`FILE:/state/grains/x row K: "
    "...` for a checkpoint) and no run directory, e.g. `packing.csv:7: column 2 (y): '0.02abc' is not "
    "a number` or `packing.csv:9: grains 3 (line 5) and 7 (line 9) overlap by 0.31 of the smaller "
    "radius (packing.max_initial_overlap = 0.25)`. The default 0.25 accepts this project's own "
    "checkpoints, whose largest overlap is about 0.06 of the smaller radius after compaction and 0.09 "
    "at the end of a cycle (1000 grains, delta 0 to 0.7, mu 0.1 to 0.5).\n";

}  // namespace

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(ch));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}


// ------------------------------------------------------------------------------------------
// Public interface.

const std::vector<ParameterInfo>& parameter_table() {
  static const std::vector<ParameterInfo> table = [] {
    const Config defaults;
    std::vector<ParameterInfo> rows;
    for (const Parameter& p : kParameters)
      rows.push_back({std::string(p.key), type_name(p), std::string(p.unit),
                      value_text(p, defaults), full_range_text(p), std::string(p.meaning)});
    return rows;
  }();
  return table;
}

const char* integrator_name(IntegratorMethod m) {
  for (const auto& n : kIntegratorMethods)
    if (n.value == m) return n.name.data();
  return "?";
}

bool sundials_available() {
#if defined(GS_HAVE_SUNDIALS)
  return true;
#else
  return false;
#endif
}

Config parse_config(const std::string& toml_text, const std::string& file_name) {
  const toml::table doc = parse_toml(toml_text, file_name);
  Config c;
  for (const Entry& e : entries_in_file_order(doc)) assign(e, c, file_name);
  check_across_keys(c, file_name);
  return c;
}

std::string to_toml(const Config& c) {
  std::string out =
      "# granular-sim configuration, every key with its value (docs/CONFIG.md).\n"
      "# key = value  # [unit] meaning\n";
  for (const Section& s : kSections) {
    const auto rows = parameters_of(s.name);
    std::vector<std::string> assignments;
    std::size_t width = 0;
    for (const Parameter& p : rows) {
      assignments.push_back(std::string(field_of(p.key)) + " = " + value_text(p, c));
      width = std::max(width, assignments.back().size());
    }
    out += "\n[" + std::string(s.name) + "]\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string& a = assignments[i];
      out += a + std::string(width - a.size() + 2, ' ') + "# [" + std::string(rows[i].unit) +
             "] " + std::string(rows[i].meaning) + "\n";
    }
  }
  return out;
}

std::string to_json(const Config& c) {
  json::rj::StringBuffer out;
  json::LineWriter w(out);
  w.StartObject();
  for (const Section& s : kSections) {
    json::key(w, s.name);
    w.StartObject();
    for (const Parameter& p : parameters_of(s.name)) {
      json::key(w, field_of(p.key));
      std::visit([&](const auto& k) { write_json(w, k, c); }, p.kind);
    }
    w.EndObject();
  }
  w.EndObject();
  return std::string(out.GetString(), out.GetSize());
}

std::string parameter_table_markdown() {
  const Config defaults;
  std::string out(kMarkdownIntro);
  for (const Section& s : kSections) {
    out += "\n## [" + std::string(s.name) + "]\n\n" + std::string(s.about) + "\n\n";
    out += "| Key | Type | Unit | Default | Range | Meaning |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const Parameter& p : parameters_of(s.name)) {
      std::string range = code(range_text(p));
      if (!p.note.empty()) range += "; " + std::string(p.note);
      out += "| " + code(p.key) + " | " + type_name(p) + " | " + cell(p.unit) + " | " +
             cell(code(value_text(p, defaults))) + " | " + cell(range) + " | " +
             cell(p.meaning) + " |\n";
    }
  }
  out += "\n" + cross_checks_markdown() + std::string(kMarkdownPackingFiles);
  return out;
}

std::string parameter_table_text() {
  const std::vector<ParameterInfo>& rows = parameter_table();
  const std::vector<std::string> header{"KEY", "TYPE", "UNIT", "DEFAULT", "RANGE", "MEANING"};
  auto columns = [](const ParameterInfo& r) {
    return std::vector<std::string>{r.key, r.type, r.unit, r.default_text, r.range, r.meaning};
  };
  std::vector<std::size_t> width(header.size());
  for (std::size_t i = 0; i < header.size(); ++i) width[i] = header[i].size();
  for (const ParameterInfo& r : rows) {
    const auto cols = columns(r);
    for (std::size_t i = 0; i < cols.size(); ++i) width[i] = std::max(width[i], cols[i].size());
  }
  auto line = [&](const std::vector<std::string>& cols) {
    std::string out;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      out += cols[i];
      if (i + 1 < cols.size()) out += std::string(width[i] - cols[i].size() + 2, ' ');
    }
    return out + "\n";
  };
  std::string out = line(header);
  for (const ParameterInfo& r : rows) out += line(columns(r));
  return out;
}

std::string value_toml(const Config& c, const std::string& key, const std::string& where) {
  const Parameter* p = find_parameter(key);
  if (!p) throw ConfigError(where + ": unknown key '" + key + "'" + did_you_mean(closest_key(key), "'"));
  return value_text(*p, c);
}

void set_value_toml(Config& c, const std::string& key, const std::string& value_toml, const std::string& where) {
  toml::table doc;
  try {
    doc = toml::parse("value = " + value_toml, where);
  } catch (const toml::parse_error& err) {
    throw ConfigError(where + ": key '" + key + "' = " + value_toml + ": not a TOML value (" +
                      std::string(err.description()) + ")");
  }
  const toml::node* node = doc.get("value");
  if (!node || doc.size() != 1)
    throw ConfigError(where + ": key '" + key + "' = " + value_toml + ": not a single TOML value");
  const Entry e{key, node, key.find('.') == std::string::npos};
  // As parse_config reads it: a known key by its row, anything else named with the nearest key.
  Config edited = c;
  assign(e, edited, where);
  c = std::move(edited);
}

void check_config(const Config& c, const std::string& where) { check_across_keys(c, where); }

}  // namespace gs
