#include "robot_model.hpp"

#include <cmath>
#include <string>

#include "multibody_model.hpp"
#include "robot_description.hpp"
#include "simtune/error.hpp"

namespace simtune::robot_model {
namespace mm = simtune::mobile_manipulator;
namespace {

std::vector<double> per_joint(const std::vector<double>& v, std::size_t n, const char* key) {
  if (v.size() == 1) return std::vector<double>(n, v[0]);
  if (v.size() == n) return v;
  throw ParameterError(key, std::string(key) + ": expected 1 or " + std::to_string(n) +
                                " values, found " + std::to_string(v.size()));
}

// The robot as the controller believes it: the URDF, its payload link replaced by the believed
// payload, every other link's mass and inertia scaled.
mm::RobotDescription believed_robot(const ModelBelief& b) {
  mm::RobotDescription robot = mm::load_robot_description(b.urdf);
  if (!(b.link_mass_scale > 0) || !std::isfinite(b.link_mass_scale))
    throw ParameterError("link_mass_scale", "must be a finite number > 0");
  int payload = -1;
  if (!b.payload_link.empty()) {
    payload = robot.find_link(b.payload_link);
    if (payload < 0)
      throw ParameterError("payload.link", "link '" + b.payload_link + "' is not in " + robot.file +
                                               "; use an existing link or \"\"");
  }
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    if (static_cast<int>(l) == payload) continue;
    robot.links[l].inertial.mass *= b.link_mass_scale;
    robot.links[l].inertial.inertia_about_com *= b.link_mass_scale;
  }
  if (payload >= 0) {
    if (!(b.payload_mass >= 0))
      throw ParameterError("payload.mass", "payload mass must be >= 0 kg");
    mm::set_box_payload(robot.links[static_cast<std::size_t>(payload)], b.payload_mass,
                        Eigen::Vector3d(b.payload_com[0], b.payload_com[1], b.payload_com[2]),
                        Eigen::Vector3d(b.payload_size[0], b.payload_size[1], b.payload_size[2]));
  }
  return robot;
}

}  // namespace

struct RobotModel::Impl {
  explicit Impl(const ModelBelief& b)
      : robot(believed_robot(b)),
        model(robot, b.gravity,
              b.merge_fixed_joints ? mm::MultibodyModel::FixedJoints::kMerge
                                   : mm::MultibodyModel::FixedJoints::kWeld),
        n(model.channel_count()),
        rotor(per_joint(b.rotor_inertia, n, "rotor_inertia")),
        viscous(per_joint(b.viscous, n, "friction.viscous")),
        coulomb(per_joint(b.coulomb, n, "friction.coulomb")),
        smoothing(b.smoothing_velocity) {
    if (!(smoothing > 0)) throw ParameterError("friction.smoothing_velocity", "must be > 0");
    for (int j : robot.actuated_joints) names.push_back(robot.joints[j].name);
    state = model.default_state();
    model.system().realize(state, SimTK::Stage::Instance);
    const int nu = state.getNU();
    mobility_forces.resize(nu);
    mobility_forces = 0;
    udot.resize(nu);
    udot = 0;
    residual.resize(nu);
    mass.resize(nu, nu);
    no_body_forces.resize(model.matter().getNumBodies());
    no_body_forces = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    scratch.assign(n, 0.0);
  }

  // The residual M u' + C - f_gravity (or without gravity) at the arm's (q, q', q'') on a base at
  // the origin, at rest in position and linear velocity, turning at yaw_rate and accelerating as
  // given. Translation and rotation about z of the whole system change none of the arm's torques
  // (gravity is along z) and the Planar mobilizer's translation is in the ground frame, so the
  // base's own speed does not enter: this is the arm's dynamics in the moving base frame.
  void solve(const double* q, const double* qd, const double* qdd, const BaseMotion* base,
             bool with_gravity, double* out) {
    // Writing Q (or U) invalidates Simbody's Position (or Velocity) stage even for equal values,
    // so they are written only when they change: successive calls at one configuration (gravity,
    // then the base terms, of one tick) realise the positions once.
    const int bq = model.base_q_index(), bu = model.base_u_index();
    const double yaw_rate = base ? base->yaw_rate : 0.0;
    bool q_changed = !loaded;
    bool u_changed = !loaded || state.getU()[bu] != yaw_rate;
    for (std::size_t c = 0; c < n; ++c) {
      q_changed = q_changed || state.getQ()[model.q_index(c)] != q[c];
      u_changed = u_changed || state.getU()[model.u_index(c)] != (qd ? qd[c] : 0.0);
    }
    if (q_changed) {
      SimTK::Vector& Q = state.updQ();
      Q[bq] = Q[bq + 1] = Q[bq + 2] = 0;
      for (std::size_t c = 0; c < n; ++c) Q[model.q_index(c)] = q[c];
    }
    if (u_changed) {
      SimTK::Vector& U = state.updU();
      U[bu] = yaw_rate;
      U[bu + 1] = U[bu + 2] = 0;
      for (std::size_t c = 0; c < n; ++c) U[model.u_index(c)] = qd ? qd[c] : 0.0;
    }
    loaded = true;
    udot[bu] = base ? base->yaw_acceleration : 0.0;
    udot[bu + 1] = base ? base->ax : 0.0;
    udot[bu + 2] = base ? base->ay : 0.0;
    for (std::size_t c = 0; c < n; ++c) udot[model.u_index(c)] = qdd ? qdd[c] : 0.0;
    model.system().realize(state, SimTK::Stage::Velocity);
    if (with_gravity) {
      model.matter().calcResidualForceIgnoringConstraints(
          state, mobility_forces, model.gravity().getBodyForces(state), udot, residual);
    } else {
      model.matter().calcResidualForceIgnoringConstraints(state, mobility_forces, no_body_forces,
                                                          udot, residual);
    }
    for (std::size_t c = 0; c < n; ++c) out[c] = residual[model.u_index(c)];
  }

