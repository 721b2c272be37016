#include "simbody_simulation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>

#include "multibody_model.hpp"
#include "simtune/error.hpp"

namespace simtune::mobile_manipulator {
namespace odeint = boost::numeric::odeint;
namespace {

using OdeState = std::vector<double>;  // [q_a (n), q'_a (n)]

enum class Method { kRk4, kRk3, kRk2, kEuler, kDopri5, kFehlberg78 };

struct MethodName {
  const char* name;
  Method method;
  bool adaptive;
};
constexpr MethodName kMethods[] = {
    {"rk4", Method::kRk4, false},      {"rk3", Method::kRk3, false},
    {"rk2", Method::kRk2, false},      {"euler", Method::kEuler, false},
    {"dopri5", Method::kDopri5, true}, {"rkf78", Method::kFehlberg78, true},
};

const MethodName& find_method(const std::string& name) {
  for (const auto& m : kMethods) {
    if (name == m.name) return m;
  }
  std::string allowed;
  for (const auto& m : kMethods) allowed += std::string(allowed.empty() ? "" : ", ") + m.name;
  throw ParameterError("integrator.method",
                       "unknown integrator '" + name + "'; allowed: " + allowed);
}

// Kutta's third-order method and Heun's second-order method as odeint Butcher tableaus.
using Rk3Stepper = odeint::explicit_generic_rk<3, 3, OdeState, double, OdeState, double>;
using Rk2Stepper = odeint::explicit_generic_rk<2, 2, OdeState, double, OdeState, double>;
Rk3Stepper make_rk3() {
  const boost::array<double, 1> a1 = {{0.5}};
  const boost::array<double, 2> a2 = {{-1.0, 2.0}};
  const Rk3Stepper::coef_a_type a = boost::fusion::make_vector(a1, a2);
  const Rk3Stepper::coef_b_type b = {{1.0 / 6, 2.0 / 3, 1.0 / 6}};
  const Rk3Stepper::coef_c_type c = {{0.0, 0.5, 1.0}};
  return Rk3Stepper(a, b, c);
}
Rk2Stepper make_rk2() {
  const boost::array<double, 1> a1 = {{1.0}};
  const Rk2Stepper::coef_a_type a = boost::fusion::make_vector(a1);
  const Rk2Stepper::coef_b_type b = {{0.5, 0.5}};
  const Rk2Stepper::coef_c_type c = {{0.0, 1.0}};
  return Rk2Stepper(a, b, c);
}

using Dopri5 = odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<OdeState>>;
using Fehlberg78 = odeint::controlled_runge_kutta<odeint::runge_kutta_fehlberg78<OdeState>>;

}  // namespace

struct SimbodySimulation::Impl {
  Impl(const RobotDescription& robot, const BaseTrajectory* base_trajectory,
       const ActuatorModel* drive_model, const Settings& s)
      : model(robot, s.gravity,
              s.merge_fixed_joints ? MultibodyModel::FixedJoints::kMerge
                                   : MultibodyModel::FixedJoints::kWeld),
        base(base_trajectory),
        actuators(drive_model),
        method(find_method(s.method)),
        substeps(s.substeps),
        accuracy(s.accuracy),
        rotor(s.rotor_inertia),
        n(model.channel_count()),
        rk3(make_rk3()),
        rk2(make_rk2()),
        dopri5(odeint::make_controlled(s.accuracy, s.accuracy,
                                       odeint::runge_kutta_dopri5<OdeState>())),
        fehlberg78(odeint::make_controlled(s.accuracy, s.accuracy,
                                           odeint::runge_kutta_fehlberg78<OdeState>())) {
    if (rotor.size() != n) {
      throw ParameterError("rotor_inertia", "expected " + std::to_string(n) + " values, found " +
                                                std::to_string(rotor.size()));
    }
    if (substeps < 1) throw ParameterError("integrator.substeps", "must be at least 1");
    state = model.default_state();
    model.system().realize(state, SimTK::Stage::Instance);
    const int nu = state.getNU();
    mass.resize(nu, nu);
    // Zero: the entries of two joints on different branches are never written.
    drive_matrix.setZero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    drive_rhs.resize(static_cast<Eigen::Index>(n));
    drive_solution.resize(static_cast<Eigen::Index>(n));
    // Sized once here by a factorisation (of the identity), so that the per-step compute() reuses
    // its storage. Not by assigning LLT(n): that copies the uninitialised `info` member of a
    // never-computed LLT, which UBSan reports as an invalid enum load.
    cholesky.compute(
        Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
    x.assign(2 * n, 0.0);
    hinge.resize(n);
    origin.resize(n);
    const int bodies = model.matter().getNumBodies();
    body_origin.resize(bodies);
    subtree_force.resize(bodies);
    parent_body.assign(bodies, -1);
    for (int b = 1; b < bodies; ++b) {
      parent_body[b] = model.matter()
                           .getMobilizedBody(SimTK::MobilizedBodyIndex(b))
                           .getParentMobilizedBody()
                           .getMobilizedBodyIndex();
    }
    for (std::size_t j = 0; j < n; ++j) {
      joint_body_index.push_back(model.joint_body(j).getMobilizedBodyIndex());
    }
    gravity = s.gravity;
    ancestor_or_self.assign(n * n, 0);
    for (std::size_t j = 0; j < n; ++j) {
      for (SimTK::MobilizedBodyIndex b = model.joint_body(j).getMobilizedBodyIndex();
           b != SimTK::GroundIndex; b = model.matter()
                                            .getMobilizedBody(b)
                                            .getParentMobilizedBody()
                                            .getMobilizedBodyIndex()) {
        for (std::size_t i = 0; i < n; ++i) {
          if (model.joint_body(i).getMobilizedBodyIndex() == b) ancestor_or_self[i * n + j] = 1;
        }
      }
    }
  }

  // Loads (t, q_a, q'_a) and the base's prescribed motion at t into the working state. Writes
  // through the vectors' contiguous storage: SimTK's element access goes through a virtual
  // helper per element, which cost 5 % of an evaluation.
  void load(double t, const double* q, const double* u, const BaseKinematics& k) {
    double* Q = state.updQ().updContiguousScalarData();
    const int bq = model.base_q_index();
    Q[bq] = k.pose.yaw;
    Q[bq + 1] = k.pose.x;
    Q[bq + 2] = k.pose.y;
    for (std::size_t c = 0; c < n; ++c) Q[model.q_index(c)] = q[c];
    double* U = state.updU().updContiguousScalarData();
    const int bu = model.base_u_index();
    U[bu] = k.yaw_rate;
    U[bu + 1] = k.vx;
    U[bu + 2] = k.vy;
    for (std::size_t c = 0; c < n; ++c) U[model.u_index(c)] = u[c];
    (void)t;  // nothing in the Simbody system depends on time: the base is set here
  }

  // Fills drive_matrix = M_aa + diag(I_r) for the loaded state (realised to Position) by the
  // composite-rigid-body method on Simbody's operators: with R_j the composite spatial inertia of
  // joint j's body and its subtree (about that body's origin, in Ground) and H_i the hinge column
  // of joint i (the spatial velocity of its body's origin per unit speed), M_ij = H_i@j' R_j H_j
  // for i an ancestor of (or equal to) j, where H_i@j is H_i shifted to j's body origin; M_ij = 0
  // when neither joint is the other's ancestor. This is the arm block of Simbody's calcM() (a
  // test compares the two) at a fraction of its cost: calcM() takes one multiplyByM() pass per
  // mobility, including the base's three.
  void fill_drive_matrix(bool with_rotor) {
    model.matter().calcCompositeBodyInertias(state, composite);
    for (std::size_t c = 0; c < n; ++c) {
      const SimTK::MobilizedBody& b = model.joint_body(c);
      hinge[c] = b.getHCol(state, SimTK::MobilizerUIndex(0));
      origin[c] = b.getBodyOriginLocation(state);
    }
    for (std::size_t j = 0; j < n; ++j) {
      // The subtree's momentum per unit speed of joint j, about j's origin, taken to each
      // ancestor's origin (H_i@j' R_j H_j = H_i' (R_j H_j)@i): one spatial-inertia product per
      // joint instead of one per pair.
      const SimTK::SpatialVec momentum = composite[joint_body_index[j]] * hinge[j];
      for (std::size_t i = 0; i < n; ++i) {
        if (!ancestor_or_self[i * n + j]) continue;
        const SimTK::Vec3 moment = momentum[0] + (origin[j] - origin[i]) % momentum[1];
        const double m = SimTK::dot(hinge[i][0], moment) + SimTK::dot(hinge[i][1], momentum[1]);
        const auto ei = static_cast<Eigen::Index>(i), ej = static_cast<Eigen::Index>(j);
        drive_matrix(ei, ej) = m;
        drive_matrix(ej, ei) = m;
      }
    }
    for (std::size_t c = 0; c < n; ++c) {
      if (with_rotor)
        drive_matrix(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c)) += rotor[c];
    }
  }

