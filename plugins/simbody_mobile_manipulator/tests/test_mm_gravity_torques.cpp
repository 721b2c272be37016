// Gravity torques from Simbody's inverse dynamics agree with an independent recursive
// Newton-Euler computation written here, from the same URDF file read directly with urdfdom.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kPayloadMass = 3.5;
const Eigen::Vector3d kPayloadCom(0.0, 0.0, 0.12);  // the plugin's default payload.com

Eigen::Isometry3d pose_of(const urdf::Pose& p) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  x.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return x;
}

// Static recursive Newton-Euler (q' = q'' = 0): a forward pass for the link frames, a backward
// pass for the force and moment each link's parent joint transmits. Returns, per revolute joint
// name, the torque that holds the arm still against gravity.
std::map<std::string, double> newton_euler_holding_torques(const urdf::ModelInterface& model,
                                                           const std::map<std::string, double>& q) {
  struct Frame {
    std::string link;
    Eigen::Isometry3d pose;
    Eigen::Vector3d axis;  // world axis of the parent joint (zero for fixed joints and the root)
    std::string joint;
    int parent = -1;
  };
  std::vector<Frame> frames;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&, int)> forward =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose, int parent) {
        const int me = static_cast<int>(frames.size());
        frames.push_back({link->name, pose, Eigen::Vector3d::Zero(), "", parent});
        for (const auto& j : link->child_joints) {
          Eigen::Isometry3d child = pose * pose_of(j->parent_to_joint_origin_transform);
          Eigen::Vector3d axis = Eigen::Vector3d::Zero();
          if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
            const Eigen::Vector3d local = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
            child = child * Eigen::AngleAxisd(q.at(j->name), local.normalized());
            axis = child.linear() * local.normalized();
          }
          const std::size_t index = frames.size();
          forward(model.getLink(j->child_link_name), child, me);
          frames[index].axis = axis;
          frames[index].joint = axis.isZero() ? "" : j->name;
        }
      };
  forward(model.getRoot(), Eigen::Isometry3d::Identity(), -1);

  const Eigen::Vector3d g(0, 0, -kGravity);
  std::vector<Eigen::Vector3d> force(frames.size(), Eigen::Vector3d::Zero());   // on the link
  std::vector<Eigen::Vector3d> moment(frames.size(), Eigen::Vector3d::Zero());  // about origin
  std::map<std::string, double> tau;
  for (int i = static_cast<int>(frames.size()) - 1; i >= 0; --i) {
    const auto link = model.getLink(frames[i].link);
    double m = 0;
    Eigen::Vector3d com_local = Eigen::Vector3d::Zero();
    if (link->name == "payload") {
      m = kPayloadMass;
      com_local = kPayloadCom;
    } else if (link->inertial) {
      m = link->inertial->mass;
      com_local = pose_of(link->inertial->origin).translation();
    }
    const Eigen::Vector3d origin = frames[i].pose.translation();
    const Eigen::Vector3d com = frames[i].pose * com_local;
    // The joint must supply -m g plus what the children need.
    force[i] += -m * g;
    moment[i] += (com - origin).cross(-m * g);
    if (!frames[i].joint.empty()) tau[frames[i].joint] = frames[i].axis.dot(moment[i]);
    const int p = frames[i].parent;
    if (p >= 0) {
      force[p] += force[i];
      moment[p] += moment[i] + (origin - frames[p].pose.translation()).cross(force[i]);
    }
  }
  return tau;
}

void expect_agreement(const std::string& fixed_joints) {
  const std::string urdf_file = testing::model_path("robots/mir100_ur5_bh282.urdf");
  const auto params =
      testing::plant_parameters({{"model", urdf_file},
                                 {"scenario", testing::model_path("scenarios/static_hold.yaml")},
                                 {"payload.mass", kPayloadMass},
                                 {"fixed_joints", fixed_joints}});
  MobileManipulatorPlant plant(params);
  std::ifstream in(urdf_file);
  std::stringstream text;
  text << in.rdbuf();
  const auto model = urdf::parseURDF(text.str());
  ASSERT_TRUE(model);

  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  const auto& channels = plant.info().channels;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(channels.size());
    std::map<std::string, double> by_name;
    for (std::size_t c = 0; c < q.size(); ++c) by_name[channels[c].name] = q[c] = angle(rng);
    const std::vector<double> simbody = plant.simulation().holding_torques(q);
    const auto reference = newton_euler_holding_torques(*model, by_name);
    double scale = 0, worst = 0;
    for (std::size_t c = 0; c < q.size(); ++c) {
      scale = std::max(scale, std::abs(reference.at(channels[c].name)));
      worst = std::max(worst, std::abs(simbody[c] - reference.at(channels[c].name)));
    }
    ASSERT_GT(scale, 1.0);
    EXPECT_LT(worst, 1e-9 * scale) << "configuration " << trial << " (" << fixed_joints << ")";
  }
}

TEST(MobileManipulatorGravity, HoldingTorquesMatchNewtonEulerWithMergedFixedLinks) {
  expect_agreement("merge");
}

TEST(MobileManipulatorGravity, HoldingTorquesMatchNewtonEulerWithWeldedFixedLinks) {
  expect_agreement("weld");
}

}  // namespace
}  // namespace simtune::mobile_manipulator
