#include "mobile_manipulator_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "simtune/error.hpp"
#include "simtune/log.hpp"

namespace simtune::mobile_manipulator {
namespace {

constexpr double kPi = 3.141592653589793;

// The explicit parameter wins over the scenario, the scenario over the schema default.
double resolve_real(const Parameters& p, const std::string& key, std::optional<double> scenario) {
  if (!p.entry(key).defaulted || !scenario) return p.real(key);
  return *scenario;
}
std::array<double, 3> resolve_triple(const Parameters& p, const std::string& key,
                                     std::optional<std::array<double, 3>> scenario) {
  if (p.entry(key).defaulted && scenario) return *scenario;
  const auto& v = p.reals(key);
  if (v.size() != 3)
    throw ParameterError(key, "expected 3 numbers [x, y, z], found " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

}  // namespace

Schema MobileManipulatorPlant::schema() {
  Schema s;
  s.path("model", std::nullopt,
         "robot URDF (revolute/continuous/fixed joints; the root link is the prescribed base)");
  s.path("scenario", std::nullopt,
         "scenario YAML: base motion, joint references, events, payload (docs/plant.md)");
  s.choice("reference_mode", "scenario", {"scenario", "hold"},
           "scenario: follow the scenario's joint schedule; hold: reference = the initial pose "
           "throughout (base motion still from the scenario)");
  s.string("payload.link", std::string("payload"),
           "URDF link whose inertial and collision box are set from payload.*; empty = none");
  s.real("payload.mass", 3.5, "payload mass (the drill; scenario may set it)")
      .with_unit("kg")
      .with_bounds(0.0, 50.0);
  s.real_list("payload.com", std::vector<double>{0.0, 0.0, 0.12},
              "payload centre of mass in the payload link frame (scenario may set it)")
      .with_unit("m");
  s.real_list("payload.size", std::vector<double>{0.08, 0.22, 0.25},
              "payload box edges, centred on the CoM: inertia (solid box) and collision shape")
      .with_unit("m")
      .with_bounds(0.0, 2.0);
  s.real("link_mass_scale", 1.0,
         "multiplies the mass and inertia of every link except the payload link (to test a "
         "controller's model against a heavier or lighter robot)")
      .with_bounds(0.01, 100.0);
  s.real("control_rate", 1000.0, "control rate: step() advances 1/control_rate with ZOH effort")
      .with_unit("Hz")
      .with_bounds(1.0, 1e5);
  s.real("gravity", 9.80665, "gravitational acceleration along -z")
      .with_unit("m/s^2")
      .with_bounds(0.0, 100.0);
  s.choice("fixed_joints", "merge", {"merge", "weld"},
           "merge: links on fixed joints join their parent's body (same physics, faster); weld: "
           "one Simbody body per link on a Weld");
  s.choice("integrator.method", "rk4", simulation_integrator_names(),
           "integrator of the arm's equations of motion: fixed-step rk4, rk3, rk2, euler "
           "(integrator.substeps steps per control tick) or error-controlled dopri5, rkf78 "
           "(integrator.accuracy)");
  s.integer("integrator.substeps", 1, "fixed-step methods: integrator steps per control tick")
      .with_bounds(1, 1000);
  s.real("integrator.accuracy", 1e-6,
         "error-controlled methods: relative and absolute tolerance of each step")
      .with_bounds(1e-14, 1e-1);
  s.real_list("actuator.effort_limit", std::vector<double>{},
              "symmetric torque saturation per joint; empty = the URDF <limit effort>")
      .with_unit("N*m")
      .with_bounds(0.0, 1e6);
  s.real("actuator.lag", 0.003, "time constant of the first-order torque lag; 0 = none")
      .with_unit("s")
      .with_bounds(0.0, 1.0);
  s.integer("sensor.delay_ticks", 1, "measurement delay in control ticks").with_bounds(0, 100);
  s.real("sensor.quantisation", 2 * kPi / (1 << 20),
         "encoder resolution (default 20 bits per turn); 0 = none")
      .with_unit("rad")
      .with_bounds(0.0, 1.0);
  s.real("sensor.noise_std", 0.0, "standard deviation of Gaussian position noise (seeded)")
      .with_unit("rad")
      .with_bounds(0.0, 1.0);
  s.choice("sensor.velocity", "difference", {"difference", "true"},
           "measured velocity: backward difference of measured positions, or the delayed true "
           "velocity");
  s.real("imu.rate", 0.0,
         "base IMU sample rate, on whole control ticks (samples are held in between); 0 = every "
         "control tick")
      .with_unit("Hz")
      .with_bounds(0.0, 1e5);
  s.integer("imu.delay_ticks", 1, "base IMU measurement delay in control ticks")
      .with_bounds(0, 100);
  s.real("imu.accel_noise_std", 0.0,
         "standard deviation of the accelerometer's Gaussian noise per axis (seeded)")
      .with_unit("m/s^2")
      .with_bounds(0.0, 100.0);
  s.real("imu.gyro_noise_std", 0.0,
         "standard deviation of the gyroscope's Gaussian noise per axis (seeded)")
      .with_unit("rad/s")
      .with_bounds(0.0, 10.0);
  s.real_list("imu.accel_bias", std::vector<double>{0.0, 0.0, 0.0},
              "constant accelerometer bias (x, y, z in the base frame)")
      .with_unit("m/s^2")
      .with_bounds(-100.0, 100.0);
  s.real_list("imu.gyro_bias", std::vector<double>{0.0, 0.0, 0.0},
              "constant gyroscope bias (x, y, z in the base frame)")
      .with_unit("rad/s")
      .with_bounds(-10.0, 10.0);
  s.choice("imu.angular_acceleration", "difference", {"difference", "channel"},
           "imu.angular_accel_z: difference of successive gyro samples, or its own channel (the "
           "exact value, delayed, with imu.angular_accel_noise_std)");
  s.real("imu.angular_accel_noise_std", 0.0,
         "channel mode: standard deviation of the angular-acceleration channel's noise (seeded)")
      .with_unit("rad/s^2")
      .with_bounds(0.0, 1000.0);
  s.real_list("friction.viscous", std::vector<double>{2.0, 2.0, 2.0, 0.5, 0.5, 0.5},
              "viscous joint friction per joint (one value = all joints)")
      .with_unit("N*m*s/rad")
      .with_bounds(0.0, 1e4);
  s.real_list("friction.coulomb", std::vector<double>{3.0, 3.0, 3.0, 1.0, 1.0, 1.0},
              "Coulomb joint friction per joint (one value = all joints)")
      .with_unit("N*m")
      .with_bounds(0.0, 1e4);
  s.real("friction.smoothing_velocity", 0.01,
         "Coulomb friction is coulomb * tanh(qd / this) (smooth for the integrator)")
      .with_unit("rad/s")
      .with_bounds(1e-6, 10.0);
  s.real_list("rotor_inertia", std::vector<double>{0.1},
              "reflected rotor inertia (armature) n^2*J per joint, on that joint's own diagonal of "
              "the mass matrix (one value = all joints)")
      .with_unit("kg*m^2")
      .with_bounds(0.0, 100.0);
  s.real("collision.rate", 100.0, "clearance checks per second; 0 = monitor off")
      .with_unit("Hz")
      .with_bounds(0.0, 1e5);
  s.boolean("collision.stop_on_contact", false,
            "end the episode with StepCode::kCollision at the first contact");
  s.real("divergence.joint_margin", 0.5,
         "the plant's own divergence guard: a joint's true position this far past its URDF "
         "limit ends the episode (the model has no end stops); tighter than the episode's "
         "divergence_margin, which guards any plant")
      .with_unit("rad")
      .with_bounds(0.0, 1e3);
  return s;
}

MobileManipulatorPlant::MobileManipulatorPlant(const Parameters& params) {
  robot_ = load_robot_description(params.string("model"));
  const std::size_t n = robot_.actuated_joints.size();
  if (n == 0) throw ParameterError("model", robot_.file + ": the robot has no revolute joints");

  info_.name = "simbody.mobile_manipulator";
  const auto& limits = params.reals("actuator.effort_limit");
  if (!limits.empty() && limits.size() != 1 && limits.size() != n) {
    throw ParameterError(
        "actuator.effort_limit",
        "expected 1 or " + std::to_string(n) + " values, found " + std::to_string(limits.size()));
  }
  for (std::size_t c = 0; c < n; ++c) {
    const Joint& j = robot_.joints[robot_.actuated_joints[c]];
    ChannelInfo ch;
    ch.name = j.name;
    ch.effort_limit = limits.empty() ? j.effort : limits[limits.size() == 1 ? 0 : c];
    if (!(ch.effort_limit > 0)) {
      throw ParameterError("actuator.effort_limit",
                           "joint '" + j.name + "' has no effort limit in " + robot_.file +
                               "; add <limit effort=...> or set actuator.effort_limit");
    }
    ch.position_min = j.lower;
    ch.position_max = j.upper;
    ch.velocity_limit = j.velocity;
    info_.channels.push_back(ch);
  }
  period_ = 1.0 / params.real("control_rate");
  info_.control_period = period_;

  scenario_ = load_scenario(params.string("scenario"), info_.channels);
  info_.duration = scenario_.duration;
  info_.events = scenario_.events;
  reference_mode_ =
      params.string("reference_mode") == "hold" ? ReferenceMode::kHold : ReferenceMode::kScenario;

  // Link masses scaled (the payload link keeps its own mass, set below).
  const double mass_scale = params.real("link_mass_scale");
  const int payload_index =
      params.string("payload.link").empty() ? -1 : robot_.find_link(params.string("payload.link"));
  for (std::size_t l = 0; l < robot_.links.size(); ++l) {
    if (static_cast<int>(l) == payload_index) continue;
    robot_.links[l].inertial.mass *= mass_scale;
    robot_.links[l].inertial.inertia_about_com *= mass_scale;
  }

  // Payload: replace the payload link's inertial and collision box.
  const std::string& payload_link = params.string("payload.link");
  if (payload_link.empty()) {
    // No payload link: the URDF's links stay as written and no payload is reported. A payload
    // value given anyway would be silently ignored, so it is an error.
    for (const char* key : {"payload.mass", "payload.com", "payload.size"}) {
      if (!params.entry(key).defaulted) {
        throw ParameterError(key, std::string(key) +
                                      " is set but payload.link is \"\" (no payload link); name "
                                      "the link to load, or remove " +
                                      key);
      }
    }
    if (scenario_.payload.mass || scenario_.payload.com || scenario_.payload.size) {
      throw ParameterError("payload.link", "scenario " + scenario_.file +
                                               " sets a payload but payload.link is \"\" (no "
                                               "payload link); name the link to load it into");
    }
  } else {
    const int link = robot_.find_link(payload_link);
    if (link < 0) {
      throw ParameterError("payload.link", "link '" + payload_link + "' is not in " + robot_.file +
                                               "; use an existing link or \"\" for no payload");
    }
    has_payload_ = true;
    payload_mass_ = resolve_real(params, "payload.mass", scenario_.payload.mass);
    if (payload_mass_ < 0 || payload_mass_ > 50) {
      throw ParameterError("payload.mass", "payload mass must lie in [0, 50] kg");
    }
    const auto com = resolve_triple(params, "payload.com", scenario_.payload.com);
    const auto size = resolve_triple(params, "payload.size", scenario_.payload.size);
    set_box_payload(robot_.links[link], payload_mass_, Eigen::Vector3d(com[0], com[1], com[2]),
                    Eigen::Vector3d(size[0], size[1], size[2]));
  }

  ActuatorModel::Config ac;
  for (const auto& ch : info_.channels) ac.effort_limit.push_back(ch.effort_limit);
  ac.lag = params.real("actuator.lag");
  ac.viscous = params.reals_for("friction.viscous", n);
  ac.coulomb = params.reals_for("friction.coulomb", n);
  ac.smoothing_velocity = params.real("friction.smoothing_velocity");
  actuators_ = ActuatorModel(ac);

  SensorModel::Config sc;
  sc.channels = n;
  sc.delay_ticks = static_cast<std::size_t>(params.integer("sensor.delay_ticks"));
  sc.quantisation = params.real("sensor.quantisation");
  sc.noise_std = params.real("sensor.noise_std");
  sc.velocity = params.string("sensor.velocity") == "true" ? VelocitySource::kTrue
                                                           : VelocitySource::kDifference;
  sc.period = period_;
  sensor_ = SensorModel(sc);
  for (std::size_t c = 0; c < n; ++c) {
    info_.channels[c].position_resolution = sc.quantisation;
    info_.channels[c].position_noise = sc.noise_std;
    info_.channels[c].breakaway_effort = ac.coulomb[c];
  }

  ImuModel::Config ic;
  ic.period = period_;
  const double imu_rate = params.real("imu.rate");
  ic.every_ticks = imu_rate > 0
                       ? std::max<std::size_t>(
                             1, static_cast<std::size_t>(std::llround(1.0 / (imu_rate * period_))))
                       : 1;
  ic.delay_ticks = static_cast<std::size_t>(params.integer("imu.delay_ticks"));
  ic.gravity = params.real("gravity");
  ic.accel_noise_std = params.real("imu.accel_noise_std");
  ic.gyro_noise_std = params.real("imu.gyro_noise_std");
  ic.angular_accel_noise_std = params.real("imu.angular_accel_noise_std");
  for (const char* key : {"imu.accel_bias", "imu.gyro_bias"}) {
    const auto& v = params.reals(key);
    if (v.size() != 3)
      throw ParameterError(key, std::string(key) + ": expected 3 numbers [x, y, z], found " +
                                    std::to_string(v.size()));
    auto& bias = std::string(key) == "imu.accel_bias" ? ic.accel_bias : ic.gyro_bias;
    std::copy(v.begin(), v.end(), bias.begin());
  }
  ic.angular_acceleration = params.string("imu.angular_acceleration") == "channel"
                                ? AngularAcceleration::kChannel
                                : AngularAcceleration::kDifference;
  imu_ = ImuModel(ic);

  integrator_method_ = params.string("integrator.method");
  accuracy_ = params.real("integrator.accuracy");
  substeps_ = static_cast<int>(params.integer("integrator.substeps"));
  SimbodySimulation::Settings settings;
  settings.method = integrator_method_;
  settings.accuracy = accuracy_;
  settings.substeps = substeps_;
  settings.gravity = params.real("gravity");
  settings.rotor_inertia = params.reals_for("rotor_inertia", n);
  settings.merge_fixed_joints = params.string("fixed_joints") == "merge";
  simulation_ = std::make_unique<SimbodySimulation>(robot_, &scenario_.base, &actuators_, settings);
  model_limit_margin_ = params.real("divergence.joint_margin");

  const double collision_rate = params.real("collision.rate");
  stop_on_contact_ = params.boolean("collision.stop_on_contact");
  if (collision_rate > 0) {
    collisions_ = std::make_unique<CollisionMonitor>(robot_);
    collision_every_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround(1.0 / (collision_rate * period_))));
  }

