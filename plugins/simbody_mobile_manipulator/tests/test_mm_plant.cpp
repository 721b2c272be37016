// Plant behaviour: drives (saturation, lag), sensors (delay, quantisation, seeded noise),
// divergence and collision statuses instead of exceptions, observation layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "actuator_model.hpp"
#include "collision_monitor.hpp"
#include "expect_throws.hpp"
#include "robot_description.hpp"
#include "sensor_model.hpp"
#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

Parameters ur5_parameters(const std::string& scenario, std::map<std::string, Value> extra = {}) {
  extra["model"] = testing::model_path("robots/mir100_ur5_bh282.urdf");
  extra["scenario"] = scenario;
  return testing::plant_parameters(extra);
}

std::size_t extra_index(const PlantInfo& info, const std::string& name) {
  for (std::size_t i = 0; i < info.extra_names.size(); ++i) {
    if (info.extra_names[i] == name) return i;
  }
  ADD_FAILURE() << "no extra named " << name;
  return 0;
}

TEST(ActuatorModel, SaturatesAndFollowsTheFirstOrderLagExactly) {
  ActuatorModel::Config c;
  c.effort_limit = {150.0, 28.0};
  c.lag = 0.004;
  c.viscous = {2.0, 0.0};
  c.coulomb = {3.0, 0.0};
  c.smoothing_velocity = 0.01;
  ActuatorModel drives(c);
  const double effort[] = {100.0, 1e6};
  drives.begin_tick(0.0, effort);
  for (const double t : {0.0, 0.001, 0.004, 0.02}) {
    EXPECT_NEAR(drives.torque(0, t), 100.0 * (1 - std::exp(-t / 0.004)), 1e-12);
    EXPECT_NEAR(drives.torque(1, t), 28.0 * (1 - std::exp(-t / 0.004)), 1e-12);
  }
  // The next tick starts from the torque reached, not from the command.
  const double zero[] = {0.0, 0.0};
  drives.begin_tick(0.001, zero);
  EXPECT_NEAR(drives.torque(0, 0.002), 100.0 * (1 - std::exp(-0.25)) * std::exp(-0.25), 1e-12);
  // Friction: viscous plus tanh-smoothed Coulomb.
  EXPECT_NEAR(drives.friction(0, 0.5), 2.0 * 0.5 + 3.0 * std::tanh(50.0), 1e-12);
  EXPECT_NEAR(drives.friction(0, -0.005), -0.01 - 3.0 * std::tanh(0.5), 1e-12);
}

TEST(SensorModel, DelaysQuantisesAndDifferencesPositions) {
  SensorModel::Config c;
  c.channels = 1;
  c.delay_ticks = 2;
  c.quantisation = 0.01;
  c.period = 0.001;
  SensorModel sensor(c);
  const std::vector<double> zero = {0.0};
  sensor.reset(5, zero, zero);
  const std::vector<double> q = {0.1234, 0.2468, 0.3702}, qd = {0.0};
  std::vector<double> seen;
  for (double v : q) {
    sensor.sample(std::vector<double>{v}, qd);
    seen.push_back(sensor.q()[0]);
  }
  EXPECT_DOUBLE_EQ(seen[0], 0.0);  // two ticks of delay: still the initial value
  EXPECT_DOUBLE_EQ(seen[1], 0.0);
  EXPECT_NEAR(seen[2], 0.12, 1e-15);                // 0.1234 quantised to 0.01
  EXPECT_NEAR(sensor.qd()[0], 0.12 / 0.001, 1e-9);  // backward difference
}

