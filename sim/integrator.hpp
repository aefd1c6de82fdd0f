#pragma once
// Integrators: what advances a System by one time step. Velocity Verlet (gs::advance,
// sim/verlet.cpp) is the production integrator; the SUNDIALS adaptive steppers
// (sim/sundials_integrators.hpp) advance the same system, with the same contact law in rate
// form, as error-controlled references that validate it (docs/INTEGRATORS.md).
//
// sim/make_integrator.hpp makes the one the configuration selects.
//
// The interface is one virtual call per time step or per batch of steps (steps(), between two
// looks at the state), never per pair: the Verlet hot loop is gs::advance / gs::advance_steps.
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "sim/config.hpp"
#include "sim/system.hpp"

namespace gs {

// What an integrator did over some interval (cleared by Integrator::take_stats).
struct IntegratorStats {
  std::int64_t steps = 0;            // accepted internal steps (Verlet: one per time step)
  std::int64_t rejected = 0;         // steps rejected by the error test or the corrector
  std::int64_t rhs_evaluations = 0;  // force evaluations
  std::int64_t resets = 0;           // fresh solvers (neighbour rebuild, wall or mu switch)
  std::int64_t restarts = 0;         // restarts after springs were put on the Coulomb limit
  std::int64_t projections = 0;      // springs put on the limit at a slip onset (Verlet's jump)
  double smallest_step = std::numeric_limits<double>::infinity();  // [s]
  double largest_step = 0.0;                                       // [s]
  void add_step(double h);
};

// The solver failed (too many internal steps, repeated error-test failures, ...). The protocol
// turns it into a NumericalFailure (exit code 1, last checkpoint kept).
class IntegratorFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual IntegratorMethod method() const = 0;
  // Advance s by one time step s.model.dt: grains, contact springs and the forces of
  // s.pairs / s.wall at t + dt, s.step and s.time incremented. The walls move at constant
  // velocity to the given positions (prescribed motion, set exactly at the end of the step).
  virtual void step(System& s, double y_bottom_next, double y_top_next) = 0;
  // targets.size() steps, the k-th ending with the walls at targets[k]: the same as as many
  // calls of step(). Verlet fuses consecutive steps (advance_steps); what reads the state at
  // whole steps (samples, health checks) goes between calls.
  virtual void steps(System& s, std::span<const WallTarget> targets) {
    for (const WallTarget& w : targets) step(s, w.y_bottom, w.y_top);
  }
  // Adaptive steppers only: the solver settings, e.g. "Dormand-Prince 5(4), rtol 1e-06".
  virtual std::string description() const = 0;

  const IntegratorStats& stats() const { return stats_; }
  IntegratorStats take_stats();

 protected:
  IntegratorStats stats_;
};

// Velocity Verlet: gs::advance, bit for bit.
class VerletIntegrator final : public Integrator {
 public:
  IntegratorMethod method() const override { return IntegratorMethod::Verlet; }
  void step(System& s, double y_bottom_next, double y_top_next) override;
  void steps(System& s, std::span<const WallTarget> targets) override;
  std::string description() const override { return "velocity Verlet, fixed dt"; }
};

// Undamped contact duration of the two lightest grains of s, pi sqrt(m_min / (2 k_n)) [s]:
// the time unit of the steppers' step bound and tolerances.
double contact_time_of(const System& s);

}  // namespace gs
