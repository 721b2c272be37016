#include "multibody_model.hpp"

namespace simtune::mobile_manipulator {
namespace {

SimTK::Mat33 to_simbody(const Eigen::Matrix3d& m) {
  SimTK::Mat33 out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  }
  return out;
}

// Prescribes the Planar mobilizer's q = (yaw, x, y) from the base trajectory.
class PrescribedBaseMotion : public SimTK::Motion::Custom::Implementation {
 public:
  explicit PrescribedBaseMotion(const BaseTrajectory* base) : base_(base) {}
  Implementation* clone() const override { return new PrescribedBaseMotion(*this); }
  SimTK::Motion::Level getLevel(const SimTK::State&) const override {
    return SimTK::Motion::Position;
  }
  void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
    (void)nq;
    const BaseKinematics k = base_->at(s.getTime());
    q[0] = k.pose.yaw;
    q[1] = k.pose.x;
    q[2] = k.pose.y;
  }
  void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qd) const override {
    (void)nq;
    const BaseKinematics k = base_->at(s.getTime());
    qd[0] = k.yaw_rate;
    qd[1] = k.vx;
    qd[2] = k.vy;
  }
  void calcPrescribedPositionDotDot(const SimTK::State& s, int nq,
                                    SimTK::Real* qdd) const override {
    (void)nq;
    const BaseKinematics k = base_->at(s.getTime());
    qdd[0] = k.yaw_acceleration;
    qdd[1] = k.ax;
    qdd[2] = k.ay;
  }

 private:
  const BaseTrajectory* base_;
};

// Applies, on every actuated joint, the lagged drive torque minus the joint friction.
class JointDriveForce : public SimTK::Force::Custom::Implementation {
 public:
  JointDriveForce(const ActuatorModel* actuators, std::vector<SimTK::MobilizedBody> joints)
      : actuators_(actuators), joints_(std::move(joints)) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    const double t = state.getTime();
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const double qd = joints_[j].getOneU(state, 0);
      const double tau = actuators_->torque(j, t) - actuators_->friction(j, qd);
      joints_[j].applyOneMobilityForce(state, 0, tau, mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const ActuatorModel* actuators_;
  std::vector<SimTK::MobilizedBody> joints_;
};

}  // namespace

SimTK::Transform to_simbody(const Eigen::Isometry3d& x) {
  // Eigen's rotation is orthonormal to round-off, so Simbody's "trusted" constructor applies.
  const SimTK::Rotation r(to_simbody(Eigen::Matrix3d(x.linear())), true);
  return SimTK::Transform(
      r, SimTK::Vec3(x.translation().x(), x.translation().y(), x.translation().z()));
}

SimTK::MassProperties mass_properties_about_origin(const Inertial& inertial) {
  const SimTK::Vec3 com(inertial.com.x(), inertial.com.y(), inertial.com.z());
  // Simbody wants the inertia about the body origin (DESIGN.md section 9).
  const SimTK::Inertia about_com(to_simbody(inertial.inertia_about_com));
  return SimTK::MassProperties(inertial.mass, com,
                               about_com.shiftFromMassCenter(-com, inertial.mass));
}

MultibodyModel::MultibodyModel(const RobotDescription& robot, const BaseTrajectory* base,
                               const ActuatorModel* actuators,
                               const std::vector<double>& rotor_inertia, double gravity)
    : matter_(system_), forces_(system_) {
  SimTK::Force::Gravity(forces_, matter_, -SimTK::ZAxis, gravity);
  link_bodies_.resize(robot.links.size());

  // Reflected rotor inertia of a joint, lumped on its child link as a thin massless disc about
  // the joint axis (axial I_r, transverse I_r / 2, the least a valid inertia allows).
  std::vector<SimTK::Inertia> rotor_of_link(robot.links.size(), SimTK::Inertia(0));
  for (std::size_t c = 0; c < robot.actuated_joints.size(); ++c) {
    const Joint& j = robot.joints[robot.actuated_joints[c]];
    const double ir = rotor_inertia[c];
    const Eigen::Matrix3d disc =
        0.5 * ir * (Eigen::Matrix3d::Identity() + j.axis * j.axis.transpose());
    rotor_of_link[j.child_link] = SimTK::Inertia(to_simbody(disc));
  }
  auto body_of = [&](std::size_t link) {
    SimTK::MassProperties mp = mass_properties_about_origin(robot.links[link].inertial);
    const SimTK::Inertia total = mp.calcInertia() + rotor_of_link[link];
    return SimTK::Body::Rigid(SimTK::MassProperties(mp.getMass(), mp.getMassCenter(), total));
  };

  base_ = SimTK::MobilizedBody::Planar(matter_.Ground(), SimTK::Transform(),
                                       body_of(robot.root_link), SimTK::Transform());
  SimTK::Motion::Custom(base_, new PrescribedBaseMotion(base));
  link_bodies_[robot.root_link] = base_;

  joint_bodies_.resize(robot.actuated_joints.size());
  for (std::size_t ji = 0; ji < robot.joints.size(); ++ji) {
    const Joint& j = robot.joints[ji];
    SimTK::MobilizedBody& parent = link_bodies_[j.parent_link];
    const SimTK::Body body = body_of(j.child_link);
    if (j.type == Joint::Type::kFixed) {
      link_bodies_[j.child_link] =
          SimTK::MobilizedBody::Weld(parent, to_simbody(j.origin), body, SimTK::Transform());
      continue;
    }
    // A Pin turns about the common z axis of its F and M frames: aim z along the URDF axis in
    // both, so that q = 0 leaves the child frame at the joint origin.
    const SimTK::Rotation aim(SimTK::UnitVec3(j.axis.x(), j.axis.y(), j.axis.z()), SimTK::ZAxis);
    const SimTK::Transform x_pf = to_simbody(j.origin) * SimTK::Transform(aim);
    const SimTK::Transform x_bm(aim);
    link_bodies_[j.child_link] = SimTK::MobilizedBody::Pin(parent, x_pf, body, x_bm);
    for (std::size_t c = 0; c < robot.actuated_joints.size(); ++c) {
      if (robot.actuated_joints[c] == static_cast<int>(ji))
        joint_bodies_[c] = link_bodies_[j.child_link];
    }
  }
  SimTK::Force::Custom(forces_, new JointDriveForce(actuators, joint_bodies_));
  system_.realizeTopology();
}

Eigen::Isometry3d MultibodyModel::link_pose(const SimTK::State& state, std::size_t link) const {
  const SimTK::Transform& x = link_bodies_[link].getBodyTransform(state);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = x.R()[r][c];
    out.translation()(r) = x.p()[r];
  }
  return out;
}

}  // namespace simtune::mobile_manipulator
