#include "gravity_estimating_pd.hpp"

#include <algorithm>
#include <cmath>
#include <simtune/error.hpp>

namespace example {

simtune::Schema GravityEstimatingPd::schema() {
  simtune::Schema s;
  // Per-joint lists: one value for every owned joint, or one value per joint in channel order.
  s.real_list("kp", std::vector<double>{100.0},
              "proportional gain (absolute, or a multiple of init.kp when relative)")
      .with_unit("N*m/rad")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(simtune::Scale::kLog)
      .with_relative_to("kp");
  s.real_list("kd", std::vector<double>{10.0},
              "derivative gain on the velocity error (absolute, or a multiple of init.kd)")
      .with_unit("N*m*s/rad")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(simtune::Scale::kLog)
      .with_relative_to("kd");
  s.boolean("relative", false, "kp and kd are multiples of init.kp and init.kd");
  // Filled by a tune stage with seed_from_baseline: the linear gains of the controller this one
  // replaces (e.g. the Ziegler-Nichols PID).
  s.real_list("init.kp", std::vector<double>{0.0}, "baseline kp that a relative kp multiplies")
      .with_unit("N*m/rad")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kp");
  s.real_list("init.kd", std::vector<double>{0.0}, "baseline kd that a relative kd multiplies")
      .with_unit("N*m*s/rad")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kd");
  // Nested YAML: gravity: {enabled: true, time_constant: 0.5, ...}.
  s.boolean("gravity.enabled", true, "learn the static torque on line (off: a plain PD)");
  s.real("gravity.time_constant", 0.5, "time constant T of the estimate")
      .with_unit("s")
      .with_bounds(1e-3, 1e4)
      .make_tunable(simtune::Scale::kLog);
  s.real("gravity.still_velocity", 0.2,
         "the estimate adapts only while |measured velocity| is at most this")
      .with_unit("rad/s")
      .with_bounds(0.0, std::nullopt);
  s.real("gravity.limit", 0.8, "|estimate| is clamped to this fraction of the effort limit")
      .with_bounds(0.0, 1.0);
  return s;
}

GravityEstimatingPd::GravityEstimatingPd(const simtune::Parameters& params)
    : params_(params),
      estimate_enabled_(params.boolean("gravity.enabled")),
      time_constant_(params.real("gravity.time_constant")),
      still_velocity_(params.real("gravity.still_velocity")),
      estimate_limit_fraction_(params.real("gravity.limit")),
      relative_(params.boolean("relative")) {
  // Values are already typed and inside their bounds; combinations that need the number of
  // joints (per-joint lists, relative gains) are checked in bind().
}

void GravityEstimatingPd::bind(const simtune::PlantInfo& info,
                               std::span<const std::size_t> channels) {
  const std::size_t n = channels.size();
  // reals_for broadcasts one value to n joints and names the key if a list has another length.
  const auto kp = params_.reals_for("kp", n);
  const auto kd = params_.reals_for("kd", n);
  const auto init_kp = params_.reals_for("init.kp", n);
  const auto init_kd = params_.reals_for("init.kd", n);
  if (relative_) {
    for (std::size_t j = 0; j < n; ++j)
      if (!(init_kp[j] > 0))
        throw simtune::ParameterError(
            "init.kp", "relative gains need init.kp > 0 for joint '" +
                           info.channels.at(channels[j]).name +
                           "' (seed the candidate from a baseline with seed_from_baseline: true, "
                           "or give init.kp)");
  }
  gain_ = info.control_period / time_constant_;
  if (estimate_enabled_ && gain_ > 0.1)
    throw simtune::ParameterError("gravity.time_constant",
                                  "gravity.time_constant " + std::to_string(time_constant_) +
                                      " s is shorter than 10 control periods (" +
                                      std::to_string(10 * info.control_period) +
                                      " s); the estimate would oscillate");
  joints_.assign(n, Joint{});
  for (std::size_t j = 0; j < n; ++j) {
    Joint& joint = joints_[j];
    joint.channel = channels[j];
    joint.name = info.channels.at(channels[j]).name;
    joint.kp = relative_ ? kp[j] * init_kp[j] : kp[j];
    joint.kd = relative_ ? kd[j] * init_kd[j] : kd[j];
    joint.effort_limit = info.channels[channels[j]].effort_limit;
    joint.estimate_limit = estimate_limit_fraction_ * joint.effort_limit;
  }
}

void GravityEstimatingPd::reset() {
  for (auto& joint : joints_) joint.estimate = 0;
}

void GravityEstimatingPd::update(const simtune::Observation& obs, std::span<double> effort) {
  // Runs every control tick: no allocation, no I/O, no exceptions.
  for (auto& joint : joints_) {
    const std::size_t c = joint.channel;
    const double pd = joint.kp * (obs.q_ref[c] - obs.q[c]) + joint.kd * (obs.qd_ref[c] - obs.qd[c]);
    const double u = pd + joint.estimate;
    effort[c] = u;
    const bool still = std::abs(obs.qd[c]) <= still_velocity_;
    const bool saturated = joint.effort_limit > 0 && std::abs(u) >= joint.effort_limit;
    if (estimate_enabled_ && still && !saturated)
      joint.estimate =
          std::clamp(joint.estimate + gain_ * pd, -joint.estimate_limit, joint.estimate_limit);
  }
}

std::vector<std::string> GravityEstimatingPd::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& joint : joints_) names.push_back(joint.name + ".gravity_estimate");
  return names;
}

void GravityEstimatingPd::telemetry(std::span<double> out) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) out[j] = joints_[j].estimate;
}

std::optional<simtune::LinearGains> GravityEstimatingPd::linear_gains(
    const std::string& channel) const {
  for (const auto& joint : joints_) {
    if (joint.name != channel) continue;
    if (!estimate_enabled_) return simtune::LinearGains{joint.kp, 0.0, joint.kd};
    return simtune::LinearGains{joint.kp + joint.kd / time_constant_, joint.kp / time_constant_,
                                joint.kd};
  }
  return std::nullopt;
}

}  // namespace example