TEST(SensorModel, NoiseIsSeededAndHasTheRequestedSpread) {
  SensorModel::Config c;
  c.channels = 1;
  c.delay_ticks = 0;
  c.noise_std = 0.001;
  auto draw = [&](std::uint64_t seed) {
    SensorModel sensor(c);
    const std::vector<double> zero = {0.0};
    sensor.reset(seed, zero, zero);
    std::vector<double> out;
    for (int k = 0; k < 20000; ++k) {
      sensor.sample(zero, zero);
      out.push_back(sensor.q()[0]);
    }
    return out;
  };
  const auto a = draw(11), b = draw(11), other = draw(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  double sum2 = 0;
  for (double v : a) sum2 += v * v;
  EXPECT_NEAR(std::sqrt(sum2 / a.size()), 0.001, 0.00003);
}

TEST(MobileManipulatorPlant, ChannelsEventsAndObservationLayout) {
  MobileManipulatorPlant plant(ur5_parameters(testing::model_path("scenarios/grab_and_go.yaml")));
  const PlantInfo& info = plant.info();
  ASSERT_EQ(info.channels.size(), 6u);
  EXPECT_EQ(info.channels[0].name, "shoulder_pan");
  EXPECT_EQ(info.channels[5].name, "wrist_3");
  EXPECT_EQ(info.channels[1].effort_limit, 150.0);
  EXPECT_EQ(info.channels[4].effort_limit, 28.0);
  EXPECT_DOUBLE_EQ(info.control_period, 0.001);
  EXPECT_DOUBLE_EQ(info.duration, 25.0);
  EXPECT_FALSE(info.events.empty());
  Observation obs;
  plant.reset(7);
  plant.observe(obs);
  ASSERT_EQ(obs.extras.size(), info.extra_names.size());
  // Controllers see the IMU only; the payload, the clearance, the true angles, the drive torques
  // and the base's world state are ground truth.
  for (const auto& name : info.extra_names) EXPECT_EQ(name.rfind("imu.", 0), 0u) << name;
  for (const char* truth : {"payload_mass", "clearance", "q_true.elbow", "qd_true.elbow",
                            "torque.elbow", "base_x", "base_ax"}) {
    EXPECT_EQ(std::find(info.extra_names.begin(), info.extra_names.end(), truth),
              info.extra_names.end())
        << truth;
  }
  std::vector<double> truth(info.truth_names.size());
  plant.observe_truth(truth);
  const auto truth_index = [&](const std::string& name) {
    return static_cast<std::size_t>(
        std::find(info.truth_names.begin(), info.truth_names.end(), name) -
        info.truth_names.begin());
  };
  EXPECT_EQ(truth.at(truth_index("payload_mass")), 3.5);
  EXPECT_GT(truth.at(truth_index("clearance")), 0.0);
  EXPECT_EQ(truth.at(truth_index("q_true.elbow")), plant.true_positions()[2]);
  // A resting IMU reads +g on z and nothing else.
  EXPECT_DOUBLE_EQ(obs.extras[extra_index(info, "imu.accel_z")], 9.80665);
  EXPECT_EQ(obs.extras[extra_index(info, "imu.accel_x")], 0.0);
  EXPECT_EQ(obs.extras[extra_index(info, "imu.gyro_z")], 0.0);
  ASSERT_EQ(obs.qdd_ref.size(), 6u);
  // At t = 0 the reference is the initial pose and the measurement is that pose, quantised.
  for (std::size_t c = 0; c < 6; ++c) {
    EXPECT_EQ(obs.q_ref[c], plant.scenario().initial_pose[c]);
    EXPECT_NEAR(obs.q[c], obs.q_ref[c], 2 * M_PI / (1 << 20));
  }
}

TEST(MobileManipulatorPlant, ScenarioPayloadAppliesUnlessTheParameterIsGiven) {
  const auto heavy = testing::model_path("scenarios/heavy_payload.yaml");
  EXPECT_EQ(MobileManipulatorPlant(ur5_parameters(heavy)).payload_mass(), 5.0);
  EXPECT_EQ(MobileManipulatorPlant(ur5_parameters(heavy, {{"payload.mass", 2.0}})).payload_mass(),
            2.0);
}

// Issue 16, item 6: payload.link "" kept the URDF's 3.5 kg payload link in the model while the
// payload_mass extra and the episode statistics reported 0 kg. Without a payload link no payload
// is reported, and payload values that would be ignored are errors.
TEST(MobileManipulatorPlant, NoPayloadLinkReportsNoPayloadAndRefusesPayloadValues) {
  const auto hold = testing::model_path("scenarios/static_hold.yaml");
  MobileManipulatorPlant plant(ur5_parameters(hold, {{"payload.link", std::string()}}));
  EXPECT_FALSE(plant.has_payload());
  const auto& names = plant.info().extra_names;
  EXPECT_EQ(std::find(names.begin(), names.end(), "payload_mass"), names.end());
  EXPECT_FALSE(plant.episode_stats().contains("payload_mass_kg"));
  // The default payload link reports its payload.
  EXPECT_TRUE(MobileManipulatorPlant(ur5_parameters(hold)).has_payload());

  const auto e = ::simtune::testing::thrown<ParameterError>(
      [&] {
        (void)MobileManipulatorPlant(
            ur5_parameters(hold, {{"payload.link", std::string()}, {"payload.mass", 2.0}}));
      },
      "");
  ASSERT_TRUE(e) << "payload.mass with no payload link was ignored";
  EXPECT_EQ(e->key(), "payload.mass");
  const auto e2 = ::simtune::testing::thrown<ParameterError>(
      [&] {
        (void)MobileManipulatorPlant(
            ur5_parameters(testing::model_path("scenarios/heavy_payload.yaml"),
                           {{"payload.link", std::string()}}));
      },
      "");
  ASSERT_TRUE(e2) << "the scenario's payload with no payload link was ignored";
  EXPECT_EQ(e2->key(), "payload.link");
  EXPECT_NE(std::string(e2->what()).find("heavy_payload.yaml"), std::string::npos) << e2->what();
}

TEST(MobileManipulatorPlant, NonFiniteEffortIsAStatusAndTheEpisodeStaysFailedUntilReset) {
  MobileManipulatorPlant plant(ur5_parameters(testing::model_path("scenarios/static_hold.yaml")));
  std::vector<double> effort(6, 0.0);
  effort[2] = std::nan("");
  const StepStatus s = plant.step(effort);
  EXPECT_EQ(s.code, StepCode::kNonFinite);
  EXPECT_STREQ(s.detail, "effort is not finite");
  effort[2] = 0;
  EXPECT_EQ(plant.step(effort).code, StepCode::kNonFinite);
  plant.reset(1);
  EXPECT_TRUE(plant.step(effort).ok());
}

TEST(MobileManipulatorPlant, RunawayJointEndsTheEpisodeWithJointLimitStatus) {
  MobileManipulatorPlant plant(
      ur5_parameters(testing::model_path("scenarios/static_hold.yaml"), {{"collision.rate", 0.0}}));
  std::vector<double> effort(6, 0.0);
  effort[5] = 28.0;  // wrist_3 spins up against 0.5 N m s/rad of viscous friction
  StepStatus s;
  int ticks = 0;
  while (s.ok() && ticks < 5000) {
    s = plant.step(effort);
    ++ticks;
  }
  EXPECT_EQ(s.code, StepCode::kJointLimit);
  EXPECT_NE(std::string(s.detail).find("wrist_3"), std::string::npos) << s.detail;
  EXPECT_GT(plant.true_positions()[5], 2 * M_PI + 0.5);
}

TEST(MobileManipulatorPlant, ContactEndsTheEpisodeWhenAskedAndIsReported) {
  // The drill hanging into the base's top plate.
  const std::string scenario = testing::write_temp_file("contact.yaml", R"(
scenario_version: 1
name: payload_in_base
duration: 1.0
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -1.9, elbow: 2.4, wrist_1: -2.07, wrist_2: -1.5708,
            wrist_3: 0.0}
)");
  MobileManipulatorPlant plant(ur5_parameters(scenario, {{"collision.stop_on_contact", true}}));
  plant.reset(1);
  const std::vector<double> zero(6, 0.0);
  StepStatus s;
  for (int k = 0; k < 20 && s.ok(); ++k) s = plant.step(zero);
  EXPECT_EQ(s.code, StepCode::kCollision);
  const auto stats = plant.episode_stats();
  EXPECT_LT(stats["min_clearance_m"].get<double>(), 0.0);
  EXPECT_EQ(stats["first_contact"]["body_a"], "mir_base");
  EXPECT_EQ(stats["first_contact"]["body_b"], "payload");
  EXPECT_EQ(stats["first_contact"]["time_s"], 0.0);
}