  // The arm block of Simbody's own mass matrix (calcM, all mobilities): the reference for tests.
  void fill_rigid_matrix_from_calc_m() {
    model.matter().calcM(state, mass);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) {
        drive_matrix(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            mass(model.u_index(r), model.u_index(c));
      }
    }
  }

  // The arm's bias bias_a = M_ab q''_b + C(q, q') - g(q) (the inverse-dynamics residual with the
  // arm's accelerations zero, the base's prescribed and no drive torques) for the loaded
  // state realised to Velocity, after fill_drive_matrix() (its composite inertias, hinges and
  // origins). On joint j's hinge H_j:
  //   bias_j = H_j' (R_j (A_b@j - [0; g]) + Z_j)
  // With the arm's q'' zero every body moves in the base's rigid acceleration field A_b (angular
  // q''_yaw about z, linear (a_x, a_y) at the base origin; Planar's H is constant, so no H-dot
  // term), and gravity is a uniform field, so the subtree's inertial and gravity forces are its
  // composite inertia R_j times the field at j's origin; Z_j is the subtree's velocity-dependent
  // force, the sum of Simbody's per-body centrifugal forces (M a_coriolis + gyroscopic, Velocity
  // stage) shifted to j's origin. This is calcResidualForceIgnoringConstraints' result from the
  // quantities the Velocity stage and the mass matrix already hold, without its second
  // acceleration pass and the temporary it allocates per call (about 21 % of an evaluation).
  void fill_bias(const BaseKinematics& k) {
    const SimTK::SimbodyMatterSubsystem& matter = model.matter();
    const int bodies = matter.getNumBodies();
    for (int b = bodies - 1; b > 0; --b) {
      const SimTK::MobilizedBodyIndex mb(b);
      body_origin[b] = matter.getMobilizedBody(mb).getBodyOriginLocation(state);
    }
    for (int b = 1; b < bodies; ++b)
      subtree_force[b] = matter.getTotalCentrifugalForces(state, SimTK::MobilizedBodyIndex(b));
    // Children have higher indices than their parents: one inward sweep accumulates subtrees.
    for (int b = bodies - 1; b > 1; --b) {
      const int p = parent_body[b];
      if (p <= 0) continue;
      subtree_force[p][0] +=
          subtree_force[b][0] + (body_origin[b] - body_origin[p]) % subtree_force[b][1];
      subtree_force[p][1] += subtree_force[b][1];
    }
    const SimTK::Vec3 base_origin = body_origin[model.base_body().getMobilizedBodyIndex()];
    const SimTK::Vec3 alpha(0, 0, k.yaw_acceleration);
    const SimTK::Vec3 field_linear(k.ax, k.ay, gravity);  // base acceleration less g = (0, 0, -g)
    for (std::size_t j = 0; j < n; ++j) {
      const int b = joint_body_index[j];
      const SimTK::SpatialVec field(alpha, field_linear + alpha % (body_origin[b] - base_origin));
      const SimTK::SpatialVec force =
          composite[SimTK::MobilizedBodyIndex(b)] * field + subtree_force[b];
      drive_rhs(static_cast<Eigen::Index>(j)) =
          -(SimTK::dot(hinge[j][0], force[0]) + SimTK::dot(hinge[j][1], force[1]));
    }
  }