  mm::RobotDescription robot;
  mm::MultibodyModel model;
  std::size_t n;
  std::vector<double> rotor, viscous, coulomb;
  double smoothing;
  std::vector<std::string> names;
  SimTK::State state;
  SimTK::Vector mobility_forces, udot, residual;
  SimTK::Matrix mass;
  SimTK::Vector_<SimTK::SpatialVec> no_body_forces;
  std::vector<double> scratch;
  bool loaded = false;  // the state holds the last call's q and u
  SimTK::Array_<SimTK::SpatialInertia, SimTK::MobilizedBodyIndex> composite;
};

RobotModel::RobotModel(const ModelBelief& belief) : impl_(std::make_unique<Impl>(belief)) {}
RobotModel::~RobotModel() = default;

std::size_t RobotModel::dof() const { return impl_->n; }
const std::vector<std::string>& RobotModel::joint_names() const { return impl_->names; }
const std::vector<double>& RobotModel::rotor_inertia() const { return impl_->rotor; }

void RobotModel::mass_matrix(const double* q, double* out, bool with_rotor) {
  Impl& m = *impl_;
  // Through solve(), which loads q only when it changed (the velocities it sets do not enter M).
  m.solve(q, nullptr, nullptr, nullptr, false, m.scratch.data());
  m.model.matter().calcM(m.state, m.mass);
  for (std::size_t r = 0; r < m.n; ++r) {
    for (std::size_t c = 0; c < m.n; ++c) {
      out[r * m.n + c] = m.mass(m.model.u_index(r), m.model.u_index(c));
    }
    if (with_rotor) out[r * m.n + r] += m.rotor[r];
  }
}

void RobotModel::gravity(const double* q, double* out) {
  impl_->solve(q, nullptr, nullptr, nullptr, true, out);
}

void RobotModel::coriolis(const double* q, const double* qd, double* out) {
  impl_->solve(q, qd, nullptr, nullptr, false, out);
}

void RobotModel::base_torques(const double* q, const double* qd, const BaseMotion& base,
                              double* out) {
  Impl& m = *impl_;
  // b = [c + b](base moving) - c(base at rest).
  m.solve(q, qd, nullptr, &base, false, out);
  m.solve(q, qd, nullptr, nullptr, false, m.scratch.data());
  for (std::size_t j = 0; j < m.n; ++j) out[j] -= m.scratch[j];
}

void RobotModel::gravity_plus_base_torques(const double* q, const double* qd,
                                           const BaseMotion& base, double* out) {
  Impl& m = *impl_;
  // c at (q, q') on a base at rest, then c + g + b with the base's motion: g + b is the
  // difference. While the base does not turn both passes share one realised state (only the
  // applied forces and the base's accelerations differ).
  m.solve(q, qd, nullptr, nullptr, false, m.scratch.data());
  m.solve(q, qd, nullptr, &base, true, out);
  for (std::size_t j = 0; j < m.n; ++j) out[j] -= m.scratch[j];
}

void RobotModel::mass_matrix_diagonal(const double* q, double* out, bool with_rotor) {
  Impl& m = *impl_;
  m.solve(q, nullptr, nullptr, nullptr, false, m.scratch.data());
  // M_kk = H_k' R_k H_k: R_k the composite spatial inertia of joint k's body and everything
  // outboard of it (about that body's origin, in Ground), H_k the joint's hinge column there (the
  // composite-rigid-body method's diagonal; one pass instead of calcM's one per mobility).
  m.model.matter().calcCompositeBodyInertias(m.state, m.composite);
  for (std::size_t k = 0; k < m.n; ++k) {
    const SimTK::MobilizedBody& b = m.model.joint_body(k);
    const SimTK::SpatialVec h = b.getHCol(m.state, SimTK::MobilizerUIndex(0));
    const SimTK::SpatialVec momentum = m.composite[b.getMobilizedBodyIndex()] * h;
    out[k] = SimTK::dot(h[0], momentum[0]) + SimTK::dot(h[1], momentum[1]) +
             (with_rotor ? m.rotor[k] : 0.0);
  }
}

void RobotModel::friction(const double* qd, double* out) const {
  const Impl& m = *impl_;
  for (std::size_t j = 0; j < m.n; ++j)
    out[j] = m.viscous[j] * qd[j] + m.coulomb[j] * std::tanh(qd[j] / m.smoothing);
}

void RobotModel::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                  const BaseMotion& base, double* out) {
  inverse_dynamics(q, qd, qdd, base, Terms{}, out);
}

void RobotModel::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                  const BaseMotion& base, const Terms& terms, double* out) {
  Impl& m = *impl_;
  m.solve(q, qd, qdd, terms.base ? &base : nullptr, terms.gravity, out);
  for (std::size_t j = 0; j < m.n; ++j) {
    out[j] += m.rotor[j] * qdd[j];
    if (terms.friction)
      out[j] += m.viscous[j] * qd[j] + m.coulomb[j] * std::tanh(qd[j] / m.smoothing);
  }
}

}  // namespace simtune::robot_model
