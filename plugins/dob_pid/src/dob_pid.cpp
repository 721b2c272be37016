#include "dob_pid.hpp"

#include <algorithm>
#include <cmath>

#include "law_settings.hpp"
#include "seeded_gains.hpp"
#include "simtune/error.hpp"

namespace simtune::dob_pid {

Schema DobPid::schema() {
  Schema s;
  pid_law::add_seeded_gain_parameters(s);
  s.real_list("bandwidth", std::vector<double>{50.0},
              "bandwidth g of the observer's Q-filter g / (s + g), per joint")
      .with_unit("rad/s")
      .with_bounds(0.1, 1e4)
      .make_tunable(Scale::kLog);
  s.real_list("nominal_inertia", std::vector<double>{},
              "nominal inertia J_n per joint; empty = the diagonal of the model's M(q) + I_r at "
              "the measured q (needs model)")
      .with_unit("kg*m^2")
      .with_bounds(1e-6, 1e4);
  robot_model::add_model_parameters(s, /*model_optional=*/true);
  pid_law::add_law_parameters(s);
  return s;
}

DobPid::DobPid(const Parameters& params) : params_(params) {
  const bool given = !params_.reals("nominal_inertia").empty();
  const bool has_model = !params_.string("model").empty();
  if (!given && !has_model)
    throw ParameterError("nominal_inertia",
                         "dob_pid needs a nominal inertia per joint: give nominal_inertia, or a "
                         "model (URDF) whose mass matrix diagonal is used");
  if (!given)
    model_ = std::make_unique<robot_model::RobotModel>(robot_model::read_model_belief(params_));
}

void DobPid::bind(const PlantInfo& info, std::span<const std::size_t> channels) {
  channels_.assign(channels.begin(), channels.end());
  names_ = pid_law::owned_names(info, channels);
  const std::size_t n = channels_.size();
  if (model_) map_ = robot_model::map_joints(*model_, info, channels, "dob_pid");
  gains_ = pid_law::read_seeded_gains(params_, names_);
  std::vector<LinearGains> law_gains = gains_;
  for (auto& g : law_gains)
    if (!(g.kp > 0)) g = {1.0, 0.0, 1.0};
  // The PID's own output limit is the joint's: the observer's term is added after it, and the sum
  // is saturated at the effort limit.
  const auto settings = pid_law::read_law_settings(params_, info, channels_, law_gains);
  laws_.clear();
  for (const auto& s : settings) laws_.emplace_back(s);
  bandwidth_ = params_.reals_for("bandwidth", n);
  alpha_.resize(n);
  for (std::size_t j = 0; j < n; ++j)
    alpha_[j] = 1.0 - std::exp(-bandwidth_[j] * info.control_period);
  given_inertia_ = model_ ? std::vector<double>(n, 0.0) : params_.reals_for("nominal_inertia", n);
  limit_.clear();
  for (std::size_t c : channels_) limit_.push_back(info.channels[c].effort_limit);
  for (auto* v : {&w_, &previous_u_, &estimate_, &inertia_, &pid_, &u_, &error_}) v->assign(n, 0.0);
  const std::size_t m = model_ ? model_->dof() : 0;
  q_.assign(m, 0.0);
  mass_.assign(m, 0.0);
}

void DobPid::reset() {
  for (auto& law : laws_) law.reset();
  for (auto* v : {&w_, &previous_u_, &estimate_, &pid_, &u_, &error_})
    std::fill(v->begin(), v->end(), 0.0);
  first_ = true;
}

void DobPid::update(const Observation& obs, std::span<double> effort) {
  if (model_) {
    const std::size_t m = model_->dof();
    for (std::size_t k = 0; k < m; ++k) q_[k] = obs.q[map_.channel_of_joint[k]];
    model_->mass_matrix_diagonal(q_.data(), mass_.data());
    for (std::size_t j = 0; j < channels_.size(); ++j) inertia_[j] = mass_[map_.joint_of_owned[j]];
  } else {
    inertia_ = given_inertia_;
  }
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t c = channels_[j];
    const double g = bandwidth_[j], jn = inertia_[j];
    const double x = previous_u_[j] + g * jn * obs.qd[c];
    // The first tick starts the filter at its input with no estimate (no history of u yet).
    w_[j] = first_ ? g * jn * obs.qd[c] : w_[j] + alpha_[j] * (x - w_[j]);
    estimate_[j] = w_[j] - g * jn * obs.qd[c];
    const pid_law::ChannelSignals signals{obs.q[c], obs.qd[c], obs.q_ref[c], obs.qd_ref[c]};
    const pid_law::LawTerms t =
        laws_[j].step(signals, gains_[j].kp, gains_[j].ki, gains_[j].kd, estimate_[j]);
    error_[j] = t.error;
    pid_[j] = t.u - estimate_[j];
    u_[j] = std::clamp(t.u, -limit_[j], limit_[j]);
    previous_u_[j] = u_[j];
    effort[c] = u_[j];
  }
  first_ = false;
}

std::vector<std::string> DobPid::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& n : names_)
    for (const char* term : {".e", ".pid", ".d_hat", ".j_n", ".u"}) names.push_back(n + term);
  return names;
}

void DobPid::telemetry(std::span<double> out) const {
  std::size_t i = 0;
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    out[i++] = error_[j];
    out[i++] = pid_[j];
    out[i++] = estimate_[j];
    out[i++] = inertia_[j];
    out[i++] = u_[j];
  }
}

std::optional<LinearGains> DobPid::linear_gains(const std::string& channel) const {
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (names_[j] == channel) return gains_[j];
  return std::nullopt;
}

}  // namespace simtune::dob_pid
