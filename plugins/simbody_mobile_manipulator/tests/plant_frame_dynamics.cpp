#include "plant_frame_dynamics.hpp"

#include "multibody_model.hpp"

namespace simtune::mobile_manipulator::testing {

std::vector<double> plant_frame_residual(const RobotDescription& robot, double gravity,
                                         const BaseKinematics& base, const std::vector<double>& q,
                                         const std::vector<double>& qd,
                                         const std::vector<double>& qdd) {
  MultibodyModel model(robot, gravity);
  SimTK::State state = model.default_state();
  model.system().realize(state, SimTK::Stage::Instance);
  const int bq = model.base_q_index(), bu = model.base_u_index();
  SimTK::Vector& Q = state.updQ();
  SimTK::Vector& U = state.updU();
  Q[bq] = base.pose.yaw;
  Q[bq + 1] = base.pose.x;
  Q[bq + 2] = base.pose.y;
  U[bu] = base.yaw_rate;
  U[bu + 1] = base.vx;
  U[bu + 2] = base.vy;
  SimTK::Vector udot(state.getNU(), 0.0);
  udot[bu] = base.yaw_acceleration;
  udot[bu + 1] = base.ax;
  udot[bu + 2] = base.ay;
  for (std::size_t c = 0; c < model.channel_count(); ++c) {
    Q[model.q_index(c)] = q[c];
    U[model.u_index(c)] = qd[c];
    udot[model.u_index(c)] = qdd[c];
  }
  model.system().realize(state, SimTK::Stage::Velocity);
  SimTK::Vector residual;
  model.matter().calcResidualForceIgnoringConstraints(state, SimTK::Vector(state.getNU(), 0.0),
                                                      model.gravity().getBodyForces(state), udot,
                                                      residual);
  std::vector<double> out(model.channel_count());
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = residual[model.u_index(c)];
  return out;
}

}  // namespace simtune::mobile_manipulator::testing