  // The equations of motion: dx/dt at (x, t).
  void derivative(const OdeState& xs, OdeState& dxdt, double t) {
    ++evaluations;
    const double* q = xs.data();
    const double* u = xs.data() + n;
    const BaseKinematics k = base->at(t);
    load(t, q, u, k);
    model.system().realize(state, SimTK::Stage::Velocity);
    fill_drive_matrix(true);
    fill_bias(k);
    for (std::size_t c = 0; c < n; ++c) {
      drive_rhs(static_cast<Eigen::Index>(c)) +=
          actuators->torque(c, t) - actuators->friction(c, u[c]);
    }
    cholesky.compute(drive_matrix);
    if (cholesky.info() != Eigen::Success) {
      singular = true;
      std::fill(dxdt.begin(), dxdt.end(), std::nan(""));
      return;
    }
    drive_solution = drive_rhs;
    cholesky.solveInPlace(drive_solution);
    for (std::size_t c = 0; c < n; ++c) {
      dxdt[c] = u[c];
      dxdt[n + c] = drive_solution(static_cast<Eigen::Index>(c));
    }
  }

  // Odeint calls a system as f(x, dxdt, t); this forwards to the equations of motion.
  struct EquationsOfMotion {
    Impl* impl;
    void operator()(const OdeState& xs, OdeState& dxdt, double t) const {
      impl->derivative(xs, dxdt, t);
    }
  };

