#pragma once
// The SUNDIALS adaptive steppers (built with GS_WITH_SUNDIALS only): ARKODE ERKStep with the
// Dormand-Prince 5(4) pair, and CVODE Adams-Moulton (orders 1-12, fixed-point corrector).
// Both integrate the same ODE (docs/INTEGRATORS.md):
//   state  y = (displacements since the last reset, velocities, spins, tangential springs of
//              the listed pairs and of each grain's two wall contacts)
//   rate   dy/dt = (v, F/m, T/I, ds/dt), forces from compute_forces_and_spring_rates: the
//              contact law of contact_law.hpp evaluated at the state's springs, the springs in
//              their projected rate form.
// The neighbour list is frozen between resets; after each time step the skin criterion
// decides a rebuild exactly as for Verlet, and the solver restarts from the new list with the
// springs carried over. A restart also happens when the walls' velocity or mu changes (the
// right-hand side jumps there), and whenever the System was changed from outside.
#include <memory>

#include "sim/integrator.hpp"

namespace gs {

// settings.method must be Arkode or Cvode.
std::unique_ptr<Integrator> make_sundials_integrator(const Config::Integrator& settings);

}  // namespace gs
