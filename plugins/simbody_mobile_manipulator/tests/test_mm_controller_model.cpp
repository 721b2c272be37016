// The controllers' robot model (libs/robot_model) built from the plant's URDF with the plant's own
// parameters equals the plant's dynamics to 1e-9: the mass matrix with rotor inertia against the
// plant's drive_mass_matrix, the holding torques against the plant's holding_torques, and the
// whole inverse dynamics (Coriolis, gravity, the torques of a moving, turning base, rotor inertia,
// friction), computed by the model in the base frame from what an IMU measures, against the
// plant's equations written in the world frame with the base's world pose and velocity (as the
// plant's integrator evaluates them), at 50 random states. Mismatch parameters must change it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "actuator_model.hpp"
#include "plant_frame_dynamics.hpp"
#include "robot_model.hpp"
#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

constexpr double kPi = 3.141592653589793;
const std::vector<double> kViscous = {2, 2, 2, 0.5, 0.5, 0.5}, kCoulomb = {3, 3, 3, 1, 1, 1};
const std::vector<double> kRotor = {0.10, 0.12, 0.09, 0.05, 0.06, 0.04};

Parameters plant_params(double payload_mass) {
  return testing::plant_parameters({{"model", testing::model_path("robots/mir100_ur5_bh282.urdf")},
                                    {"scenario", testing::model_path("scenarios/grab_and_go.yaml")},
                                    {"payload.mass", payload_mass},
                                    {"rotor_inertia", kRotor},
                                    {"friction.viscous", kViscous},
                                    {"friction.coulomb", kCoulomb},
                                    {"collision.rate", 0.0}});
}

robot_model::ModelBelief true_belief(double payload_mass) {
  robot_model::ModelBelief b;
  b.urdf = testing::model_path("robots/mir100_ur5_bh282.urdf");
  b.payload_mass = payload_mass;
  b.rotor_inertia = kRotor;
  b.viscous = kViscous;
  b.coulomb = kCoulomb;
  return b;
}

double largest(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(ControllerModel, EqualsThePlantsDynamicsTo1e9At50States) {
  const MobileManipulatorPlant plant(plant_params(3.5));
  robot_model::RobotModel model(true_belief(3.5));
  ASSERT_EQ(model.dof(), 6u);
  for (std::size_t c = 0; c < 6; ++c)
    EXPECT_EQ(model.joint_names()[c], plant.info().channels[c].name);
  ActuatorModel::Config ac;
  ac.effort_limit.assign(6, 150.0);
  ac.viscous = kViscous;
  ac.coulomb = kCoulomb;
  const ActuatorModel friction(ac);

  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-2.0, 2.0), accel(-5.0, 5.0),
      base_accel(-2.0, 2.0), yaw(-kPi, kPi), position(-20.0, 20.0);
  double worst_m = 0, worst_g = 0, worst_id = 0, largest_base_effect = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(6), qd(6), qdd(6);
    for (auto& v : q) v = angle(rng);
    for (auto& v : qd) v = rate(rng);
    for (auto& v : qdd) v = accel(rng);

    const auto m_plant = plant.simulation().drive_mass_matrix(q);
    std::vector<double> m(36);
    model.mass_matrix(q.data(), m.data());
    worst_m = std::max(worst_m, largest(m, m_plant));

    std::vector<double> diagonal(6);
    model.mass_matrix_diagonal(q.data(), diagonal.data());
    for (std::size_t c = 0; c < 6; ++c)
      worst_m = std::max(worst_m, std::abs(diagonal[c] - m_plant[c * 6 + c]));

    const auto g_plant = plant.simulation().holding_torques(q);
    std::vector<double> g(6);
    model.gravity(q.data(), g.data());
    worst_g = std::max(worst_g, largest(g, g_plant));

    // The base somewhere in the world, moving and turning: what the plant integrates with.
    BaseKinematics k;
    k.pose = {position(rng), position(rng), yaw(rng)};
    k.vx = rate(rng);
    k.vy = rate(rng);
    k.yaw_rate = rate(rng);
    k.ax = base_accel(rng);
    k.ay = base_accel(rng);
    k.yaw_acceleration = base_accel(rng);
    std::vector<double> tau_plant =
        testing::plant_frame_residual(plant.robot(), 9.80665, k, q, qd, qdd);
    for (std::size_t c = 0; c < 6; ++c)
      tau_plant[c] += kRotor[c] * qdd[c] + friction.friction(c, qd[c]);
    // What the base's IMU gives: the origin's acceleration in the base frame and the yaw motion.
    const double cy = std::cos(k.pose.yaw), sy = std::sin(k.pose.yaw);
    const robot_model::BaseMotion imu{cy * k.ax + sy * k.ay, -sy * k.ax + cy * k.ay, k.yaw_rate,
                                      k.yaw_acceleration};
    std::vector<double> tau(6), at_rest(6);
    model.inverse_dynamics(q.data(), qd.data(), qdd.data(), imu, tau.data());
    worst_id = std::max(worst_id, largest(tau, tau_plant));
    model.inverse_dynamics(q.data(), qd.data(), qdd.data(), robot_model::BaseMotion{},
                           at_rest.data());
    largest_base_effect = std::max(largest_base_effect, largest(tau, at_rest));
    // g + b in one call equals gravity() plus base_torques().
    std::vector<double> g_plus_b(6), b(6), sum(6);
    model.gravity_plus_base_torques(q.data(), qd.data(), imu, g_plus_b.data());
    model.base_torques(q.data(), qd.data(), imu, b.data());
    for (std::size_t c = 0; c < 6; ++c) sum[c] = g[c] + b[c];
    worst_g = std::max(worst_g, largest(g_plus_b, sum));
  }
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_g, 1e-9);
  EXPECT_LT(worst_id, 1e-9);
  // The base terms are not negligible (else the comparison above would not test them).
  EXPECT_GT(largest_base_effect, 1.0);
}

TEST(ControllerModel, MismatchParametersChangeTheModel) {
  const MobileManipulatorPlant plant(plant_params(3.5));
  const std::vector<double> q = {0, -0.2, 0.3, -1.67, -1.5708, 0};  // the carry pose
  const auto g_true = plant.simulation().holding_torques(q);
  std::vector<double> g(6);
  robot_model::RobotModel light(true_belief(0.0));
  light.gravity(q.data(), g.data());
  // Without the 3.5 kg drill the shoulder-lift torque drops by about 3.5 g times its lever.
  EXPECT_GT(std::abs(g_true[1]) - std::abs(g[1]), 20.0);
  // The model with a 0 kg payload equals the plant with a 0 kg payload.
  const MobileManipulatorPlant empty(plant_params(0.0));
  EXPECT_LT(largest(g, empty.simulation().holding_torques(q)), 1e-9);
  auto heavier_links = true_belief(0.0);
  heavier_links.link_mass_scale = 1.2;
  robot_model::RobotModel scaled(heavier_links);
  std::vector<double> g_scaled(6);
  scaled.gravity(q.data(), g_scaled.data());
  for (std::size_t c = 1; c < 4; ++c) EXPECT_NEAR(g_scaled[c], 1.2 * g[c], 1e-9 + 1e-12 * g[c]);
}

}  // namespace
}  // namespace simtune::mobile_manipulator
