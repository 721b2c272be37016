// Scenario files: bad input is rejected with file:line, the key and what is allowed; the base
// trajectory is jerk-limited and self-consistent; events come from the segments.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_description.hpp"
#include "scenario.hpp"
#include "simtune/error.hpp"
#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

std::vector<ChannelInfo> two_joints() {
  ChannelInfo a;
  a.name = "shoulder_pan";
  a.effort_limit = 150;
  a.position_min = -6.28;
  a.position_max = 6.28;
  a.velocity_limit = 3.14;
  ChannelInfo b = a;
  b.name = "elbow";
  b.position_min = -3.14;
  b.position_max = 3.14;
  return {a, b};
}

// The channels of the shipped robot, as the plant builds them.
std::vector<ChannelInfo> ur5_joints() {
  const auto robot = load_robot_description(testing::model_path("robots/mir100_ur5_bh282.urdf"));
  std::vector<ChannelInfo> out;
  for (int j : robot.actuated_joints) {
    ChannelInfo c;
    c.name = robot.joints[j].name;
    c.position_min = robot.joints[j].lower;
    c.position_max = robot.joints[j].upper;
    c.velocity_limit = robot.joints[j].velocity;
    c.effort_limit = robot.joints[j].effort;
    out.push_back(c);
  }
  return out;
}

