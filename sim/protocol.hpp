#pragma once
// The protocol of Sec. II as an explicit state machine whose transitions are the journal's
// events: compaction (mu = 0, walls close until porosity < psi) -> relaxation -> cycles of
// loading to eps_yy^max and unloading to 0 -> ... until the hysteresis loop is stationary
// (limit cycle) or max cycles. The protocol never opens files: it returns at each boundary
// with its events, and the runner (runner.hpp) persists them.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "checkpoints/event.hpp"
#include "sim/config.hpp"
#include "sim/integrator.hpp"
#include "sim/system.hpp"

namespace gs {

enum class Phase : std::int64_t { Compaction = 0, Relaxation = 3, Loading = 1, Unloading = 2, Finished = 4 };
const char* phase_name(Phase p);
Phase phase_from_name(const std::string& name);  // throws std::invalid_argument

// One point of the stress-strain series (the /samples table).
struct Sample {
  std::int64_t step = 0;
  double time = 0, eps_yy = 0, sigma_xx = 0, sigma_yy = 0, sigma_xy = 0;
  double wall_force_bottom = 0, wall_force_top = 0, porosity = 0, coordination = 0, kinetic_energy = 0;
  double strain_rate = 0;  // of the interval that ends at this sample [1/s]; 0 outside the cycles
  std::int64_t phase = 0;  // 0 compaction/relaxation, 1 loading, 2 unloading
};

// Everything the protocol needs to continue bit for bit (checkpointed in /state/protocol).
struct ProtocolState {
  Phase phase = Phase::Compaction;
  std::int64_t cycle = 0;          // 0 before cycling; k during and after cycle k
  std::int64_t phase_step = 0;     // steps taken in the current phase / branch
  double friction = 0;             // mu of the cycles
  // Compaction: each wall's position and speed at the start of the stage (approach, then the
  // final compaction); relaxation: KE when the walls stopped.
  double compaction_y_bottom = 0, compaction_y_top = 0, compaction_speed = 0;
  bool approach_done = false;
  std::int64_t approach_step = -1;  // step at which the walls slowed down (-1: not yet)
  double relax_kinetic0 = 0;
  // Cycling: reference height H0 and centre; a branch is samples_per_branch intervals of
  // equal strain, interval `interval` (0-based) began at phase_step `interval_start` and takes
  // `interval_steps` steps at `strain_rate` (steered by loading.rate_control at each sample).
  double height0 = 0, center = 0, strain_rate = 0;
  std::int64_t branch_steps = 0;   // steps of a branch at the constant rate of P_ref
  std::int64_t interval = 0, interval_start = 0, interval_steps = 0;
  double last_loop_distance = std::numeric_limits<double>::quiet_NaN();  // NaN before two loops exist
  std::vector<double> previous_loop;  // sigma_yy of the last complete loop [Pa]
  // Per completed cycle, in cycle order (entry k - 1 is cycle k): the series of the
  // statistical limit-cycle test (sim/stationarity.hpp).
  std::vector<double> cycle_loop_area;          // [J/m^3]
  std::vector<double> cycle_sigma_yy_peak;      // [Pa]
  std::vector<double> cycle_residual_porosity;  // [1]
  std::string rng_state;
  std::string finish_reason;       // "limit_cycle" or "max_cycles" once finished
};

// The packing at a cycle's peak strain, eps_yy^max (the /peak groups of its checkpoint, which
// app/snapshot.cpp writes): the grains, the touching pairs with their forces and branch
// vectors, and the grains touching a wall. Rows as in the System.
struct PeakState {
  std::int64_t cycle = 0, step = 0;
  double time = 0;
  Sample sample;  // the sample taken at the peak
  Walls walls;
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius;  // [m]
  struct Contacts {                  // pairs with overlap > 0
    std::vector<std::int64_t> i, j;  // rows of the grains
    std::vector<double> normal_force, tangential_force;  // [N/m]
    std::vector<double> overlap, branch_x, branch_y;     // [m]; branch vector i -> j
    std::vector<double> normal_x, normal_y;              // unit normal i -> j
  } contacts;
  struct WallContacts {
    std::vector<std::int64_t> grain, wall;               // row; 0 bottom, 1 top
    std::vector<double> normal_force, tangential_force;  // [N/m]
    std::vector<double> overlap;                         // [m]
  } wall_contacts;
};

// What one cycle leaves for its checkpoint beyond the state.
struct CycleRecord {
  std::vector<Sample> samples;
  std::optional<PeakState> peak;  // once the cycle has passed its peak
};

struct Progress {
  Phase phase;
  std::int64_t cycle, step;
  double eps_yy, sigma_yy;
  double fraction;  // of the current phase (compaction, relaxation) or cycle
  // The frame this sample is, 0 .. 2 output.frames_per_branch - 1 in the cycle (loading's
  // first), or -1. The runner writes it from the system as it is during this call: the engine
  // only says where frames fall, it opens no file.
  std::int64_t frame = -1;
};

inline ckpt::Event make_event(std::string type) {
  ckpt::Event e;
  e.type = std::move(type);
  return e;
}

enum class Boundary { CompactionDone, CyclePeak, CycleCompleted };

struct BoundaryReport {
  Boundary kind;
  std::vector<ckpt::Event> events;  // to journal, in order
  bool finished = false;            // the protocol reached its end with this boundary
};

// A numerical blow-up (NaN, overlap beyond the bound, grain through a wall). Exit code 1.
class NumericalFailure : public std::runtime_error {
 public:
  NumericalFailure(std::int64_t step, const std::string& reason)
      : std::runtime_error(reason), step(step) {}
  std::int64_t step;
};

class Protocol {
 public:
  // A new protocol at the start of compaction of system `s`. Both constructors make the
  // integrator that integrator.method selects (sim/integrator.hpp).
  Protocol(const Config& c, const System& s);
  // A protocol restored from a checkpoint.
  Protocol(const Config& c, ProtocolState st);