  // Measured signals (a controller may read them): the base IMU.
  extra_imu_ = info_.extra_names.size();
  for (const char* name : ImuModel::signal_names()) info_.extra_names.emplace_back(name);
  // Ground truth (traces, objectives, reports; never a controller).
  truth_base_ = info_.truth_names.size();
  for (const char* name : {"base_x", "base_y", "base_yaw", "base_vx", "base_vy", "base_yaw_rate",
                           "base_ax", "base_ay", "base_yaw_acceleration"}) {
    info_.truth_names.emplace_back(name);
  }
  truth_payload_ = info_.truth_names.size();
  if (has_payload_) info_.truth_names.emplace_back("payload_mass");
  truth_clearance_ = info_.truth_names.size();
  if (collisions_) info_.truth_names.emplace_back("clearance");
  truth_torque_ = info_.truth_names.size();
  for (const auto& ch : info_.channels) info_.truth_names.push_back("torque." + ch.name);
  truth_q_ = info_.truth_names.size();
  for (const auto& ch : info_.channels) info_.truth_names.push_back("q_true." + ch.name);
  truth_qd_ = info_.truth_names.size();
  for (const auto& ch : info_.channels) info_.truth_names.push_back("qd_true." + ch.name);

  q_true_.assign(n, 0.0);
  qd_true_.assign(n, 0.0);
  link_poses_.assign(robot_.links.size(), Eigen::Isometry3d::Identity());
  reset(0);
}

MobileManipulatorPlant::~MobileManipulatorPlant() = default;

bool MobileManipulatorPlant::refine_numerics(int factor) {
  if (factor < 1) return false;
  simulation_->refine(factor);
  substeps_ = simulation_->substeps();
  accuracy_ = simulation_->accuracy();
  return true;
}

void MobileManipulatorPlant::reset(std::uint64_t seed) {
  actuators_.reset();
  simulation_->reset(scenario_.initial_pose);
  tick_ = 0;
  failure_ = {};
  wall_ = {};
  simulation_->joint_state(q_true_, qd_true_);
  sensor_.reset(seed, q_true_, qd_true_);
  imu_.reset(seed, scenario_.base.at(0.0));
  clearance_ = 1e300;
  if (collisions_) {
    collisions_->reset();
    check_collisions();
  }
}

void MobileManipulatorPlant::check_collisions() {
  simulation_->link_poses(link_poses_);
  clearance_ = collisions_->check(simulation_->time(), link_poses_);
}

StepStatus MobileManipulatorPlant::fail(StepCode code, const char* detail) {
  failure_ = {code, detail};
  return failure_;
}

StepStatus MobileManipulatorPlant::step(std::span<const double> effort) {
  if (!failure_.ok()) return failure_;  // a failed episode stays failed until reset()
  const auto wall_start = std::chrono::steady_clock::now();
  const std::size_t n = info_.channels.size();
  if (effort.size() != n) return fail(StepCode::kPlantError, "effort has the wrong channel count");
  for (std::size_t c = 0; c < n; ++c) {
    if (!std::isfinite(effort[c])) return fail(StepCode::kNonFinite, "effort is not finite");
  }
  const double t0 = static_cast<double>(tick_) * period_;
  const double t1 = static_cast<double>(tick_ + 1) * period_;
  actuators_.begin_tick(t0, effort.data());
  if (simulation_->advance_to(t1, detail_, sizeof(detail_)) != SimbodySimulation::Advance::kOk) {
    return fail(StepCode::kIntegrator, detail_);
  }
  ++tick_;
  simulation_->joint_state(q_true_, qd_true_);
  for (std::size_t c = 0; c < n; ++c) {
    if (!std::isfinite(q_true_[c]) || !std::isfinite(qd_true_[c])) {
      return fail(StepCode::kNonFinite, "joint state is not finite");
    }
    const ChannelInfo& ch = info_.channels[c];
    if (q_true_[c] < ch.position_min - model_limit_margin_ ||
        q_true_[c] > ch.position_max + model_limit_margin_) {
      std::snprintf(detail_, sizeof(detail_), "joint %s at %.3f rad is far outside [%.3f, %.3f]",
                    ch.name.c_str(), q_true_[c], ch.position_min, ch.position_max);
      return fail(StepCode::kJointLimit, detail_);
    }
  }
  sensor_.sample(q_true_, qd_true_);
  imu_.sample(tick_, scenario_.base.at(t1));
  if (collisions_ && tick_ % collision_every_ == 0) {
    check_collisions();
    if (stop_on_contact_ && clearance_ <= 0) {
      std::snprintf(detail_, sizeof(detail_), "contact between %s and %s",
                    collisions_->first_contact_a().c_str(), collisions_->first_contact_b().c_str());
      return fail(StepCode::kCollision, detail_);
    }
  }
  wall_ += std::chrono::steady_clock::now() - wall_start;
  return {};
}

void MobileManipulatorPlant::observe(Observation& out) const {
  const std::size_t n = info_.channels.size();
  if (out.q.size() != n || out.qdd_ref.size() != n || out.extras.size() != info_.extra_names.size())
    out.resize(info_);
  const double t = static_cast<double>(tick_) * period_;
  out.time = t;
  const auto& q = sensor_.q();
  const auto& qd = sensor_.qd();
  for (std::size_t c = 0; c < n; ++c) {
    out.q[c] = q[c];
    out.qd[c] = qd[c];
    if (reference_mode_ == ReferenceMode::kHold) {
      out.q_ref[c] = scenario_.initial_pose[c];
      out.qd_ref[c] = 0;
      out.qdd_ref[c] = 0;
    } else {
      scenario_.joints[c].at(t, out.q_ref[c], out.qd_ref[c], out.qdd_ref[c]);
    }
  }
  const auto& imu = imu_.measured();
  std::copy(imu.begin(), imu.end(), out.extras.begin() + static_cast<std::ptrdiff_t>(extra_imu_));
}

void MobileManipulatorPlant::observe_truth(std::span<double> out) const {
  if (out.size() != info_.truth_names.size()) return;
  const std::size_t n = info_.channels.size();
  const double t = static_cast<double>(tick_) * period_;
  for (std::size_t c = 0; c < n; ++c) {
    out[truth_torque_ + c] = actuators_.torque(c, t);
    out[truth_q_ + c] = q_true_[c];
    out[truth_qd_ + c] = qd_true_[c];
  }
  const BaseKinematics k = scenario_.base.at(t);
  const double base[] = {k.pose.x, k.pose.y, k.pose.yaw,        k.vx, k.vy, k.yaw_rate,
                         k.ax,     k.ay,     k.yaw_acceleration};
  std::copy(std::begin(base), std::end(base),
            out.begin() + static_cast<std::ptrdiff_t>(truth_base_));
  if (has_payload()) out[truth_payload_] = payload_mass_;
  if (collisions_) out[truth_clearance_] = clearance_;
}

nlohmann::json MobileManipulatorPlant::episode_stats() const {
  nlohmann::json j;
  j["ticks"] = tick_;
  j["simulated_time_s"] = static_cast<double>(tick_) * period_;
  j["integrator"] = integrator_method_;
  if (simulation_integrator_is_adaptive(integrator_method_)) {
    j["accuracy"] = accuracy_;
  } else {
    j["substeps"] = substeps_;
  }
  j["steps"] = simulation_->steps();
  j["rhs_evaluations"] = simulation_->rhs_evaluations();
  j["wall_time_s"] = std::chrono::duration<double>(wall_).count();
  if (has_payload()) j["payload_mass_kg"] = payload_mass_;
  if (collisions_) {
    j["min_clearance_m"] = collisions_->min_clearance();
    j["collision_pairs"] = collisions_->pair_count();
    if (collisions_->in_contact()) {
      j["first_contact"] = {{"time_s", collisions_->first_contact_time()},
                            {"body_a", collisions_->first_contact_a()},
                            {"body_b", collisions_->first_contact_b()}};
    } else {
      j["first_contact"] = nullptr;
    }
  }
  if (!failure_.ok()) j["failure"] = failure_.detail;
  return j;
}

}  // namespace simtune::mobile_manipulator