// Loads `text` and returns the diagnostics it raised (empty if it loaded).
std::vector<Diagnostic> problems_of(const std::string& text) {
  const std::string path = testing::write_temp_file("scenario_under_test.yaml", text);
  try {
    (void)load_scenario(path, two_joints());
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

bool has_problem(const std::vector<Diagnostic>& problems, const std::string& key, int line,
                 const std::string& words) {
  for (const auto& d : problems) {
    if (d.key_path == key && d.mark.line == line && d.message.find(words) != std::string::npos &&
        d.mark.file.find("scenario_under_test.yaml") != std::string::npos) {
      return true;
    }
  }
  return false;
}

std::string dump(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const auto& d : problems) out += d.str() + "\n";
  return out;
}

TEST(ScenarioFile, RejectsNonMonotonicMoveTimesWithLineAndKey) {
  const auto p = problems_of(R"(scenario_version: 1
name: bad_times
duration: 10
joints:
  moves:
    - {time: 5.0, duration: 1.0, target: {elbow: 1.0}}
    - {time: 2.0, duration: 1.0, target: {shoulder_pan: 0.5}}
)");
  EXPECT_TRUE(has_problem(p, "joints.moves[1].time", 7, "must not decrease")) << dump(p);
}

// Issue 16, item 15: a move after the scenario's end was accepted silently.
TEST(ScenarioFile, RejectsAMoveThatEndsAfterTheScenario) {
  const auto p = problems_of(R"(scenario_version: 1
name: late_move
duration: 10
joints:
  moves:
    - {time: 2.0, duration: 1.0, target: {elbow: 1.0}}
    - {time: 9.5, duration: 1.0, target: {shoulder_pan: 0.5}}
    - {time: 12.0, shape: step, target: {wrist_1: 0.5}}
)");
  EXPECT_TRUE(has_problem(p, "joints.moves[1].time", 7, "after the scenario's end")) << dump(p);
  EXPECT_TRUE(has_problem(p, "joints.moves[2].time", 8, "ends at 12 s")) << dump(p);
  EXPECT_FALSE(has_problem(p, "joints.moves[0].time", 6, "after the scenario's end")) << dump(p);
}

// Issue 23, item 12: a refused value gave follow-on errors that quoted a stand-in for it (a
// `duration: 1e9` reported as "the scenario's duration 0 s", a negative segment as 0 s).
TEST(ScenarioFile, ARefusedValueHasItsOwnErrorAndNoFollowOnQuotingAStandIn) {
  const auto p = problems_of(R"(scenario_version: 1
name: refused
duration: 1e9
base:
  segments:
    - {type: hold, duration: 2.0}
    - {type: hold, duration: -3.0}
    - {type: hold, duration: 2.0}
joints:
  moves:
    - {time: 2.0, duration: -1.0, target: {elbow: 1.0}}
    - {time: 4.0, duration: 1.0, target: {elbow: 0.5}}
events:
  - {time: 5.0, label: mark}
)");
  EXPECT_TRUE(has_problem(p, "duration", 3, "1e+09")) << dump(p);
  EXPECT_TRUE(has_problem(p, "base.segments[1].duration", 7, "-3")) << dump(p);
  EXPECT_TRUE(has_problem(p, "joints.moves[0].duration", 11, "-1")) << dump(p);
  for (const auto& d : p) {
    EXPECT_EQ(d.message.find(" 0 s"), std::string::npos) << d.str();
    EXPECT_EQ(d.message.find("needs a duration > 0 s"), std::string::npos) << d.str();
    EXPECT_EQ(d.message.find("after the scenario's end"), std::string::npos) << d.str();
  }
  EXPECT_EQ(p.size(), 3u) << dump(p);
}

TEST(ScenarioFile, RejectsUnknownSegmentTypeNamingTheAllowedOnes) {
  const auto p = problems_of(R"(scenario_version: 1
name: bad_type
duration: 10
base:
  segments:
    - {type: hold, duration: 1.0}
    - {type: jump, duration: 1.0}
)");
  EXPECT_TRUE(has_problem(p, "base.segments[1].type", 7, "unknown segment type 'jump'")) << dump(p);
  EXPECT_TRUE(has_problem(p, "base.segments[1].type", 7, "hold, accelerate, cruise, stop, turn"))
      << dump(p);
}

TEST(ScenarioFile, RejectsJerkAndSpeedBeyondTheStatedLimits) {
  const auto p = problems_of(R"(scenario_version: 1
name: too_wild
duration: 10
limits: {base_speed: 1.0, base_jerk: 100.0}
base:
  ramp: 0.01
  segments:
    - {type: accelerate, duration: 2.0, acceleration: 1.5}
)");
  // 1.5 m/s^2 over 10 ms ramps is 150 m/s^3; after 2 s the base would run at 2.985 m/s.
  EXPECT_TRUE(has_problem(p, "base.segments[0]", 8, "jerk 150")) << dump(p);
  EXPECT_TRUE(has_problem(p, "base.segments[0].duration", 8, "speed reaches 2.985")) << dump(p);
}

TEST(ScenarioFile, RejectsUnknownKeysTurnsWhileMovingAndJointSpeedBeyondLimit) {
  const auto p = problems_of(R"(scenario_version: 1
name: several
duration: 10
colour: red
base:
  segments:
    - {type: accelerate, duration: 1.0, acceleration: 0.5}
    - {type: turn, duration: 2.0, angle: 1.0}
joints:
  moves:
    - {time: 0.0, duration: 0.5, target: {elbow: 3.0}}
)");
  EXPECT_TRUE(has_problem(p, "colour", 4, "unknown key 'colour'")) << dump(p);
  EXPECT_TRUE(has_problem(p, "base.segments[1].type", 8, "needs the base at rest")) << dump(p);
  // Minimum jerk peak speed: 1.875 * 3.0 / 0.5 = 11.25 rad/s > 3.14 rad/s.
  EXPECT_TRUE(has_problem(p, "joints.moves[0].target.elbow", 11, "11.25")) << dump(p);
  EXPECT_EQ(p.size(), 3u) << dump(p);
}

// Read through the core's input reading: duplicate keys name both lines, and a device is refused
// unread (/dev/zero would otherwise grow memory without end).
TEST(ScenarioFile, DuplicateKeysAndNonRegularFilesAreErrors) {
  const auto problems = problems_of("scenario_version: 1\nname: a\nduration: 1.0\nname: b\n");
  EXPECT_TRUE(has_problem(problems, "name", 4, "given twice in one map: first at line 2"))
      << dump(problems);
  try {
    (void)load_scenario("/dev/zero", two_joints());
    ADD_FAILURE() << "/dev/zero was read as a scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the scenario file is a character device"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioFile, ShippedScenariosLoadAndGrabAndGoHasTheStudyEvents) {
  for (const char* name : {"grab_and_go", "no_base_motion", "hard_stop", "fast_turn",
                           "heavy_payload", "light_payload", "static_hold"}) {
    const auto path = testing::model_path(std::string("scenarios/") + name + ".yaml");
    EXPECT_NO_THROW((void)load_scenario(path, ur5_joints())) << name;
  }
  const Scenario s = load_scenario(testing::model_path("scenarios/grab_and_go.yaml"), ur5_joints());
  EXPECT_DOUBLE_EQ(s.duration, 25.0);
  auto time_of = [&](const std::string& label) {
    for (const auto& e : s.events) {
      if (e.label == label) return e.time;
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(time_of("base_start"), 2.0);
  EXPECT_DOUBLE_EQ(time_of("base_stop"), 9.0);
  EXPECT_DOUBLE_EQ(time_of("turn_start"), 11.0);
  EXPECT_NEAR(time_of("turn_end"), 13.2, 1e-12);
  // After the turn the base has yawed by the requested angle and is at rest.
  const BaseKinematics after = s.base.at(13.5);
  EXPECT_NEAR(after.pose.yaw, 1.5708, 1e-12);
  EXPECT_NEAR(after.yaw_rate, 0.0, 1e-12);
  EXPECT_NEAR(after.vx, 0.0, 1e-12);
}

TEST(BaseTrajectory, IsJerkLimitedAndItsDerivativesAreConsistent) {
  const Scenario s = load_scenario(testing::model_path("scenarios/grab_and_go.yaml"), ur5_joints());
  const double h = 1e-6;
  double max_jerk = 0;
  for (double t = 0.0005; t < 25.0; t += 0.00731) {
    const BaseKinematics a = s.base.at(t - h), b = s.base.at(t), c = s.base.at(t + h);
    // Central differences of position give the velocity, of velocity the acceleration.
    EXPECT_NEAR((c.pose.x - a.pose.x) / (2 * h), b.vx, 1e-6) << "t = " << t;
    EXPECT_NEAR((c.pose.y - a.pose.y) / (2 * h), b.vy, 1e-6) << "t = " << t;
    EXPECT_NEAR((c.pose.yaw - a.pose.yaw) / (2 * h), b.yaw_rate, 1e-6) << "t = " << t;
    EXPECT_NEAR((c.vx - a.vx) / (2 * h), b.ax, 1e-4) << "t = " << t;
    EXPECT_NEAR((c.yaw_rate - a.yaw_rate) / (2 * h), b.yaw_acceleration, 1e-4) << "t = " << t;
    max_jerk = std::max(max_jerk, std::abs(c.ax - a.ax) / (2 * h));
    EXPECT_LE(std::hypot(b.vx, b.vy), 1.0 + 1e-12);
  }
  // The steepest acceleration change (the abrupt stop, 1.84 m/s^2 in 10 ms) bounds the jerk.
  EXPECT_LT(max_jerk, 190.0);
  // The first drive: 0.4 m/s^2 for 2 s with 10 ms ramps ends at 0.4 * 1.99 m/s.
  EXPECT_NEAR(s.base.at(4.5).vx, 0.4 * 1.99, 1e-12);
}

TEST(JointReference, MinimumJerkMoveHasTheKnownProfile) {
  const JointReference r(1.0, {{2.0, 4.0, 1.0, 3.0, MoveShape::kMinimumJerk}});
  double q = 0, qd = 0;
  r.at(1.0, q, qd);
  EXPECT_EQ(q, 1.0);
  r.at(4.0, q, qd);  // halfway: position halfway, speed 1.875 * delta / T
  EXPECT_NEAR(q, 2.0, 1e-15);
  EXPECT_NEAR(qd, 1.875 * 2.0 / 4.0, 1e-14);
  r.at(7.0, q, qd);
  EXPECT_EQ(q, 3.0);
  EXPECT_EQ(qd, 0.0);
}

}  // namespace
}  // namespace simtune::mobile_manipulator