TEST(MobileManipulatorPlant, HoldModeKeepsTheInitialPoseAsReference) {
  MobileManipulatorPlant plant(ur5_parameters(testing::model_path("scenarios/grab_and_go.yaml"),
                                              {{"reference_mode", std::string("hold")}}));
  const std::vector<double> zero(6, 0.0);
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(plant.step(zero).ok());
  Observation obs;
  plant.observe(obs);
  for (std::size_t c = 0; c < 6; ++c) {
    EXPECT_EQ(obs.q_ref[c], plant.scenario().initial_pose[c]);
    EXPECT_EQ(obs.qd_ref[c], 0.0);
  }
  EXPECT_NEAR(obs.time, 3.0, 1e-12);
}

TEST(MobileManipulatorPlant, EpisodesAreDeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    MobileManipulatorPlant plant(
        ur5_parameters(testing::model_path("scenarios/grab_and_go.yaml"),
                       {{"sensor.noise_std", 1e-4}, {"collision.rate", 0.0}}));
    plant.reset(seed);
    Observation obs;
    std::vector<double> effort(6, 0.0);
    for (int k = 0; k < 300; ++k) {
      plant.observe(obs);
      for (std::size_t c = 0; c < 6; ++c) effort[c] = 300.0 * (obs.q_ref[c] - obs.q[c]);
      EXPECT_TRUE(plant.step(effort).ok());
    }
    plant.observe(obs);
    return obs.q;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

// A root box, an arm link without shapes and a tip sphere: the only monitored pair is root box vs
// sphere (the arm's group is adjacent to both), and the sphere also meets the floor.
// A root, an arm and a tip on two revolute joints, with collision geometry (URDF <geometry>
// contents) on the root and the tip only: the one pair the monitor checks.
std::string root_and_tip_urdf(const std::string& root_geometry, const std::string& tip_geometry) {
  const std::string inertial =
      R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)";
  return R"(<?xml version="1.0"?>
<robot name="root_and_tip">
  <link name="root">)" +
         inertial + "<collision><geometry>" + root_geometry + R"(</geometry></collision>
  </link>
  <joint name="a" type="revolute"><parent link="root"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <link name="arm">)" +
         inertial + R"(</link>
  <joint name="b" type="revolute"><parent link="arm"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <link name="tip">)" +
         inertial + "<collision><geometry>" + tip_geometry + R"(</geometry></collision>
  </link>
