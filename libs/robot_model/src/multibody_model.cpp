#include "multibody_model.hpp"

#include "simtune/error.hpp"

namespace simtune::mobile_manipulator {
namespace {

SimTK::Mat33 to_simbody(const Eigen::Matrix3d& m) {
  SimTK::Mat33 out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  }
  return out;
}

// Mass properties of several rigidly joined links about the group's frame origin.
struct MassAccumulator {
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_origin = Eigen::Matrix3d::Zero();
  void add(const Inertial& in, const Eigen::Isometry3d& link_in_group) {
    const Eigen::Matrix3d r = link_in_group.linear();
    const Eigen::Vector3d c = link_in_group * in.com;
    mass += in.mass;
    first_moment += in.mass * c;
    inertia_about_origin +=
        r * in.inertia_about_com * r.transpose() +
        in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  void add_about_origin(const Eigen::Matrix3d& inertia) { inertia_about_origin += inertia; }
};

}  // namespace

SimTK::Transform to_simbody(const Eigen::Isometry3d& x) {
  // Eigen's rotation is orthonormal to round-off, so Simbody's "trusted" constructor applies.
  const SimTK::Rotation r(to_simbody(Eigen::Matrix3d(x.linear())), true);
  return SimTK::Transform(
      r, SimTK::Vec3(x.translation().x(), x.translation().y(), x.translation().z()));
}

MultibodyModel::MultibodyModel(const RobotDescription& robot, double gravity,
                               FixedJoints fixed_joints)
    : matter_(system_), forces_(system_), gravity_(forces_, matter_, -SimTK::ZAxis, gravity) {
  const std::size_t links = robot.links.size();
  link_bodies_.resize(links);
  link_in_body_.assign(links, SimTK::Transform());

  // Which body carries each link: itself, or with kMerge the nearest ancestor reached through a
  // movable joint (links are in tree order, so parents are resolved first).
  std::vector<int> carrier(links, -1);
  std::vector<Eigen::Isometry3d> in_carrier(links, Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < links; ++l) {
    const int pj = robot.links[l].parent_joint;
    carrier[l] = static_cast<int>(l);
    if (pj >= 0 && fixed_joints == FixedJoints::kMerge &&
        robot.joints[pj].type == Joint::Type::kFixed) {
      const int parent = robot.joints[pj].parent_link;
      carrier[l] = carrier[parent];
      in_carrier[l] = in_carrier[parent] * robot.joints[pj].origin;
    }
  }
  std::vector<MassAccumulator> mass(links);
  for (std::size_t l = 0; l < links; ++l) {
    mass[carrier[l]].add(robot.links[l].inertial, in_carrier[l]);
  }
  auto body_of = [&](std::size_t link) {
    const MassAccumulator& m = mass[link];
    const Eigen::Vector3d com =
        m.mass > 0 ? Eigen::Vector3d(m.first_moment / m.mass) : Eigen::Vector3d::Zero();
    return SimTK::Body::Rigid(
        SimTK::MassProperties(m.mass, SimTK::Vec3(com.x(), com.y(), com.z()),
                              SimTK::Inertia(to_simbody(m.inertia_about_origin))));
  };

  base_ = SimTK::MobilizedBody::Planar(matter_.Ground(), SimTK::Transform(),
                                       body_of(robot.root_link), SimTK::Transform());
  link_bodies_[robot.root_link] = base_;

  joint_bodies_.resize(robot.actuated_joints.size());
  for (std::size_t ji = 0; ji < robot.joints.size(); ++ji) {
    const Joint& j = robot.joints[ji];
    if (carrier[j.child_link] != j.child_link) continue;  // merged into its parent's body
    SimTK::MobilizedBody& parent = link_bodies_[carrier[j.parent_link]];
    const SimTK::Transform joint_in_parent = to_simbody(in_carrier[j.parent_link] * j.origin);
    if (j.type == Joint::Type::kFixed) {
      link_bodies_[j.child_link] = SimTK::MobilizedBody::Weld(
          parent, joint_in_parent, body_of(j.child_link), SimTK::Transform());
      continue;
    }
    // A Pin turns about the common z axis of its F and M frames: aim z along the URDF axis in
    // both, so that q = 0 leaves the child frame at the joint origin.
    const SimTK::Rotation aim(SimTK::UnitVec3(j.axis.x(), j.axis.y(), j.axis.z()), SimTK::ZAxis);
    link_bodies_[j.child_link] =
        SimTK::MobilizedBody::Pin(parent, joint_in_parent * SimTK::Transform(aim),
                                  body_of(j.child_link), SimTK::Transform(aim));
    for (std::size_t c = 0; c < robot.actuated_joints.size(); ++c) {
      if (robot.actuated_joints[c] == static_cast<int>(ji)) {
        joint_bodies_[c] = link_bodies_[j.child_link];
      }
    }
  }
  for (std::size_t l = 0; l < links; ++l) {
    link_bodies_[l] = link_bodies_[carrier[l]];
    link_in_body_[l] = to_simbody(in_carrier[l]);
  }
  system_.realizeTopology();
  SimTK::State& state = system_.updDefaultState();
  system_.realizeModel(state);
  for (const auto& b : joint_bodies_) {
    q_index_.push_back(b.getFirstQIndex(state));
    u_index_.push_back(b.getFirstUIndex(state));
  }
  base_q_index_ = base_.getFirstQIndex(state);
  base_u_index_ = base_.getFirstUIndex(state);
}

Eigen::Isometry3d MultibodyModel::link_pose(const SimTK::State& state, std::size_t link) const {
  const SimTK::Transform x = link_bodies_[link].getBodyTransform(state) * link_in_body_[link];
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = x.R()[r][c];
    out.translation()(r) = x.p()[r];
  }
  return out;
}

}  // namespace simtune::mobile_manipulator
