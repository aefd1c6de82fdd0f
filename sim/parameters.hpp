#pragma once
// The run's parameters as values (SI units): what the engine reads. Their table, parsing,
// validation and TOML form are sim/config.hpp's; quantities derived from them (t_c, moduli,
// the time step) sim/material.hpp's.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace gs {

enum class DampingMode { Restitution, Coefficient };
// Velocity Verlet (production), or a SUNDIALS adaptive stepper as the reference that
// validates it (docs/INTEGRATORS.md): ARKODE's explicit Runge-Kutta ERKStep, CVODE's Adams.
enum class IntegratorMethod { Verlet, Arkode, Cvode };

struct Config {
  struct Packing {
    std::int64_t grains = 1000;       // N
    double polydispersity = 0.5;      // delta: radii uniform in [Rav(1-delta), Rav(1+delta)]
    double mean_radius = 0.02;        // Rav [m]
    double width = 50.0;              // W in units of Rav (periodic in x)
    double height = 150.0;            // initial wall gap H in units of Rav
    double density = 2650.0;          // rho_g [kg/m^3] (Table I); disks of unit thickness
    std::uint64_t seed = 1;           // random placement
    std::string file;                 // "" = random placement; else a CSV (x,y,r), a checkpoint or a LAMMPS data file
    // A packing.file is refused where two grains overlap by more than this x the smaller radius
    // of the pair, or a grain a wall by more than this x its radius. The random placement
    // overlaps nothing; this project's own checkpoints reach 0.06 after compaction and 0.09 at
    // the end of a cycle (1000 grains, delta 0 to 0.7, mu 0.1 to 0.5; the overlaps follow the
    // strain, not the stiffness). 0.25 accepts them 2.5 times over and stays a quarter of
    // safety.max_overlap, where a run fails; an overlap of order one radius is a bad file.
    double max_initial_overlap = 0.25;
    bool operator==(const Packing&) const = default;
  } packing;
  struct Contact {
    // "linear" spring-dashpot (Table I), "linear_scaled" (the same with k_n, k_s scaled by the
    // pair's effective radius, equal to Table I's for two grains of radius Rav) or "hertz_mindlin"
    std::string law = "linear";
    double normal_stiffness = 191.30e9;      // k_n [N/m per m of thickness] (Table I)
    double tangential_stiffness = 183.32e9;  // k_s [N/m per m of thickness] (Table I)
    double friction = 0.3;            // micro friction mu during cycling (Table I: 0.1, 0.3, 0.5)
    double poisson_ratio = 0.08;      // nu (Table I; unused by the linear law)
    // Hertz-Mindlin (docs/CONTACT_LAWS.md): E of quartz, G = 44 GPa, E = 2 G (1 + nu); Table I's
    // k_n = 4 G / (1 - nu) and k_s = 8 G / (2 - nu) are Mindlin's coefficients of this G.
    double young_modulus = 95.04e9;   // E [Pa]
    double match_overlap = 0.0;       // > 0: E such that S_n(match_overlap Rav) = k_n [Rav]
    bool operator==(const Contact&) const = default;
  } contact;
  struct Damping {
    DampingMode mode = DampingMode::Restitution;
    double restitution = 0.7;         // normal restitution of every pair (mode restitution)
    double normal_coefficient = 2e-7;     // gamma_n [kg/(m s)] (mode coefficient; Table I value)
    double tangential_coefficient = 2e-7; // gamma_s [kg/(m s)] (mode coefficient; Table I value)
    double tangential_fraction = 0.5; // gamma_s / gamma_n in mode restitution
    double background = 0.0;          // drag rate relative to the affine velocity field [1/s]
    bool operator==(const Damping&) const = default;
  } damping;
  struct Time {
    // dt / t_c of the two smallest grains. 0.1 is the production step (docs/MODEL.md, "Time
    // step": the ARKODE comparison and the ensemble check); 0.02 is the paper's resolution.
    double step_fraction = 0.1;
    double step = 0.0;                // explicit dt [s]; 0 = derived from step_fraction
    bool operator==(const Time&) const = default;
  } time;
  struct Integrator {
    IntegratorMethod method = IntegratorMethod::Verlet;
    double relative_tolerance = 1e-6;   // SUNDIALS steppers: relative tolerance
    double absolute_tolerance = 1e-9;   // ... absolute, in units of Rav, Rav/t_c, 1/t_c
    double max_step_fraction = 0.1;     // ... largest internal step / t_c
    bool operator==(const Integrator&) const = default;
  } integrator;
  struct Neighbors {
    double skin = 0.2;                // Verlet skin in units of Rav
    bool operator==(const Neighbors&) const = default;
  } neighbors;
  struct Compaction {
    double wall_speed = 5.0;          // each wall's speed towards the centre [m/s]
    double approach_speed = 25.0;     // the walls' speed while porosity > approach_porosity [m/s]
    double approach_porosity = 0.25;  // below it, the walls slow down to wall_speed
    double target_porosity = 0.15;    // walls stop when porosity < this (Sec. II)
    double friction = 0.0;            // mu during compaction (Sec. II: 0)
    double relax_energy_fraction = 1e-4;  // relaxation ends when KE < this x KE at wall stop
    double relax_max_time = 0.02;     // relaxation ends at the latest after this time [s]
    bool operator==(const Compaction&) const = default;
  } compaction;
  struct Loading {
    double max_strain = 0.1;          // eps_yy^max (Sec. II)
    double inertial_number = 1e-3;    // target I = rate * 2Rav * sqrt(rho / P_ref)
    double reference_pressure = 1e9;  // P_ref [Pa] at which the target I is met
    std::string rate_control = "inertial";  // "inertial": I held at max(P, P_ref); "constant"
    std::int64_t samples_per_branch = 100;
    std::int64_t max_cycles = 30;
    std::int64_t min_cycles = 3;
    // How the limit cycle is recognised (sim/stationarity.hpp, docs/MODEL.md "Limit cycle"):
    // "statistical": no drift or step of the loop area, peak sigma_yy and residual porosity
    // over the last `stationarity_window` cycles stands out of their scatter by more than
    // `stationarity_tolerance` relative; "loop_distance": successive loops differ by less
    // than `loop_tolerance`.
    std::string stationarity = "statistical";
    std::int64_t stationarity_window = 6;
    double stationarity_tolerance = 1e-3;
    double loop_tolerance = 1e-3;     // limit cycle when successive loops differ by less
    bool operator==(const Loading&) const = default;
  } loading;
  struct Safety {
    // The paper's granular-solid regime (eps_yy = 0.1 at k_n = 191 GPa) squeezes small grains
    // between large ones to overlaps of half their radius; beyond one radius the law is void.
    double max_overlap = 1.0;         // run fails if an overlap exceeds this x smaller radius
    std::int64_t check_interval = 1000;  // steps between NaN / overlap / escape checks
    bool operator==(const Safety&) const = default;
  } safety;
  struct Output {
    // States written inside each branch for viewing (RUN/frames/, docs/CHECKPOINT.md
    // "Frames"); 0 = none. Output only: checkpoints stay the restart points.
    std::int64_t frames_per_branch = 0;
    // Each checkpoint's VTK sidecar (cycle-NNNN.pvd and .vtu), beside its XDMF.
    bool checkpoint_vtk = true;
    bool operator==(const Output&) const = default;
  } output;

  // Field-by-field equality: parsing a written run.toml must give back the same Config.
  bool operator==(const Config&) const = default;
};

// A bad input: names the file, the key and what was expected. Exit code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gs
