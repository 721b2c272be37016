// The equations of motion's bias M_ab q''_b + C(q, q') - g(q), assembled from composite inertias
// and the Velocity stage's centrifugal forces, equals Simbody's own inverse dynamics
// (calcResidualForceIgnoringConstraints) at random states while the base accelerates, brakes and
// turns, and at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

constexpr double kPi = 3.141592653589793;

void expect_bias_matches_inverse_dynamics(const std::string& fixed_joints) {
  const MobileManipulatorPlant plant(
      testing::plant_parameters({{"model", testing::model_path("robots/mir100_ur5_bh282.urdf")},
                                 {"scenario", testing::model_path("scenarios/grab_and_go.yaml")},
                                 {"fixed_joints", fixed_joints},
                                 {"collision.rate", 0.0}}));
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> angle(-kPi, kPi), speed(-2.0, 2.0);
  const std::size_t n = plant.info().channels.size();
  // At rest, accelerating (3 s), braking (9.3 s), speeding up the turn (11.5 s), slowing it (12.8
  // s).
  for (const double t : {0.5, 3.0, 9.3, 11.5, 12.8}) {
    double largest_velocity_term = 0;
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> q(n), qd(n);
      for (double& v : q) v = angle(rng);
      for (double& v : qd) v = speed(rng);
      const auto bias = plant.simulation().arm_bias(q, qd, t, false);
      const auto reference = plant.simulation().arm_bias(q, qd, t, true);
      const auto at_rest = plant.simulation().arm_bias(q, std::vector<double>(n, 0.0), t, true);
      for (std::size_t c = 0; c < n; ++c) {
        EXPECT_NEAR(bias[c], reference[c], 1e-10 * (1 + std::abs(reference[c])))
            << fixed_joints << ", t = " << t << ", state #" << trial << ", joint " << c;
        largest_velocity_term =
            std::max(largest_velocity_term, std::abs(reference[c] - at_rest[c]));
      }
    }
    // The velocity-dependent part is large enough that a missing term would show.
    EXPECT_GT(largest_velocity_term, 1.0) << "t = " << t;
  }
}

TEST(MobileManipulatorBias, EqualsSimbodysInverseDynamicsWithMergedBodies) {
  expect_bias_matches_inverse_dynamics("merge");
}

// With welded bodies the hand and the payload are bodies of their own without a joint: their
// centrifugal forces must reach wrist_3's subtree.
TEST(MobileManipulatorBias, EqualsSimbodysInverseDynamicsWithWeldedBodies) {
  expect_bias_matches_inverse_dynamics("weld");
}

}  // namespace
}  // namespace simtune::mobile_manipulator