  std::vector<double> mass_matrix_at(const std::vector<double>& q, bool drive) {
    const std::vector<double> u(n, 0.0);
    load(0, q.data(), u.data(), base->at(0));
    model.system().realize(state, SimTK::Stage::Position);
    if (drive) {
      fill_drive_matrix(true);
    } else {
      fill_rigid_matrix_from_calc_m();
    }
    std::vector<double> out(n * n);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) {
        out[r * n + c] = drive_matrix(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      }
    }
    return out;
  }

  MultibodyModel model;
  const BaseTrajectory* base;
  const ActuatorModel* actuators;
  MethodName method;
  int substeps;
  double accuracy;
  std::vector<double> rotor;
  std::size_t n;

  SimTK::State state;  // working state: loaded for every evaluation
  SimTK::Matrix mass;
  SimTK::Array_<SimTK::SpatialInertia, SimTK::MobilizedBodyIndex> composite;
  std::vector<SimTK::SpatialVec> hinge;
  std::vector<SimTK::Vec3> origin;
  std::vector<char> ancestor_or_self;  // [i * n + j]: joint i's body is on joint j's path
  std::vector<SimTK::MobilizedBodyIndex> joint_body_index;  // per channel
  std::vector<int> parent_body;                  // per MobilizedBodyIndex (-1 for Ground)
  std::vector<SimTK::Vec3> body_origin;          // per MobilizedBodyIndex, in Ground
  std::vector<SimTK::SpatialVec> subtree_force;  // per MobilizedBodyIndex: Z of fill_bias()
  double gravity = 9.80665;                      // [m/s^2] along -z
  Eigen::MatrixXd drive_matrix;
  Eigen::VectorXd drive_rhs, drive_solution;
  Eigen::LLT<Eigen::MatrixXd> cholesky;

  odeint::runge_kutta4<OdeState> rk4;
  Rk3Stepper rk3;
  Rk2Stepper rk2;
  odeint::euler<OdeState> euler;
  Dopri5 dopri5;
  Fehlberg78 fehlberg78;
  double adaptive_dt = 1e-4;  // last step size proposed by the error control [s]

  OdeState x;
  double t = 0;
  long steps = 0, evaluations = 0;
  bool singular = false;
};

