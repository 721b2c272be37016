// nonlinear_pid with flat gain shapes is `pid`: the same efforts and states, tick for tick, in
// closed loop on a saturating lti_process plant.
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"
#include "lti_process.hpp"
#include "nonlinear_pid.hpp"
#include "pid_controller.hpp"

namespace simtune::nonlinear_pid {
namespace {

using testing::make_parameters;
using testing::run_closed_loop;
using testing::Settings;

TEST(NonlinearPid, FlatShapesReproducePidExactly) {
  const Settings law{{"ki", 1.5},
                     {"derivative.time_constant", 0.02},
                     {"antiwindup.method", std::string("back_calculation")},
                     {"derivative.on", std::string("measurement")}};
  Settings pid_settings{{"kp", 6.0}, {"kd", 0.8}};
  pid_settings.insert(pid_settings.end(), law.begin(), law.end());
  Settings nl_settings{
      {"kp_min", 6.0}, {"kp_max", 6.0}, {"tau_p", 3.0}, {"kd_max", 0.8}, {"tau_d", 0.0}};
  nl_settings.insert(nl_settings.end(), law.begin(), law.end());
  const Settings plant_settings{{"preset.name", std::string("lag")},
                                {"actuator.limit", 2.0},  // saturates: exercises the anti-windup
                                {"load.time", 8.0},
                                {"load.size", -0.3},
                                {"integrator.method", std::string("exact_zoh")}};
  lti_process::LtiProcess plant_a(
      make_parameters(lti_process::LtiProcess::schema(), plant_settings));
  lti_process::LtiProcess plant_b(
      make_parameters(lti_process::LtiProcess::schema(), plant_settings));
  pid::PidController pid(make_parameters(pid::PidController::schema(), pid_settings));
  NonlinearPid nl(make_parameters(NonlinearPid::schema(), nl_settings));
  const auto a = run_closed_loop(plant_a, pid, 2000);
  const auto b = run_closed_loop(plant_b, nl, 2000);
  ASSERT_EQ(a.size(), b.size());
  bool saturated = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].effort[0], b[k].effort[0]) << "tick " << k;
    ASSERT_EQ(a[k].q[0], b[k].q[0]) << "tick " << k;
    saturated = saturated || std::abs(a[k].effort[0]) >= 2.0;
  }
  EXPECT_TRUE(saturated);
}

}  // namespace
}  // namespace simtune::nonlinear_pid
