// dob_pid on a double integrator y'' = (u + d) / J (lti.process, 1/(J s^2), J = 2, exact ZOH):
// a PD alone settles a constant load d with the offset -d / kp (here 0.05); with the observer,
// whose nominal inertia is the plant's, the estimate converges to the load and cancels it, so the
// error returns to 0 (in steady state w = u, d^ = u, and u = kp e + d^ forces e = 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop.hpp"
#include "dob_pid.hpp"
#include "expect_throws.hpp"
#include "lti_process.hpp"
#include "simtune/error.hpp"

namespace simtune::dob_pid {
namespace {

using testing::make_parameters;

lti_process::LtiProcess double_integrator() {
  return lti_process::LtiProcess(make_parameters(
      lti_process::LtiProcess::schema(), {{"num", std::vector<double>{1.0}},
                                          {"den", std::vector<double>{2.0, 0.0, 0.0}},
                                          {"control_period", 0.001},
                                          {"duration", 10.0},
                                          {"reference.step_size", std::vector<double>{0.5}},
                                          {"reference.step_time", 1.0},
                                          {"load.size", std::vector<double>{-5.0}},
                                          {"load.time", 5.0},
                                          {"integrator.method", std::string("exact_zoh")}}));
}

TEST(DobPid, CancelsAConstantLoadThatLeavesAPdWithAnOffset) {
  auto plant = double_integrator();
  DobPid dob(make_parameters(DobPid::schema(), {{"kp", std::vector<double>{100.0}},
                                                {"kd", std::vector<double>{20.0}},
                                                {"derivative.source", std::string("measured_rate")},
                                                {"bandwidth", std::vector<double>{50.0}},
                                                {"nominal_inertia", std::vector<double>{2.0}}}));
  const auto samples = testing::run_closed_loop(plant, dob, 10000);
  ASSERT_EQ(samples.size(), 10000u);
  double peak_after_load = 0;
  for (const auto& s : samples)
    if (s.time > 5.0) peak_after_load = std::max(peak_after_load, std::abs(s.q_ref[0] - s.q[0]));
  const auto& last = samples.back();
  EXPECT_GT(peak_after_load, 1e-3);  // the load does push the output
  EXPECT_LT(std::abs(last.q_ref[0] - last.q[0]), 1e-6) << "a PD alone would sit at 0.05";
  // The estimate (telemetry y.d_hat) is the load the controller pays: -d = 5.
  EXPECT_NEAR(last.telemetry[2], 5.0, 1e-6);
}

TEST(DobPid, NeedsANominalInertiaOrAModel) {
  const auto e = ::simtune::testing::thrown<ParameterError>(
      [&] {
        DobPid dob(make_parameters(DobPid::schema(), {{"kp", std::vector<double>{1.0}}}));
      },
      "");
  ASSERT_TRUE(e) << "a DOB without a nominal inertia was accepted";
  EXPECT_EQ(e->key(), "nominal_inertia");
}

}  // namespace
}  // namespace simtune::dob_pid
