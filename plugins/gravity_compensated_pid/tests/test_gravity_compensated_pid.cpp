// gravity_compensated_pid on the study's plant: with all gains 0 and the exact model, ideal drives
// (no lag, no friction) and sensors (no delay, no quantisation) and the base at rest, the model's
// gravity torque alone holds the carry pose with the 3.5 kg drill: drift below 1e-6 rad over 5 s
// (without it the arm falls). Relative gains multiply the seeded ones; a zero seed is an error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "closed_loop.hpp"
#include "expect_throws.hpp"
#include "gravity_compensated_pid.hpp"
#include "mobile_manipulator_plant.hpp"
#include "simtune/error.hpp"

namespace simtune::gravity_compensated_pid {
namespace {

using testing::make_parameters;

std::string scientific(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", v);
  return text;
}

std::string model_path(const std::string& relative) {
  return std::string(SIMTUNE_SOURCE_ROOT) + "/models/" + relative;
}

mobile_manipulator::MobileManipulatorPlant ideal_still_plant() {
  return mobile_manipulator::MobileManipulatorPlant(
      make_parameters(mobile_manipulator::MobileManipulatorPlant::schema(),
                      {{"model", model_path("robots/mir100_ur5_bh282.urdf")},
                       {"scenario", model_path("scenarios/static_hold.yaml")},
                       {"reference_mode", std::string("hold")},
                       {"actuator.lag", 0.0},
                       {"sensor.delay_ticks", std::int64_t{0}},
                       {"sensor.quantisation", 0.0},
                       {"sensor.velocity", std::string("true")},
                       {"friction.viscous", std::vector<double>{0.0}},
                       {"friction.coulomb", std::vector<double>{0.0}},
                       {"collision.rate", 0.0}}));
}

double drift_over(mobile_manipulator::MobileManipulatorPlant& plant, Controller& controller,
                  double seconds) {
  const auto ticks = static_cast<std::size_t>(std::llround(seconds / plant.info().control_period));
  testing::run_closed_loop(plant, controller, ticks);
  double drift = 0;
  for (std::size_t c = 0; c < plant.info().channels.size(); ++c)
    drift = std::max(drift, std::abs(plant.true_positions()[c] - plant.scenario().initial_pose[c]));
  return drift;
}

TEST(GravityCompensatedPid, GravityTorqueAloneHoldsTheCarryPoseWithin1e6For5s) {
  auto plant = ideal_still_plant();
  GravityCompensatedPid holding(make_parameters(
      GravityCompensatedPid::schema(), {{"model", model_path("robots/mir100_ur5_bh282.urdf")}}));
  const double drift = drift_over(plant, holding, 5.0);
  RecordProperty("drift_rad", scientific(drift));
  EXPECT_LT(drift, 1e-6);
  // The same with a model that believes there is no drill: the arm sags (the test can fail).
  GravityCompensatedPid wrong(make_parameters(
      GravityCompensatedPid::schema(),
      {{"model", model_path("robots/mir100_ur5_bh282.urdf")}, {"payload.mass", 0.0}}));
  EXPECT_GT(drift_over(plant, wrong, 0.5), 1e-3);
}

TEST(GravityCompensatedPid, RelativeGainsMultiplyTheSeededGains) {
  GravityCompensatedPid c(make_parameters(GravityCompensatedPid::schema(),
                                          {{"model", model_path("robots/mir100_ur5_bh282.urdf")},
                                           {"relative", true},
                                           {"kp", std::vector<double>{0.5}},
                                           {"ki", std::vector<double>{0.25}},
                                           {"kd", std::vector<double>{2.0}},
                                           {"init.kp", std::vector<double>{1000.0}},
                                           {"init.ki", std::vector<double>{400.0}},
                                           {"init.kd", std::vector<double>{10.0}}}));
  auto plant = ideal_still_plant();
  const std::vector<std::size_t> lift = {1};
  c.bind(plant.info(), lift);
  const auto g = c.linear_gains("shoulder_lift");
  ASSERT_TRUE(g.has_value());
  EXPECT_DOUBLE_EQ(g->kp, 500.0);
  EXPECT_DOUBLE_EQ(g->ki, 100.0);
  EXPECT_DOUBLE_EQ(g->kd, 20.0);
  GravityCompensatedPid unseeded(make_parameters(
      GravityCompensatedPid::schema(), {{"model", model_path("robots/mir100_ur5_bh282.urdf")},
                                        {"relative", true},
                                        {"kp", std::vector<double>{0.5}}}));
  const auto e = testing::thrown<ParameterError>([&] { unseeded.bind(plant.info(), lift); }, "");
  ASSERT_TRUE(e) << "relative gains without a seed were accepted";
  EXPECT_EQ(e->key(), "init.kp");
}

}  // namespace
}  // namespace simtune::gravity_compensated_pid
