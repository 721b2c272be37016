#include "integrator_choice.hpp"

#include "simtune/error.hpp"

namespace simtune::mobile_manipulator {

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = {"rk_merson",
                                                 "rk3",
                                                 "rk2",
                                                 "rk_feldberg",
                                                 "semi_explicit_euler2",
                                                 "verlet",
                                                 "explicit_euler",
                                                 "semi_explicit_euler",
                                                 "cpodes"};
  return names;
}

bool integrator_needs_fixed_step(const std::string& method) {
  return method == "semi_explicit_euler";
}

std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& method,
                                                   const SimTK::System& system, double accuracy,
                                                   double fixed_step) {
  std::unique_ptr<SimTK::Integrator> integ;
  if (method == "rk_merson") {
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  } else if (method == "rk3") {
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  } else if (method == "rk2") {
    integ = std::make_unique<SimTK::RungeKutta2Integrator>(system);
  } else if (method == "rk_feldberg") {
    integ = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
  } else if (method == "semi_explicit_euler2") {
    integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  } else if (method == "verlet") {
    integ = std::make_unique<SimTK::VerletIntegrator>(system);
  } else if (method == "explicit_euler") {
    integ = std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
  } else if (method == "semi_explicit_euler") {
    if (!(fixed_step > 0)) {
      throw ParameterError("integrator.fixed_step",
                           "semi_explicit_euler has no error control: give a fixed step > 0 s");
    }
    integ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system, fixed_step);
  } else if (method == "cpodes") {
    integ = std::make_unique<SimTK::CPodesIntegrator>(system);
  } else {
    throw ParameterError("integrator.method", "unknown integrator '" + method + "'");
  }
  integ->setAccuracy(accuracy);
  if (fixed_step > 0) integ->setFixedStepSize(fixed_step);
  // Forces change between calls (zero-order hold): never interpolate across a tick boundary.
  integ->setAllowInterpolation(false);
  integ->setReturnEveryInternalStep(false);
  return integ;
}

}  // namespace simtune::mobile_manipulator
