#include "simbody_simulation.hpp"

#include <cstdio>

#include "integrator_choice.hpp"
#include "multibody_model.hpp"

namespace simtune::mobile_manipulator {

struct SimbodySimulation::Impl {
  Impl(const RobotDescription& robot, const BaseTrajectory* base, const ActuatorModel* actuators,
       const Settings& settings)
      : model(robot, base, actuators, settings.rotor_inertia, settings.gravity,
              settings.merge_fixed_joints ? MultibodyModel::FixedJoints::kMerge
                                          : MultibodyModel::FixedJoints::kWeld),
        integrator(make_integrator(settings.method, model.system(), settings.accuracy,
                                   settings.fixed_step)) {}
  MultibodyModel model;
  std::unique_ptr<SimTK::Integrator> integrator;
};

SimbodySimulation::SimbodySimulation(const RobotDescription& robot, const BaseTrajectory* base,
                                     const ActuatorModel* actuators, const Settings& settings)
    : impl_(std::make_unique<Impl>(robot, base, actuators, settings)) {}

SimbodySimulation::~SimbodySimulation() = default;

const std::vector<std::string>& simulation_integrator_names() { return integrator_names(); }

void SimbodySimulation::reset(const std::vector<double>& q0) {
  SimTK::State s = impl_->model.default_state();
  for (std::size_t c = 0; c < impl_->model.channel_count(); ++c) {
    impl_->model.joint_body(c).setOneQ(s, 0, q0[c]);
    impl_->model.joint_body(c).setOneU(s, 0, 0.0);
  }
  s.setTime(0);
  impl_->integrator->initialize(s);
  impl_->integrator->resetAllStatistics();
}

SimbodySimulation::Advance SimbodySimulation::advance_to(double t1, char* message,
                                                         std::size_t size) {
  SimTK::Integrator& integ = *impl_->integrator;
  try {
    // The drive torques changed: tell the integrator, then step until t1 (after a reinitialize
    // the first stepTo() may return without advancing; DESIGN.md section 9).
    integ.reinitialize(SimTK::Stage::Dynamics, false);
    const double tolerance = 1e-12 * std::max(1.0, std::abs(t1));
    for (int attempts = 0; integ.getTime() < t1 - tolerance; ++attempts) {
      if (attempts > 10000) return Advance::kNoProgress;
      if (integ.stepTo(t1) == SimTK::Integrator::EndOfSimulation) return Advance::kEnded;
    }
  } catch (const std::exception& e) {
    std::snprintf(message, size, "%s", e.what());
    return Advance::kFailed;
  }
  return Advance::kOk;
}

double SimbodySimulation::time() const { return impl_->integrator->getTime(); }

void SimbodySimulation::joint_state(std::vector<double>& q, std::vector<double>& qd) const {
  const SimTK::State& s = impl_->integrator->getState();
  for (std::size_t c = 0; c < impl_->model.channel_count(); ++c) {
    q[c] = impl_->model.joint_q(s, c);
    qd[c] = impl_->model.joint_u(s, c);
  }
}

void SimbodySimulation::link_poses(std::vector<Eigen::Isometry3d>& poses) const {
  const SimTK::State& s = impl_->integrator->getState();
  impl_->model.system().realize(s, SimTK::Stage::Position);
  for (std::size_t l = 0; l < poses.size(); ++l) poses[l] = impl_->model.link_pose(s, l);
}

double SimbodySimulation::total_energy() const {
  const SimTK::State& s = impl_->integrator->getState();
  impl_->model.system().realize(s, SimTK::Stage::Dynamics);
  return impl_->model.system().calcEnergy(s);
}

long SimbodySimulation::steps() const { return impl_->integrator->getNumStepsTaken(); }
long SimbodySimulation::realizations() const { return impl_->integrator->getNumRealizations(); }

std::vector<double> SimbodySimulation::holding_torques(const std::vector<double>& q) const {
  const MultibodyModel& m = impl_->model;
  SimTK::State s = m.default_state();
  for (std::size_t c = 0; c < m.channel_count(); ++c) m.joint_body(c).setOneQ(s, 0, q[c]);
  s.setTime(0);
  m.system().realize(s, SimTK::Stage::Dynamics);
  // Residual of M*udot + C - f_applied with udot = 0, velocities 0 and gravity the only applied
  // force: the mobility forces that must be added to hold still.
  const SimTK::Vector_<SimTK::SpatialVec>& gravity =
      m.system().getRigidBodyForces(s, SimTK::Stage::Dynamics);
  SimTK::Vector residual;
  m.matter().calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0), gravity,
                                                  SimTK::Vector(s.getNU(), 0.0), residual);
  std::vector<double> out(m.channel_count());
  for (std::size_t c = 0; c < m.channel_count(); ++c) {
    out[c] = m.joint_body(c).getOneFromUPartition(s, 0, residual);
  }
  return out;
}

int SimbodySimulation::realize_default_state() const {
  SimTK::State s = impl_->model.default_state();
  impl_->model.system().realize(s, SimTK::Stage::Acceleration);
  return impl_->model.matter().getNumBodies();
}

}  // namespace simtune::mobile_manipulator