</robot>
)";
}

TEST(CollisionMonitor, ClearanceIsTheExactGapAndANonFinitePoseHasNone) {
  const RobotDescription robot = load_robot_description(testing::write_temp_file(
      "box_and_sphere.urdf",
      root_and_tip_urdf(R"(<box size="0.2 0.2 0.2"/>)", R"(<sphere radius="0.1"/>)")));
  CollisionMonitor monitor(robot);
  ASSERT_EQ(monitor.pair_count(), 1u);
  std::vector<Eigen::Isometry3d> poses(robot.links.size(), Eigen::Isometry3d::Identity());
  std::size_t tip = 0;
  for (std::size_t i = 0; i < robot.links.size(); ++i)
    if (robot.links[i].name == "tip") tip = i;
  // Box half-width 0.1 at the origin, sphere r 0.1 at z 0.5: 0.3 m apart; the floor is 0.4 m
  // below the sphere. FCL's GJK stops at its own tolerance (measured 4.6e-7 m here).
  constexpr double kGjkTolerance = 1e-6;
  poses[tip].translation() = Eigen::Vector3d(0, 0, 0.5);
  EXPECT_NEAR(monitor.check(0.0, poses), 0.3, kGjkTolerance);
  // A diverged state (NaN pose) reaches FCL nowhere: its GJK would abort the process.
  poses[tip].translation() = Eigen::Vector3d(0, std::nan(""), 0.5);
  EXPECT_TRUE(std::isnan(monitor.check(0.01, poses)));
  EXPECT_NEAR(monitor.min_clearance(), 0.3, kGjkTolerance);
  EXPECT_FALSE(monitor.in_contact());
  // Sphere sunk 0.05 m into the floor, 0.35 m from the box: contact with the floor, named.
  poses[tip].translation() = Eigen::Vector3d(0.5, 0, 0.05);
  EXPECT_NEAR(monitor.check(0.02, poses), -0.05, 1e-9);
  EXPECT_TRUE(monitor.in_contact());
  EXPECT_EQ(monitor.first_contact_a(), "tip");
  EXPECT_EQ(monitor.first_contact_b(), "floor");
  EXPECT_DOUBLE_EQ(monitor.first_contact_time(), 0.02);
}

Eigen::Isometry3d pose_of(const double (&m)[12]) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) x.linear()(r, c) = m[4 * r + c];
    x.translation()(r) = m[4 * r + 3];
  }
  return x;
}

// Two overlapping, nearly coaxial cylinders (the poses of a URDF found by the fuzzer, printed by
// FCL): FCL 0.7's signed distance throws std::logic_error ("Cannot compute face normal for a
// degenerate (zero-area) triangle") in its penetration step for them.
TEST(CollisionMonitor, ShapesFclCannotMeasureAreInContactNotAnError) {
  const RobotDescription robot = load_robot_description(testing::write_temp_file(
      "two_cylinders.urdf", root_and_tip_urdf(R"(<cylinder radius="0.0375" length="0.08"/>)",
                                              R"(<cylinder radius="0.0375" length="0.0345"/>)")));
  CollisionMonitor monitor(robot);
  ASSERT_EQ(monitor.pair_count(), 1u);
  std::vector<Eigen::Isometry3d> poses(robot.links.size(), Eigen::Isometry3d::Identity());
  std::size_t root = 0, tip = 0;
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    if (robot.links[i].name == "root") root = i;
    if (robot.links[i].name == "tip") tip = i;
  }
  // Both axes along world y, 1.5e-6 rad apart; lengths 0.08 and 0.0345 around y = 0.18915 and
  // 0.1919: they overlap over 0.0345 m.
  const double first[12] = {-0.99999999999886379776,
                            1.5074848740644904896e-06,
                            6.8033220447551208776e-11,
                            1.0322499999811656224,
                            6.8033220447139182358e-11,
                            -3.2460365568335733793e-16,
                            1.0,
                            0.18914999994439987696,
                            1.5074848740644904896e-06,
                            0.99999999999886379776,
                            2.2204460492503130808e-16,
                            0.44115377333487315603};
  const double second[12] = {-0.99999999999934685579,
                             1.1430057460698694083e-06,
                             6.8033220447551208776e-11,
                             1.032249999981352806,
                             6.8033220447252971391e-11,
                             -2.9980696682007530143e-16,
                             1.0,
                             0.1918999999443998794,
                             1.1430057460698694083e-06,
                             0.99999999999934685579,
                             2.2204460492503130808e-16,
                             0.44115377333487315603};
  poses[root] = pose_of(first);
  poses[tip] = pose_of(second);
  EXPECT_EQ(monitor.check(0.5, poses), 0.0);
  EXPECT_TRUE(monitor.in_contact());
  EXPECT_EQ(monitor.first_contact_a(), "root");
  EXPECT_EQ(monitor.first_contact_b(), "tip");
  EXPECT_DOUBLE_EQ(monitor.first_contact_time(), 0.5);
}

}  // namespace
}  // namespace simtune::mobile_manipulator

