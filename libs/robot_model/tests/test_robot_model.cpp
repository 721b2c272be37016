// The controller-side robot model against closed-form answers on the cart pendulum
// (models/robots/cart_pendulum.urdf: a 1 kg bob, I = 0.00016 kg*m^2 about its centre, l = 1 m below
// a pivot whose axis is the cart's y): M = m l^2 + I + I_r, g(q) = m g l sin q, c = 0, and in the
// base frame a base acceleration a_x needs -m a_x l cos q, a turn at rate w needs
// -m w^2 l^2 sin q cos q (the centrifugal pull), a yaw acceleration or a_y none. The comparison
// with the plant's own equations of motion (1e-9) is in the plant's tests
// (test_mm_controller_model), which may link the plant.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "expect_throws.hpp"
#include "robot_model.hpp"
#include "simtune/error.hpp"

namespace {

using simtune::robot_model::BaseMotion;
using simtune::robot_model::ModelBelief;
using simtune::robot_model::RobotModel;

constexpr double kG = 9.80665, kM = 1.0, kL = 1.0, kI = 0.00016;

ModelBelief pendulum(double rotor = 0.0) {
  ModelBelief b;
  b.urdf = std::string(SIMTUNE_SOURCE_ROOT) + "/models/robots/cart_pendulum.urdf";
  b.payload_link = "";
  b.rotor_inertia = {rotor};
  return b;
}

TEST(RobotModel, PendulumMassMatrixGravityAndCoriolisHaveTheirClosedForms) {
  RobotModel model(pendulum(0.3));
  ASSERT_EQ(model.dof(), 1u);
  EXPECT_EQ(model.joint_names().at(0), "pendulum");
  for (double q : {-2.0, -0.7, 0.0, 0.4, 1.3, 3.0}) {
    double m = 0, m_rigid = 0, g = 0, c = 0;
    model.mass_matrix(&q, &m);
    model.mass_matrix(&q, &m_rigid, false);
    model.gravity(&q, &g);
    const double qd = 2.5;
    model.coriolis(&q, &qd, &c);
    EXPECT_NEAR(m, kM * kL * kL + kI + 0.3, 1e-12);
    EXPECT_NEAR(m_rigid, kM * kL * kL + kI, 1e-12);
    EXPECT_NEAR(g, kM * kG * kL * std::sin(q), 1e-12);
    EXPECT_NEAR(c, 0.0, 1e-12);
  }
}

TEST(RobotModel, PendulumBaseTorquesAreTheFictitiousForcesOfTheBaseFrame) {
  RobotModel model(pendulum());
  for (double q : {-1.1, 0.0, 0.5, 2.0}) {
    const double qd = -1.5;
    double b = 0;
    model.base_torques(&q, &qd, BaseMotion{2.0, 0.0, 0.0, 0.0}, &b);
    EXPECT_NEAR(b, -kM * 2.0 * kL * std::cos(q), 1e-12) << "a_x at q " << q;
    model.base_torques(&q, &qd, BaseMotion{0.0, 1.7, 0.0, 0.0}, &b);
    EXPECT_NEAR(b, 0.0, 1e-12) << "a_y at q " << q;
    model.base_torques(&q, &qd, BaseMotion{0.0, 0.0, 1.2, 0.0}, &b);
    EXPECT_NEAR(b, -kM * 1.2 * 1.2 * kL * kL * std::sin(q) * std::cos(q), 1e-12)
        << "yaw rate at q " << q;
    model.base_torques(&q, &qd, BaseMotion{0.0, 0.0, 0.0, 3.0}, &b);
    EXPECT_NEAR(b, 0.0, 1e-12) << "yaw acceleration at q " << q;
  }
}

TEST(RobotModel, InverseDynamicsSumsEveryTermAndTheBeliefChangesThem) {
  ModelBelief belief = pendulum(0.2);
  belief.viscous = {0.5};
  belief.coulomb = {1.5};
  RobotModel model(belief);
  const double q = 0.6, qd = 0.8, qdd = -2.0;
  const BaseMotion base{1.0, 0.0, 0.0, 0.0};
  double tau = 0;
  model.inverse_dynamics(&q, &qd, &qdd, base, &tau);
  const double expected = (kM * kL * kL + kI + 0.2) * qdd + kM * kG * kL * std::sin(q) -
                          kM * 1.0 * kL * std::cos(q) + 0.5 * qd + 1.5 * std::tanh(qd / 0.01);
  EXPECT_NEAR(tau, expected, 1e-12);
  RobotModel::Terms no_gravity_no_base_no_friction{false, false, false};
  model.inverse_dynamics(&q, &qd, &qdd, base, no_gravity_no_base_no_friction, &tau);
  EXPECT_NEAR(tau, (kM * kL * kL + kI + 0.2) * qdd, 1e-12);

  // Link masses scaled by 1.5: the bob's gravity torque and inertia scale with it.
  belief.link_mass_scale = 1.5;
  RobotModel heavier(belief);
  double g = 0, m = 0;
  heavier.gravity(&q, &g);
  heavier.mass_matrix(&q, &m, false);
  EXPECT_NEAR(g, 1.5 * kM * kG * kL * std::sin(q), 1e-12);
  EXPECT_NEAR(m, 1.5 * (kM * kL * kL + kI), 1e-12);
}

TEST(RobotModel, BadBeliefsAreErrorsNamingTheKey) {
  ModelBelief b = pendulum();
  b.payload_link = "no_such_link";
  auto e = simtune::testing::thrown<simtune::ParameterError>([&] { RobotModel model(b); },
                                                             "no_such_link");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->key(), "payload.link");
  b = pendulum();
  b.rotor_inertia = {0.1, 0.2};
  e = simtune::testing::thrown<simtune::ParameterError>([&] { RobotModel model(b); }, "");
  ASSERT_TRUE(e) << "two rotor inertias for one joint were accepted";
  EXPECT_EQ(e->key(), "rotor_inertia");
}

}  // namespace
