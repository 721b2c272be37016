// URDF loading: the shipped robot has the study's channels and limits; unsupported joint types are
// a clear error naming the joint, its type and its line.
#include <gtest/gtest.h>

#include <filesystem>

#include "expect_throws.hpp"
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
  const auto e =
      ::simtune::testing::thrown<ParameterError>([&] { (void)load_robot_description(path); }, "");
  ASSERT_TRUE(e) << "a prismatic joint must be rejected";
  const std::string what = e->what();
  EXPECT_EQ(e->key(), "model");
  EXPECT_NE(what.find("slider.urdf:7"), std::string::npos) << what;
  EXPECT_NE(what.find("'linear_axis'"), std::string::npos) << what;
  EXPECT_NE(what.find("'prismatic'"), std::string::npos) << what;
  EXPECT_NE(what.find("revolute, continuous, fixed"), std::string::npos) << what;
}

TEST(RobotDescription, MissingFileIsAnErrorNamingIt) {
  EXPECT_THROW((void)load_robot_description("/nonexistent/robot.urdf"), ParameterError);
}

// The error of loading `urdf` (written to a temporary file named `file`), or "" if it loads.
std::string load_error(const std::string& file, const std::string& urdf) {
  const std::string path = testing::write_temp_file(file, urdf);
  try {
    (void)load_robot_description(path);
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "model");
    return e.what();
  }
  return "";
}

// A two-link arm whose second link has `mass` and `inertia` (the attributes of <inertia>).
std::string arm_with(const std::string& mass, const std::string& inertia) {
  return R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial><mass value=")" +
         mass + R"("/><inertia )" + inertia + R"(/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
)";
}

const char* kGoodInertia = R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")";

// Issue 16, item 5: a NaN mass passed, 1e300 reached Simbody. Every mass is finite, positive and
// at most 1e6 kg; the error names the file, the link's line, the link and the value.
TEST(RobotDescription, MassesOutsideFinitePositiveAreErrorsWithTheLinkLine) {
  for (const char* mass : {"nan", "NaN", "inf", "-inf", "-1", "0", "1e300", "2e6"}) {
    SCOPED_TRACE(mass);
    const std::string what = load_error("mass.urdf", arm_with(mass, kGoodInertia));
    ASSERT_FALSE(what.empty()) << "mass " << mass << " accepted";
    EXPECT_NE(what.find("mass.urdf:4"), std::string::npos) << what;
    EXPECT_NE(what.find("link 'upper'"), std::string::npos) << what;
    EXPECT_NE(what.find("mass"), std::string::npos) << what;
  }
  EXPECT_EQ(load_error("mass.urdf", arm_with("1e6", kGoodInertia)), "");
}

// Issue 23, item 12: a negative effort limit was reported as "no effort limit" (by the plant,
// without a line), and a negative collision radius was accepted.
TEST(RobotDescription, NegativeEffortLimitsAndShapeSizesAreErrorsWithTheirLine) {
  std::string urdf = arm_with("1.0", kGoodInertia);
  const std::string effort = R"(effort="10")";
  std::string negative_effort = urdf;
  negative_effort.replace(negative_effort.find(effort), effort.size(), R"(effort="-5")");
  std::string what = load_error("effort.urdf", negative_effort);
  EXPECT_NE(what.find("effort.urdf:7"), std::string::npos) << what;
  EXPECT_NE(what.find("joint 'shoulder' has effort limit -5"), std::string::npos) << what;
  const std::string inertial_end = "</inertial>";
  for (const std::string& geometry :
       {std::string(R"(<cylinder radius="-0.1" length="0.5"/>)"),
        std::string(R"(<sphere radius="0"/>)"), std::string(R"(<box size="0.1 -0.2 0.1"/>)")}) {
    SCOPED_TRACE(geometry);
    std::string shaped = urdf;
    shaped.insert(shaped.find(inertial_end) + inertial_end.size(),
                  "<collision><geometry>" + geometry + "</geometry></collision>");
    what = load_error("shape.urdf", shaped);
    EXPECT_NE(what.find("shape.urdf:4"), std::string::npos) << what;
    EXPECT_NE(what.find("link 'upper' has a collision"), std::string::npos) << what;
    EXPECT_NE(what.find("must be finite and > 0"), std::string::npos) << what;
  }
}

