#pragma once
// The Simbody integrators the plant offers, by the names used in `integrator.method`.
#if defined(NDEBUG)
#error "Simbody users must be compiled without NDEBUG (use simtune_no_ndebug / USES_SIMBODY)"
#endif
#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

namespace simtune::mobile_manipulator {

// Names accepted by make_integrator, the default first.
const std::vector<std::string>& integrator_names();

// True for methods that need a fixed step (integrator.fixed_step > 0).
bool integrator_needs_fixed_step(const std::string& method);

// accuracy: relative error tolerance of the error-controlled methods; fixed_step > 0 switches any
// method to that constant step [s] (error control off).
std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& method,
                                                   const SimTK::System& system, double accuracy,
                                                   double fixed_step);

}  // namespace simtune::mobile_manipulator
