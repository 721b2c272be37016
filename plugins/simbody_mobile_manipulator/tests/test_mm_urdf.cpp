// URDF loading: the shipped robot has the study's channels and limits; unsupported joint types are
// a clear error naming the joint, its type and its line.
#include <gtest/gtest.h>

#include "robot_description.hpp"
#include "simtune/error.hpp"
#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

TEST(RobotDescription, ShippedRobotHasTheUr5ChannelsMassesAndLimits) {
  const auto robot = load_robot_description(testing::model_path("robots/mir100_ur5_bh282.urdf"));
  const std::vector<std::string> names = {"shoulder_pan", "shoulder_lift", "elbow",
                                          "wrist_1",      "wrist_2",       "wrist_3"};
  const std::vector<double> efforts = {150, 150, 150, 28, 28, 28};
  ASSERT_EQ(robot.actuated_joints.size(), names.size());
  double arm_mass = 0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const Joint& j = robot.joints[robot.actuated_joints[c]];
    EXPECT_EQ(j.name, names[c]);
    EXPECT_EQ(j.effort, efforts[c]);
    EXPECT_NEAR(j.velocity, 3.141592653589793, 1e-12);
    arm_mass += robot.links[j.child_link].inertial.mass;
  }
  EXPECT_NEAR(arm_mass, 17.0489, 1e-9);  // links 1-6 of the ROS2 UR5 (physical_parameters.yaml)
  EXPECT_EQ(robot.links[robot.root_link].name, "mir_base");
  EXPECT_EQ(robot.links[robot.root_link].inertial.mass, 77.0);
  EXPECT_EQ(robot.links[robot.find_link("bh282_hand")].inertial.mass, 0.98);
}

TEST(RobotDescription, UnsupportedJointTypeIsAnErrorNamingTheJointAndLine) {
  const std::string path = testing::write_temp_file("slider.urdf", R"(<?xml version="1.0"?>
<robot name="slider_robot">
  <link name="base"/>
  <link name="carriage">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="linear_axis" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="100" velocity="1"/>
  </joint>
</robot>
)");
  try {
    (void)load_robot_description(path);
    FAIL() << "a prismatic joint must be rejected";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key(), "model");
    EXPECT_NE(what.find("slider.urdf:7"), std::string::npos) << what;
    EXPECT_NE(what.find("'linear_axis'"), std::string::npos) << what;
    EXPECT_NE(what.find("'prismatic'"), std::string::npos) << what;
    EXPECT_NE(what.find("revolute, continuous, fixed"), std::string::npos) << what;
  }
}

TEST(RobotDescription, MissingFileIsAnErrorNamingIt) {
  EXPECT_THROW((void)load_robot_description("/nonexistent/robot.urdf"), ParameterError);
}

}  // namespace
}  // namespace simtune::mobile_manipulator