SimbodySimulation::SimbodySimulation(const RobotDescription& robot, const BaseTrajectory* base,
                                     const ActuatorModel* actuators, const Settings& settings)
    : impl_(std::make_unique<Impl>(robot, base, actuators, settings)) {}

SimbodySimulation::~SimbodySimulation() = default;

const std::vector<std::string>& simulation_integrator_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& m : kMethods) v.emplace_back(m.name);
    return v;
  }();
  return names;
}

bool simulation_integrator_is_adaptive(const std::string& method) {
  return find_method(method).adaptive;
}

void SimbodySimulation::reset(const std::vector<double>& q0) {
  Impl& m = *impl_;
  std::copy(q0.begin(), q0.end(), m.x.begin());
  std::fill(m.x.begin() + static_cast<std::ptrdiff_t>(m.n), m.x.end(), 0.0);
  m.t = 0;
  m.steps = 0;
  m.evaluations = 0;
  m.singular = false;
  m.adaptive_dt = 1e-4;
}

SimbodySimulation::Advance SimbodySimulation::advance_to(double t1, char* message,
                                                         std::size_t size) {
  Impl& m = *impl_;
  const Impl::EquationsOfMotion eom{&m};
  try {
    if (!m.method.adaptive) {
      const double h = (t1 - m.t) / m.substeps;
      for (int s = 0; s < m.substeps; ++s) {
        const double ts = m.t + s * h;
        switch (m.method.method) {
          case Method::kRk4:
            m.rk4.do_step(eom, m.x, ts, h);
            break;
          case Method::kRk3:
            m.rk3.do_step(eom, m.x, ts, h);
            break;
          case Method::kRk2:
            m.rk2.do_step(eom, m.x, ts, h);
            break;
          default:
            m.euler.do_step(eom, m.x, ts, h);
            break;
        }
        ++m.steps;
      }
    } else {
      // The drive input changed at m.t: restart the error-controlled stepper there (its FSAL
      // derivative belongs to the previous tick) and step until t1 exactly.
      m.dopri5.reset();
      double t = m.t;
      int rejected = 0;
      while (t < t1) {
        const bool clipped = m.adaptive_dt >= t1 - t;
        double dt = clipped ? t1 - t : m.adaptive_dt;
        const odeint::controlled_step_result r = m.method.method == Method::kDopri5
                                                     ? m.dopri5.try_step(eom, m.x, t, dt)
                                                     : m.fehlberg78.try_step(eom, m.x, t, dt);
        if (r == odeint::success) {
          ++m.steps;
          rejected = 0;
          if (clipped) {
            t = t1;  // exactly, whatever the rounding of t + (t1 - t)
          } else {
            m.adaptive_dt = dt;  // odeint's proposal for the next step
          }
        } else {
          m.adaptive_dt = dt;
          if (++rejected > 200 || !(dt > 1e-14)) {
            std::snprintf(message, size,
                          "the error-controlled integrator made no progress at t = %.6f s", t);
            return Advance::kFailed;
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::snprintf(message, size, "%s", e.what());
    return Advance::kFailed;
  }
  m.t = t1;
  if (m.singular) {
    std::snprintf(message, size,
                  "the arm's mass matrix plus rotor inertia is singular (a massless link whose "
                  "joint has no rotor inertia?)");
    return Advance::kFailed;
  }
  return Advance::kOk;
}

void SimbodySimulation::refine(int factor) {
  Impl& m = *impl_;
  if (factor <= 1) return;
  if (!m.method.adaptive) {
    m.substeps *= factor;
    return;
  }
  const double order = m.method.method == Method::kDopri5 ? 5.0 : 8.0;
  m.accuracy = std::max(1e-14, m.accuracy / std::pow(static_cast<double>(factor), order));
  m.dopri5 =
      odeint::make_controlled(m.accuracy, m.accuracy, odeint::runge_kutta_dopri5<OdeState>());
  m.fehlberg78 =
      odeint::make_controlled(m.accuracy, m.accuracy, odeint::runge_kutta_fehlberg78<OdeState>());
}

int SimbodySimulation::substeps() const { return impl_->substeps; }
double SimbodySimulation::accuracy() const { return impl_->accuracy; }

double SimbodySimulation::time() const { return impl_->t; }

void SimbodySimulation::joint_state(std::vector<double>& q, std::vector<double>& qd) const {
  const Impl& m = *impl_;
  for (std::size_t c = 0; c < m.n; ++c) {
    q[c] = m.x[c];
    qd[c] = m.x[m.n + c];
  }
}

void SimbodySimulation::link_poses(std::vector<Eigen::Isometry3d>& poses) const {
  Impl& m = *impl_;
  m.load(m.t, m.x.data(), m.x.data() + m.n, m.base->at(m.t));
  m.model.system().realize(m.state, SimTK::Stage::Position);
  for (std::size_t l = 0; l < poses.size(); ++l) poses[l] = m.model.link_pose(m.state, l);
}

double SimbodySimulation::total_energy() const {
  Impl& m = *impl_;
  m.load(m.t, m.x.data(), m.x.data() + m.n, m.base->at(m.t));
  m.model.system().realize(m.state, SimTK::Stage::Dynamics);
  double rotor_energy = 0;
  for (std::size_t c = 0; c < m.n; ++c)
    rotor_energy += 0.5 * m.rotor[c] * m.x[m.n + c] * m.x[m.n + c];
  return m.model.system().calcEnergy(m.state) + rotor_energy;
}

long SimbodySimulation::steps() const { return impl_->steps; }
long SimbodySimulation::rhs_evaluations() const { return impl_->evaluations; }

std::vector<double> SimbodySimulation::drive_mass_matrix(const std::vector<double>& q) const {
  return impl_->mass_matrix_at(q, true);
}
std::vector<double> SimbodySimulation::rigid_mass_matrix(const std::vector<double>& q) const {
  return impl_->mass_matrix_at(q, false);
}

std::vector<double> SimbodySimulation::arm_bias(const std::vector<double>& q,
                                                const std::vector<double>& qd, double t,
                                                bool inverse_dynamics) const {
  Impl& m = *impl_;
  const BaseKinematics k = m.base->at(t);
  m.load(t, q.data(), qd.data(), k);
  m.model.system().realize(m.state, SimTK::Stage::Velocity);
  std::vector<double> out(m.n);
  if (!inverse_dynamics) {
    m.fill_drive_matrix(true);
    m.fill_bias(k);
    for (std::size_t c = 0; c < m.n; ++c) out[c] = -m.drive_rhs(static_cast<Eigen::Index>(c));
    return out;
  }
  const int nu = m.state.getNU();
  SimTK::Vector known_udot(nu, 0.0), residual;
  const int bu = m.model.base_u_index();
  known_udot[bu] = k.yaw_acceleration;
  known_udot[bu + 1] = k.ax;
  known_udot[bu + 2] = k.ay;
  m.model.matter().calcResidualForceIgnoringConstraints(m.state, SimTK::Vector(nu, 0.0),
                                                        m.model.gravity().getBodyForces(m.state),
                                                        known_udot, residual);
  for (std::size_t c = 0; c < m.n; ++c) out[c] = residual[m.model.u_index(c)];
  return out;
}

std::vector<double> SimbodySimulation::holding_torques(const std::vector<double>& q) const {
  const MultibodyModel& m = impl_->model;
  SimTK::State s = m.default_state();
  for (std::size_t c = 0; c < m.channel_count(); ++c) m.joint_body(c).setOneQ(s, 0, q[c]);
  s.setTime(0);
  m.system().realize(s, SimTK::Stage::Dynamics);
  // Residual of M*udot + C - f_applied with udot = 0, velocities 0 and gravity the only applied
  // force: the mobility forces that must be added to hold still.
  SimTK::Vector residual;
  m.matter().calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0),
                                                  m.gravity().getBodyForces(s),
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
