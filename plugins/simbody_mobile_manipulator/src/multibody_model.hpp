#pragma once
// The Simbody system built from a RobotDescription: the root link on a Planar mobilizer whose
// motion (x, y, yaw) is prescribed by a BaseTrajectory, Pin mobilizers for revolute joints (each
// re-aimed so that its z axis is the URDF axis), fixed joints either merged into their parent body
// (default: the same rigid physics with fewer bodies, so every realize() is cheaper) or as Welds,
// uniform gravity along -z, and one force element that applies the drives' torques and the joint
// friction.
//
// Every translation unit that includes Simbody must be compiled without NDEBUG: Debian's
// libsimbody is built with asserts on and a different NDEBUG changes its CacheEntryInfo layout
// (DESIGN.md section 9), which crashes in realizeTopology().
#if defined(NDEBUG)
#error "Simbody users must be compiled without NDEBUG (use simtune_no_ndebug / USES_SIMBODY)"
#endif

#include <Simbody.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "actuator_model.hpp"
#include "base_trajectory.hpp"
#include "robot_description.hpp"

namespace simtune::mobile_manipulator {

class MultibodyModel {
 public:
  // `base` and `actuators` must outlive the model (the plant owns all three). `rotor_inertia` has
  // one reflected rotor inertia [kg*m^2] per actuated joint.
  enum class FixedJoints { kMerge, kWeld };
  MultibodyModel(const RobotDescription& robot, const BaseTrajectory* base,
                 const ActuatorModel* actuators, const std::vector<double>& rotor_inertia,
                 double gravity, FixedJoints fixed_joints = FixedJoints::kMerge);
  MultibodyModel(const MultibodyModel&) = delete;
  MultibodyModel& operator=(const MultibodyModel&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  [[nodiscard]] const SimTK::MultibodySystem& system() const { return system_; }
  [[nodiscard]] const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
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

  // World pose of a link (state realised to Position).
  [[nodiscard]] Eigen::Isometry3d link_pose(const SimTK::State& state, std::size_t link) const;

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody::Planar base_;
  std::vector<SimTK::MobilizedBody> link_bodies_;
  std::vector<SimTK::Transform> link_in_body_;
  std::vector<SimTK::MobilizedBody> joint_bodies_;
  std::vector<int> q_index_, u_index_;
};

SimTK::Transform to_simbody(const Eigen::Isometry3d& x);

}  // namespace simtune::mobile_manipulator
