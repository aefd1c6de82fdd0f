#pragma once
// The integrator that integrator.method selects (docs/INTEGRATORS.md): velocity Verlet, or a
// SUNDIALS stepper where the build has them. Its own unit, so that the interface
// (sim/integrator.hpp) knows none of its implementations.
#include <memory>

#include "sim/config.hpp"
#include "sim/integrator.hpp"

namespace gs {

// The integrator the configuration selects. Throws std::invalid_argument naming the key when
// a SUNDIALS method is asked for in a build without SUNDIALS.
std::unique_ptr<Integrator> make_integrator(const Config::Integrator& settings);

}  // namespace gs
