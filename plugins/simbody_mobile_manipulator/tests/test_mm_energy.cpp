// Conservation of energy: with the base standing still, no effort and no friction, the arm falls
// and swings under gravity alone, so kinetic + potential energy must stay constant.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

TEST(MobileManipulatorEnergy, PassiveSwingConservesEnergyToAMillijouleOverTenSeconds) {
  // The stretched-out pose of grab_and_go: the arm drops from horizontal and swings chaotically.
  const std::string scenario = testing::write_temp_file("energy.yaml", R"(
scenario_version: 1
name: passive_swing
duration: 10.0
joints:
  initial: {shoulder_pan: 0.3, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
)");
  const auto params =
      testing::plant_parameters({{"model", testing::model_path("robots/mir100_ur5_bh282.urdf")},
                                 {"scenario", scenario},
                                 {"integrator.method", std::string("dopri5")},
                                 {"integrator.accuracy", 1e-8},
                                 {"friction.viscous", std::vector<double>{0.0}},
                                 {"friction.coulomb", std::vector<double>{0.0}},
                                 {"collision.rate", 0.0},
                                 {"divergence.joint_margin", 1e3}});
  MobileManipulatorPlant plant(params);
  plant.reset(1);
  const double e0 = plant.total_energy();
  const std::vector<double> zero(6, 0.0);
  double worst = 0, max_speed = 0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(plant.step(zero).ok()) << "tick " << k;
    worst = std::max(worst, std::abs(plant.total_energy() - e0));
    for (double v : plant.true_velocities()) max_speed = std::max(max_speed, std::abs(v));
  }
  EXPECT_NEAR(plant.time(), 10.0, 1e-12);
  EXPECT_GT(max_speed, 2.0) << "the arm should really swing";
  EXPECT_LT(worst, 1e-3) << "energy drift [J] over 10 s, E0 = " << e0;
}

}  // namespace
}  // namespace simtune::mobile_manipulator
