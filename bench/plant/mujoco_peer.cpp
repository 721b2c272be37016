#include "mujoco_peer.hpp"

#include <algorithm>
#include <cmath>

#include "simtune/error.hpp"

namespace simtune::mobile_manipulator {

MujocoPeerPlant::MujocoPeerPlant(const MobileManipulatorPlant& plant, const Parameters& params)
    : info_(plant.info()),
      scenario_(plant.scenario()),
      actuators_(plant.actuators()),
      sensor_(plant.sensor()),
      imu_(plant.imu()),
      arm_(plant.robot(), params.reals_for("rotor_inertia", plant.info().channels.size()),
           params.real("gravity")),
      period_(plant.info().control_period),
      substeps_(static_cast<int>(params.integer("integrator.substeps"))),
      limit_margin_(params.real("divergence.joint_margin")) {
  if (params.string("integrator.method") != "rk4") {
    throw ParameterError("integrator.method", "the MuJoCo peer integrates with rk4 only, not '" +
                                                  params.string("integrator.method") + "'");
  }
  if (params.string("reference_mode") != "scenario") {
    throw ParameterError("reference_mode",
                         "the MuJoCo peer follows the scenario's references only");
  }
  const double collision_rate = params.real("collision.rate");
  if (collision_rate > 0) {
    collisions_ = std::make_unique<CollisionMonitor>(plant.robot());
    collision_every_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround(1.0 / (collision_rate * period_))));
  }
  const std::size_t n = info_.channels.size();
  x_.assign(2 * n, 0.0);
  q_.assign(n, 0.0);
  qd_.assign(n, 0.0);
  joint_force_.assign(n, 0.0);
  qdd_.assign(n, 0.0);
  link_poses_.assign(plant.robot().links.size(), Eigen::Isometry3d::Identity());
  reset(0);
}

void MujocoPeerPlant::reset(std::uint64_t seed) {
  const std::size_t n = info_.channels.size();
  actuators_.reset();
  std::copy(scenario_.initial_pose.begin(), scenario_.initial_pose.end(), x_.begin());
  std::fill(x_.begin() + static_cast<std::ptrdiff_t>(n), x_.end(), 0.0);
  std::copy(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(n), q_.begin());
  std::fill(qd_.begin(), qd_.end(), 0.0);
  tick_ = 0;
  steps_ = evaluations_ = 0;
  singular_ = false;
  failure_ = {};
  sensor_.reset(seed, q_, qd_);
  imu_.reset(seed, scenario_.base.at(0.0));
  if (collisions_) {
    collisions_->reset();
    arm_.link_poses(q_.data(), scenario_.base.at(0.0), link_poses_);
    collisions_->check(0.0, link_poses_);
  }
}

void MujocoPeerPlant::derivative(const std::vector<double>& x, std::vector<double>& dxdt,
                                 double t) {
  ++evaluations_;
  const std::size_t n = info_.channels.size();
  const double* u = x.data() + n;
  for (std::size_t c = 0; c < n; ++c) {
    joint_force_[c] = actuators_.torque(c, t) - actuators_.friction(c, u[c]);
  }
  if (!arm_.accelerations(x.data(), u, scenario_.base.at(t), joint_force_.data(), qdd_.data())) {
    singular_ = true;
    std::fill(dxdt.begin(), dxdt.end(), std::nan(""));
    return;
  }
  for (std::size_t c = 0; c < n; ++c) {
    dxdt[c] = u[c];
    dxdt[n + c] = qdd_[c];
  }
}

StepStatus MujocoPeerPlant::step(std::span<const double> effort) {
  if (!failure_.ok()) return failure_;
  const std::size_t n = info_.channels.size();
  for (std::size_t c = 0; c < n; ++c) {
    if (!std::isfinite(effort[c])) return failure_ = {StepCode::kNonFinite, "effort is not finite"};
  }
  const double t0 = static_cast<double>(tick_) * period_;
  const double t1 = static_cast<double>(tick_ + 1) * period_;
  actuators_.begin_tick(t0, effort.data());
  const double h = (t1 - t0) / substeps_;
  auto system = [this](const std::vector<double>& x, std::vector<double>& dxdt, double t) {
    derivative(x, dxdt, t);
  };
  for (int s = 0; s < substeps_; ++s) {
    rk4_.do_step(system, x_, t0 + s * h, h);
    ++steps_;
  }
  if (singular_) return failure_ = {StepCode::kIntegrator, "M_aa + diag(I_r) is singular"};
  ++tick_;
  for (std::size_t c = 0; c < n; ++c) {
    q_[c] = x_[c];
    qd_[c] = x_[n + c];
    if (!std::isfinite(q_[c]) || !std::isfinite(qd_[c])) {
      return failure_ = {StepCode::kNonFinite, "joint state is not finite"};
    }
    const ChannelInfo& ch = info_.channels[c];
    if (q_[c] < ch.position_min - limit_margin_ || q_[c] > ch.position_max + limit_margin_) {
      return failure_ = {StepCode::kJointLimit, "a joint is far outside its range"};
    }
  }
  sensor_.sample(q_, qd_);
  imu_.sample(tick_, scenario_.base.at(t1));
  if (collisions_ && tick_ % collision_every_ == 0) {
    arm_.link_poses(q_.data(), scenario_.base.at(t1), link_poses_);
    collisions_->check(t1, link_poses_);
  }
  return {};
}

void MujocoPeerPlant::observe(Observation& out) const {
  const std::size_t n = info_.channels.size();
  const double t = static_cast<double>(tick_) * period_;
  out.time = t;
  for (std::size_t c = 0; c < n; ++c) {
    out.q[c] = sensor_.q()[c];
    out.qd[c] = sensor_.qd()[c];
    scenario_.joints[c].at(t, out.q_ref[c], out.qd_ref[c], out.qdd_ref[c]);
  }
  std::copy(imu_.measured().begin(), imu_.measured().end(), out.extras.begin());
}

nlohmann::json MujocoPeerPlant::episode_stats() const {
  nlohmann::json j = {{"steps", steps_}, {"rhs_evaluations", evaluations_}};
  if (collisions_) j["min_clearance_m"] = collisions_->min_clearance();
  return j;
}

}  // namespace simtune::mobile_manipulator
