#include "sim/make_integrator.hpp"

#include <stdexcept>
#include <string>

#if defined(GS_HAVE_SUNDIALS)
#include "sim/sundials_integrators.hpp"
#endif

namespace gs {

std::unique_ptr<Integrator> make_integrator(const Config::Integrator& settings) {
  switch (settings.method) {
    case IntegratorMethod::Verlet: return std::make_unique<VerletIntegrator>();
    case IntegratorMethod::Arkode:
    case IntegratorMethod::Cvode:
#if defined(GS_HAVE_SUNDIALS)
      return make_sundials_integrator(settings);
#else
      throw std::invalid_argument(std::string("integrator.method = \"") + integrator_name(settings.method) +
                                  "\" needs SUNDIALS, which this build does not have (GS_WITH_SUNDIALS=OFF)");
#endif
  }
  throw std::invalid_argument("integrator.method: unknown method");
}

}  // namespace gs
