// A damped pendulum hanging from a cart that accelerates at a constant a comes to rest tilted
// back by atan(a/g) from the vertical (in the cart's frame gravity is g down plus a backwards).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

double settled_angle(double acceleration, double& final_speed) {
  const std::string scenario = testing::write_temp_file("pendulum.yaml", R"(
scenario_version: 1
name: accelerating_cart
duration: 8.5
limits: {base_speed: 30.0, base_acceleration: 5.0}
base:
  ramp: 0.01
  segments:
    - {type: accelerate, duration: 8.4, acceleration: )" + std::to_string(acceleration) +
                                                                             R"(}
)");
  // Critically damped-ish: m L^2 = 1 kg m^2, g_eff ~ 10 m/s^2, so b = 3 N m s/rad gives
  // zeta ~ 0.5 and the pendulum settles within a few seconds.
  const auto params =
      testing::plant_parameters({{"model", testing::model_path("robots/cart_pendulum.urdf")},
                                 {"scenario", scenario},
                                 {"payload.link", std::string("")},
                                 {"friction.viscous", std::vector<double>{3.0}},
                                 {"friction.coulomb", std::vector<double>{0.0}},
                                 {"rotor_inertia", std::vector<double>{0.0}},
                                 {"integrator.method", std::string("dopri5")},
                                 {"integrator.accuracy", 1e-8}});
  MobileManipulatorPlant plant(params);
  plant.reset(3);
  const std::vector<double> zero(1, 0.0);
  for (int k = 0; k < 8000; ++k) {
    const auto status = plant.step(zero);
    EXPECT_TRUE(status.ok()) << status.detail;
    if (!status.ok()) break;
  }
  final_speed = plant.true_velocities()[0];
  return plant.true_positions()[0];
}

TEST(MobileManipulatorPendulum, SettlesAtArctanOfAccelerationOverGravity) {
  const double g = 9.80665;
  for (const double a : {1.0, 2.5}) {
    double speed = 0;
    const double angle = settled_angle(a, speed);
    // The pivot turns about +y: a positive angle swings the bob to -x, behind the cart.
    EXPECT_NEAR(angle, std::atan(a / g), 1e-5) << "a = " << a;
    EXPECT_NEAR(speed, 0.0, 1e-4) << "a = " << a;
  }
}

}  // namespace
}  // namespace simtune::mobile_manipulator
