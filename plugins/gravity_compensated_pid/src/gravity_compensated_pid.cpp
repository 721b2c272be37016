#include "gravity_compensated_pid.hpp"

#include "law_settings.hpp"
#include "seeded_gains.hpp"

namespace simtune::gravity_compensated_pid {

Schema GravityCompensatedPid::schema() {
  Schema s;
  pid_law::add_seeded_gain_parameters(s);
  robot_model::add_model_parameters(s);
  s.boolean("base_feed_forward", false,
            "add the model's torques for the base motion the plant's IMU measures "
            "(imu.accel_x, imu.accel_y, imu.gyro_z, imu.angular_accel_z)");
  pid_law::add_law_parameters(s);
  return s;
}

GravityCompensatedPid::GravityCompensatedPid(const Parameters& params) : params_(params) {
  model_ = std::make_unique<robot_model::RobotModel>(robot_model::read_model_belief(params_));
  base_feed_forward_ = params_.boolean("base_feed_forward");
}

void GravityCompensatedPid::bind(const PlantInfo& info, std::span<const std::size_t> channels) {
  channels_.assign(channels.begin(), channels.end());
  names_ = pid_law::owned_names(info, channels);
  map_ = robot_model::map_joints(*model_, info, channels, "gravity_compensated_pid");
  if (base_feed_forward_) imu_.bind(info, "base_feed_forward", "gravity_compensated_pid");
  gains_ = pid_law::read_seeded_gains(params_, names_);
  // The law's gain-dependent settings (derivative.n, automatic tracking time) need kp > 0; with
  // kp = 0 (pure gravity compensation) they are set up with unit placeholder gains.
  std::vector<LinearGains> law_gains = gains_;
  for (auto& g : law_gains)
    if (!(g.kp > 0)) g = {1.0, 0.0, 1.0};
  const auto settings = pid_law::read_law_settings(params_, info, channels_, law_gains);
  laws_.clear();
  for (const auto& s : settings) laws_.emplace_back(s);
  terms_.assign(channels_.size(), pid_law::LawTerms{});
  const std::size_t m = model_->dof();
  q_.assign(m, 0.0);
  qd_.assign(m, 0.0);
  feed_forward_.assign(m, 0.0);
}

void GravityCompensatedPid::reset() {
  for (auto& law : laws_) law.reset();
  for (auto& t : terms_) t = pid_law::LawTerms{};
}

void GravityCompensatedPid::update(const Observation& obs, std::span<double> effort) {
  const std::size_t m = model_->dof();
  for (std::size_t k = 0; k < m; ++k) {
    q_[k] = obs.q[map_.channel_of_joint[k]];
    qd_[k] = obs.qd[map_.channel_of_joint[k]];
  }
  if (base_feed_forward_) {
    model_->gravity_plus_base_torques(q_.data(), qd_.data(), imu_.read(obs), feed_forward_.data());
  } else {
    model_->gravity(q_.data(), feed_forward_.data());
  }
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t c = channels_[j], k = map_.joint_of_owned[j];
    const pid_law::ChannelSignals signals{obs.q[c], obs.qd[c], obs.q_ref[c], obs.qd_ref[c]};
    terms_[j] = laws_[j].step(signals, gains_[j].kp, gains_[j].ki, gains_[j].kd, feed_forward_[k]);
    effort[c] = terms_[j].u;
  }
}

std::vector<std::string> GravityCompensatedPid::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& n : names_) {
    for (const char* term : {".e", ".p", ".i", ".d", ".ff", ".u"}) names.push_back(n + term);
  }
  return names;
}

void GravityCompensatedPid::telemetry(std::span<double> out) const {
  std::size_t i = 0;
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const auto& t = terms_[j];
    const std::size_t k = map_.joint_of_owned[j];
    out[i++] = t.error;
    out[i++] = t.p;
    out[i++] = t.i;
    out[i++] = t.d;
    out[i++] = feed_forward_[k];
    out[i++] = t.u;
  }
}

std::optional<LinearGains> GravityCompensatedPid::linear_gains(const std::string& channel) const {
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (names_[j] == channel) return gains_[j];
  return std::nullopt;
}

}  // namespace simtune::gravity_compensated_pid