namespace simtune::mobile_manipulator {
namespace {

// The base IMU measures the base origin's acceleration in the base frame (x along the heading),
// the yaw rate and the yaw acceleration of the scenario's base, delayed by imu.delay_ticks, plus
// its bias; the reference acceleration is the move profile's second derivative.
TEST(MobileManipulatorPlant, ImuMeasuresTheBaseMotionInTheBaseFrameWithItsDelayAndBias) {
  MobileManipulatorPlant plant(
      ur5_parameters(testing::model_path("scenarios/grab_and_go.yaml"),
                     {{"imu.delay_ticks", std::int64_t{2}},
                      {"imu.accel_bias", std::vector<double>{0.1, 0.0, 0.0}},
                      {"imu.angular_acceleration", std::string("channel")}}));
  const PlantInfo& info = plant.info();
  plant.reset(3);
  Observation obs;
  const std::vector<double> hold(6, 0.0);
  double worst_accel = 0, worst_yaw = 0, worst_qdd = 0, largest_accel = 0, largest_qdd = 0;
  for (int k = 0; k < 14000; ++k) {  // through the start, the stop (9 s) and the turn (11 s)
    plant.observe(obs);
    const double t = obs.time;
    if (k >= 2) {
      const BaseKinematics b = plant.scenario().base.at(t - 0.002);
      const double c = std::cos(b.pose.yaw), s = std::sin(b.pose.yaw);
      const double ax = c * b.ax + s * b.ay, ay = -s * b.ax + c * b.ay;
      worst_accel =
          std::max({worst_accel, std::abs(obs.extras[extra_index(info, "imu.accel_x")] - 0.1 - ax),
                    std::abs(obs.extras[extra_index(info, "imu.accel_y")] - ay)});
      worst_yaw = std::max(
          {worst_yaw, std::abs(obs.extras[extra_index(info, "imu.gyro_z")] - b.yaw_rate),
           std::abs(obs.extras[extra_index(info, "imu.angular_accel_z")] - b.yaw_acceleration)});
      largest_accel = std::max(largest_accel, std::abs(ax));
    }
    // qdd_ref is the derivative of qd_ref (central difference of the move profile).
    double p0 = 0, v0 = 0, p1 = 0, v1 = 0;
    plant.scenario().joints[2].at(t - 1e-6, p0, v0);
    plant.scenario().joints[2].at(t + 1e-6, p1, v1);
    worst_qdd = std::max(worst_qdd, std::abs(obs.qdd_ref[2] - (v1 - v0) / 2e-6));
    largest_qdd = std::max(largest_qdd, std::abs(obs.qdd_ref[2]));
    // Effort: hold the arm loosely; the IMU does not depend on the arm.
    std::vector<double> effort(6);
    for (std::size_t j = 0; j < 6; ++j)
      effort[j] = 300.0 * (obs.q_ref[j] - obs.q[j]) - 20 * obs.qd[j];
    if (!plant.step(effort).ok()) break;
  }
  EXPECT_LT(worst_accel, 1e-12);
  EXPECT_LT(worst_yaw, 1e-12);
  EXPECT_GT(largest_accel, 1.0);  // the stop is in the window
  EXPECT_LT(worst_qdd, 1e-3);
  EXPECT_GT(largest_qdd, 0.1);
}

}  // namespace
}  // namespace simtune::mobile_manipulator
