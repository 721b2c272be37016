#pragma once
// The Simbody system built from a RobotDescription: the root link on a Planar mobilizer (x, y,
// yaw) whose coordinates the simulation sets from the base trajectory, Pin mobilizers for revolute
// joints (each re-aimed so that its z axis is the URDF axis), fixed joints either merged into their
// parent body (default: the same rigid physics with fewer bodies, so every realize() is cheaper) or
// as Welds, and uniform gravity along -z. The model holds the rigid bodies only: drive torques,
// friction and the drives' reflected rotor inertia (armature) enter the equations of motion in
// ArmDynamics, which uses this system's operators.
#include <Simbody.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "robot_description.hpp"
#include "simbody_ndebug_check.hpp"

namespace simtune::mobile_manipulator {

class MultibodyModel {
 public:
  enum class FixedJoints { kMerge, kWeld };
  MultibodyModel(const RobotDescription& robot, double gravity,
                 FixedJoints fixed_joints = FixedJoints::kMerge);
  MultibodyModel(const MultibodyModel&) = delete;
  MultibodyModel& operator=(const MultibodyModel&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  [[nodiscard]] const SimTK::MultibodySystem& system() const { return system_; }
  [[nodiscard]] const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  [[nodiscard]] const SimTK::Force::Gravity& gravity() const { return gravity_; }
  [[nodiscard]] const SimTK::State& default_state() const { return system_.getDefaultState(); }

  // The mobilized body that carries a link, and the link's frame in that body.
  [[nodiscard]] const SimTK::MobilizedBody& link_body(std::size_t link) const {
    return link_bodies_[link];
  }
  [[nodiscard]] const SimTK::Transform& link_in_body(std::size_t link) const {
    return link_in_body_[link];
  }
  // Joint coordinates and speeds of a state, read through cached indices (no handle lookups).
  [[nodiscard]] double joint_q(const SimTK::State& state, std::size_t channel) const {
    return state.getQ()[q_index_[channel]];
  }
  [[nodiscard]] double joint_u(const SimTK::State& state, std::size_t channel) const {
    return state.getU()[u_index_[channel]];
  }
  [[nodiscard]] int body_count() const { return matter_.getNumBodies(); }
  // The Pin mobilizer of each actuated joint, in channel order.
  [[nodiscard]] const SimTK::MobilizedBody& joint_body(std::size_t channel) const {
    return joint_bodies_[channel];
  }
  [[nodiscard]] std::size_t channel_count() const { return joint_bodies_.size(); }
  [[nodiscard]] const SimTK::MobilizedBody& base_body() const { return base_; }
  // Index of the base's first q and u (Planar: rotation about z, then x, y translation).
  [[nodiscard]] int base_q_index() const { return base_q_index_; }
  [[nodiscard]] int base_u_index() const { return base_u_index_; }
  [[nodiscard]] int q_index(std::size_t channel) const { return q_index_[channel]; }
  [[nodiscard]] int u_index(std::size_t channel) const { return u_index_[channel]; }

  // World pose of a link (state realised to Position).
  [[nodiscard]] Eigen::Isometry3d link_pose(const SimTK::State& state, std::size_t link) const;

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  SimTK::MobilizedBody::Planar base_;
  std::vector<SimTK::MobilizedBody> link_bodies_;
  std::vector<SimTK::Transform> link_in_body_;
  std::vector<SimTK::MobilizedBody> joint_bodies_;
  std::vector<int> q_index_, u_index_;
  int base_q_index_ = 0, base_u_index_ = 0;
};

SimTK::Transform to_simbody(const Eigen::Isometry3d& x);

}  // namespace simtune::mobile_manipulator