  // Advance `s` to the next boundary. `progress` is called at every sample.
  BoundaryReport advance(System& s, const std::function<void(const Progress&)>& progress);

  const ProtocolState& state() const { return st_; }
  ProtocolState& state() { return st_; }
  CycleRecord& record() { return record_; }
  bool finished() const { return st_.phase == Phase::Finished; }
  double wall_speed() const { return 0.5 * st_.strain_rate * st_.height0; }
  Integrator& integrator() { return *integrator_; }
  // Wall-clock seconds this process spent taking samples (overhead accounting).
  double sampling_seconds() const { return sampling_seconds_; }

 private:
  // One time step by the integrator; its failures become NumericalFailure.
  void step(System& s, double y_bottom_next, double y_top_next);
  void steps(System& s, std::span<const WallTarget> targets);  // a batch (advance_steps)
  // SUNDIALS runs: an "integrator_stats" event for the interval since the last one.
  void add_integrator_stats(BoundaryReport& r, const System& s);
  // Compaction and relaxation (Sec. II), then the set-up of the cycles.
  BoundaryReport compact(System& s, const std::function<void(const Progress&)>& progress);
  // The wall gaps at which the approach ends (H_a) and compaction ends (H*) [m].
  struct CompactionGaps {
    double target, approach;
  };
  CompactionGaps compaction_gaps(const System& s) const;
  // Steps left until the walls stop, from gap `gap` at time step dt.
  double compaction_steps_left(const CompactionGaps& gaps, double gap, double dt) const;
  // The walls close (fast through the approach, then at compaction.wall_speed) until gap < H*.
  void close_walls(System& s, const CompactionGaps& gaps, const std::function<void(const Progress&)>& progress);
  // The walls at rest until the kinetic energy has dropped or relax_max_time has passed.
  void relax(System& s, const std::function<void(const Progress&)>& progress);
  void report_compaction(const System& s, const std::function<void(const Progress&)>& progress, double fraction) const;
  // H0, the centre and the strain rate of the cycles; their figures into `done`.
  void start_cycles(const System& s, ckpt::Event& done);
  BoundaryReport branch(System& s, const std::function<void(const Progress&)>& progress);
  void sample(System& s);
  // The strain rate of the next sample interval from the last sample, rounded to a whole
  // number of steps so that every sample sits exactly on the strain grid.
  void steer_interval(double dt);
  void check_health(const System& s) const;
  // The frame (Progress::frame) of the sample that ends interval m (1-based) of a branch.
  std::int64_t frame_at(std::int64_t m, bool loading) const;
  void capture_peak(const System& s);
  ckpt::Event cycle_completed_event(const System& s);
  // Whether the loop is stationary after the cycle just completed, by loading.stationarity;
  // adds the test's figures to the cycle_completed event `e`.
  bool limit_cycle_reached(ckpt::Event& e) const;

  Config cfg_;
  ProtocolState st_;
  CycleRecord record_;
  std::unique_ptr<Integrator> integrator_;
  double sampling_seconds_ = 0;
};

// Strain rate from the inertial-number target at pressure P: I = rate * 2 Rav * sqrt(rho / P).
double strain_rate_for(const Config& c, double pressure);
// ... at the reference pressure P_ref.
double strain_rate_for(const Config& c);

}  // namespace gs