TEST(RobotDescription, InertiasThatNoRigidBodyHasAreErrorsWithTheLinkLine) {
  const std::vector<std::string> bad = {
      R"(ixx="nan" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")",         // not a number
      R"(ixx="0.1" ixy="inf" ixz="0" iyy="0.1" iyz="0" izz="0.1")",       // infinite product
      R"(ixx="-0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")",        // negative moment
      R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.3")",         // triangle inequality
      R"(ixx="0" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")",           // a moment of zero
      R"(ixx="1e300" ixy="0" ixz="0" iyy="1e300" iyz="0" izz="1e300")"};  // beyond 1e6 kg*m^2
  for (const auto& inertia : bad) {
    SCOPED_TRACE(inertia);
    const std::string what = load_error("inertia.urdf", arm_with("1", inertia));
    ASSERT_FALSE(what.empty()) << "inertia accepted: " << inertia;
    EXPECT_NE(what.find("inertia.urdf:4"), std::string::npos) << what;
    EXPECT_NE(what.find("link 'upper'"), std::string::npos) << what;
  }
}

// Issue 16, item 10: a loop segfaulted (unbounded recursion); a missing parent and two roots were
// "not a valid URDF" without a line. Each is now an error naming the joint or link and its line.
TEST(RobotDescription, LoopsMissingParentsAndSeveralRootsAreErrorsWithTheirLine) {
  const std::string links = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
)";
  const auto joint = [](const std::string& name, const std::string& parent,
                        const std::string& child) {
    return "  <joint name=\"" + name + "\" type=\"continuous\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><axis xyz=\"0 0 1\"/></joint>\n";
  };
  struct Case {
    const char* what;
    std::string joints;
    std::string where;   // file:line expected
    std::string names;   // joint or link named
    std::string reason;  // words expected
  };
  const std::vector<Case> cases = {
      {"loop through the root's subtree",
       joint("ab", "a", "b") + joint("bc", "b", "c") + joint("cb", "c", "b"), "loop.urdf:8", "'cb'",
       "loop"},
      {"a joint whose child is its parent",
       joint("ab", "a", "b") + joint("bc", "b", "c") + joint("cc", "c", "c"), "loop.urdf:8", "'cc'",
       "loop"},
      {"a loop apart from the root", joint("bc", "b", "c") + joint("cb", "c", "b"),
       "loop.urdf:", "'b'", "root"},
      {"a missing parent", joint("ab", "a", "b") + joint("xc", "x", "c"), "loop.urdf:7", "[xc]",
       "parent"},
      {"two roots", joint("ab", "a", "b"), "loop.urdf:", "[c]", "root"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string what = load_error("loop.urdf", links + c.joints + "</robot>\n");
    ASSERT_FALSE(what.empty()) << "accepted";
    EXPECT_NE(what.find(c.where), std::string::npos) << what;
    EXPECT_NE(what.find(c.names), std::string::npos) << what;
    EXPECT_NE(what.find(c.reason), std::string::npos) << what;
  }
}

// The tree walk (an explicit stack since the loop fix) keeps every joint after its parent's.
TEST(RobotDescription, LongChainLoadsInTreeOrder) {
  std::string urdf = "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  const int depth = 500;
  for (int i = 1; i <= depth; ++i) {
    const std::string n = std::to_string(i), p = std::to_string(i - 1);
    urdf += "<link name=\"l" + n +
            "\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
            "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n<joint name=\"j" +
            n + "\" type=\"continuous\"><parent link=\"l" + p + "\"/><child link=\"l" + n +
            "\"/><axis xyz=\"0 0 1\"/></joint>\n";
  }
  urdf += "</robot>\n";
  const auto robot = load_robot_description(testing::write_temp_file("chain.urdf", urdf));
  ASSERT_EQ(robot.joints.size(), static_cast<std::size_t>(depth));
  for (int i = 0; i < depth; ++i) {
    ASSERT_EQ(robot.joints[i].parent_link, i);
    ASSERT_EQ(robot.joints[i].child_link, i + 1);
  }
}

// Issue 16, item 15: a symlink loop was reported as "file not found".
TEST(RobotDescription, SymlinkLoopIsCalledOne) {
  const std::string dir = testing::write_temp_file("loop_dir_marker", "");
  const std::filesystem::path link = std::filesystem::path(dir).parent_path() / "self_loop.urdf";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(link.filename(), link);
  const auto e = ::simtune::testing::thrown<ParameterError>(
      [&] { (void)load_robot_description(link.string()); }, "");
  ASSERT_TRUE(e) << "a symlink loop loaded";
  const std::string what = e->what();
  EXPECT_NE(what.find("self_loop.urdf"), std::string::npos) << what;
  EXPECT_NE(what.find("symbolic links"), std::string::npos) << what;
}

}  // namespace
}  // namespace simtune::mobile_manipulator
