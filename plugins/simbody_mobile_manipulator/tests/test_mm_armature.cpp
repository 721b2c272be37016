// The drives' reflected rotor inertia is armature: n^2 J on its own joint's diagonal of the mass
// matrix and nothing else (the rotor's own J on the parent body, I_r / n^2, is neglected), so the
// plant's mass matrix is the rigid one plus diag(I_r); and a single pendulum behind such a drive
// oscillates at the natural frequency of (I_link + I_r).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

constexpr double kPi = 3.141592653589793;

Parameters study_robot(const std::vector<double>& rotor_inertia) {
  return testing::plant_parameters({{"model", testing::model_path("robots/mir100_ur5_bh282.urdf")},
                                    {"scenario", testing::model_path("scenarios/grab_and_go.yaml")},
                                    {"rotor_inertia", rotor_inertia},
                                    {"collision.rate", 0.0}});
}

TEST(MobileManipulatorArmature, MassMatrixIsRigidPlusDiagonalRotorInertiaAt50Configurations) {
  const std::vector<double> rotor = {0.10, 0.20, 0.30, 0.05, 0.06, 0.07};
  const MobileManipulatorPlant with_rotors(study_robot(rotor));
  const MobileManipulatorPlant rigid(study_robot({0.0}));
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const std::size_t n = rotor.size();
  double largest_coupling = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(n);
    for (double& v : q) v = angle(rng);
    const auto m = with_rotors.simulation().drive_mass_matrix(q);
    const auto m0 = rigid.simulation().drive_mass_matrix(q);
    const auto m_rigid = with_rotors.simulation().rigid_mass_matrix(q);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) {
        const double expected = m0[r * n + c] + (r == c ? rotor[r] : 0.0);
        EXPECT_NEAR(m[r * n + c], expected, 1e-12)
            << "q #" << trial << " M(" << r << "," << c << ")";
        EXPECT_NEAR(m_rigid[r * n + c], m0[r * n + c], 1e-12);
        EXPECT_NEAR(m0[r * n + c], m0[c * n + r], 1e-12) << "the rigid mass matrix is symmetric";
        if (r != c) largest_coupling = std::max(largest_coupling, std::abs(m0[r * n + c]));
      }
      EXPECT_GT(m0[r * n + r], 0.0);
    }
  }
  // The arm is really coupled, so the test would see a rotor that loads other joints.
  EXPECT_GT(largest_coupling, 0.1);
}

// Small oscillations of the cart pendulum (1 kg bob 1 m below the pivot, bob inertia 1.6e-4 about
// its centre) with the cart at rest: omega^2 = m g l / (m l^2 + I_bob + I_r).
double measured_period(double rotor_inertia) {
  const std::string scenario = testing::write_temp_file("still_cart.yaml", R"(
scenario_version: 1
name: still_cart
duration: 20.0
joints:
  initial: {pendulum: 0.01}
)");
  const auto params =
      testing::plant_parameters({{"model", testing::model_path("robots/cart_pendulum.urdf")},
                                 {"scenario", scenario},
                                 {"payload.link", std::string("")},
                                 {"friction.viscous", std::vector<double>{0.0}},
                                 {"friction.coulomb", std::vector<double>{0.0}},
                                 {"rotor_inertia", std::vector<double>{rotor_inertia}},
                                 {"actuator.lag", 0.0},
                                 {"collision.rate", 0.0}});
  MobileManipulatorPlant plant(params);
  plant.reset(1);
  const std::vector<double> zero(1, 0.0);
  // Downward zero crossings of the angle, located by linear interpolation between ticks.
  std::vector<double> crossings;
  double previous = plant.true_positions()[0];
  for (int k = 0; k < 20000; ++k) {
    EXPECT_TRUE(plant.step(zero).ok());
    const double now = plant.true_positions()[0];
    if (previous > 0 && now <= 0) {
      const double t1 = plant.time();
      crossings.push_back(t1 - 1e-3 * now / (now - previous));
    }
    previous = now;
  }
  EXPECT_GE(crossings.size(), 4u);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(MobileManipulatorArmature, PendulumPeriodIsThatOfLinkPlusRotorInertia) {
  const double m = 1.0, l = 1.0, g = 9.80665, bob = 1.6e-4;
  for (const double rotor : {0.0, 1.0, 3.0}) {
    const double expected = 2 * kPi * std::sqrt((m * l * l + bob + rotor) / (m * g * l));
    // 0.01 rad amplitude: the finite-amplitude correction (1 + theta0^2 / 16) is 6e-6.
    EXPECT_NEAR(measured_period(rotor) / expected, 1.0, 2e-5) << "I_r = " << rotor;
  }
}

}  // namespace
}  // namespace simtune::mobile_manipulator
