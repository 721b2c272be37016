#include "lti_process.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "presets.hpp"
#include "simtune/error.hpp"

namespace simtune::lti_process {

Schema LtiProcess::schema() {
  Schema s;
  std::vector<std::string> presets{"none"};
  for (const auto& n : preset_names()) presets.push_back(n);
  s.choice("preset.name", "lag", presets,
           "benchmark process; 'none' = the model given by num/den or A/B/C/D");
  s.real("preset.gain", 1.0, "static gain K of the preset (velocity gain for 'integrating')");
  s.real("preset.time_constant", 1.0, "time constant T of the preset's lags")
      .with_unit("s")
      .with_bounds(1e-9, std::nullopt);
  s.real("preset.dead_time", 1.0,
         "dead time L of lag_dead_time / lag2_dead_time; a multiple of control_period")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.integer("preset.order", 3, "order n of 'lag' (benchmark: 1, 2, 3, 4, 8)").with_bounds(1, 20);
  s.real("preset.alpha", 0.5, "alpha of multi_lag (lag ratio) and nonminimum_phase (zero 1/alpha)")
      .with_bounds(0.0, std::nullopt);
  s.real("preset.zeta", 0.1, "damping ratio of the oscillatory pair").with_bounds(0.0, 10.0);
  s.real("preset.omega", 2.0, "natural frequency of the oscillatory pair")
      .with_unit("rad/s")
      .with_bounds(1e-9, std::nullopt);
  s.real_list("num", std::vector<double>{}, "numerator coefficients, descending powers of s");
  s.real_list("den", std::vector<double>{}, "denominator coefficients, descending powers of s");
  s.real_list("A", std::vector<double>{}, "state matrix, row-major n x n (instead of num/den)");
  s.real_list("B", std::vector<double>{}, "input matrix, row-major n x m");
  s.real_list("C", std::vector<double>{},
              "output matrix, row-major m x n (square: outputs = inputs)");
  s.real_list("D", std::vector<double>{}, "feed-through, row-major m x m; empty = 0");
  s.integer("inputs", 1, "number of inputs m of the state-space model").with_bounds(1, 16);
  s.string_list("channels", std::vector<std::string>{},
                "channel names; empty = 'y' (SISO) or 'y1', 'y2', ...");
  s.real("control_period", 0.01, "control period h; step() advances exactly h")
      .with_unit("s")
      .with_bounds(1e-6, std::nullopt);
  s.real("duration", 50.0, "scenario length").with_unit("s").with_bounds(0.0, std::nullopt);
  s.real_list("dead_time", std::vector<double>{0.0},
              "extra input dead time per input, added to the preset's; a multiple of "
              "control_period (a delay line of whole samples)")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.real_list("actuator.limit", std::vector<double>{100.0}, "symmetric input saturation")
      .with_unit("input units")
      .with_bounds(1e-12, std::nullopt);
  s.real_list("actuator.lag", std::vector<double>{0.0}, "first-order actuator lag; 0 = none")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.integer("sensor.delay_ticks", 0, "measurement delay in control periods").with_bounds(0, 100000);
  s.real_list("noise.std", std::vector<double>{0.0},
              "standard deviation of white Gaussian measurement noise (seeded by reset)")
      .with_bounds(0.0, std::nullopt);
  s.real_list("reference.initial", std::vector<double>{0.0},
              "set-point before the step (the operating point)");
  s.real("reference.step_time", 1.0, "time of the set-point step").with_unit("s");
  s.real_list("reference.step_size", std::vector<double>{1.0}, "size of the set-point step");
  s.real("load.time", 25.0, "time of the load step at the process input").with_unit("s");
  s.real_list("load.size", std::vector<double>{0.0},
              "size of the load step added to the process input; 0 = no load step");
  s.choice("integrator.method", "bdf", {"bdf", "adams", "exact_zoh"},
           "CVODE BDF (stiff), CVODE Adams, or the exact matrix-exponential discretisation");
  s.real("integrator.rtol", 1e-8, "CVODE relative tolerance").with_bounds(1e-15, 1e-2);
  s.real("integrator.atol", 1e-10, "CVODE absolute tolerance").with_bounds(1e-20, 1.0);
  s.real("divergence_bound", 1e6, "|y| beyond this ends the episode as diverged")
      .with_bounds(0.0, std::nullopt);
  return s;
}

namespace {

int ticks_of(double delay, double period, const std::string& key) {
  const double ticks = delay / period;
  const double whole = std::round(ticks);
  if (std::abs(ticks - whole) > 1e-9 * std::max(1.0, ticks))
    throw ParameterError(
        key, "dead time " + std::to_string(delay) + " s is not a multiple of control_period " +
                 std::to_string(period) + " s; nearest: " + std::to_string(whole * period) + " s");
  return static_cast<int>(whole);
}

StateSpace build_model(const Parameters& p, std::string& formula, double& preset_dead_time) {
  // A model written out (num/den or A, B, C, D) selects itself: it used to be ignored unless
  // preset.name: none was given too, and the default preset ran instead.
  const char* written = nullptr;
  for (const char* key : {"num", "den", "A", "B", "C", "D"})
    if (!p.entry(key).defaulted && written == nullptr) written = key;
  const bool preset_given = !p.entry("preset.name").defaulted;
  const std::string preset = written && !preset_given ? "none" : p.string("preset.name");
  if (written && preset != "none")
    throw ParameterError(written, std::string(written) + " is given together with preset.name '" +
                                      preset +
                                      "'; give one model: a preset, or num/den, or A, B, C (, D)");
  preset_dead_time = 0;
  if (preset != "none") {
    PresetSettings settings;
    settings.gain = p.real("preset.gain");
    settings.time_constant = p.real("preset.time_constant");
    settings.dead_time = p.real("preset.dead_time");
    settings.order = static_cast<int>(p.integer("preset.order"));
    settings.alpha = p.real("preset.alpha");
    settings.zeta = p.real("preset.zeta");
    settings.omega = p.real("preset.omega");
    try {
      auto model = preset_model(preset, settings);
      formula = model.formula;
      preset_dead_time = model.dead_time;
      return from_transfer_function(model.num, model.den);
    } catch (const std::invalid_argument& e) {
      throw ParameterError("preset.name", e.what());
    }
  }
  const auto& a = p.reals("A");
  if (!a.empty()) {
    try {
      formula = "state space";
      return from_lists(a, p.reals("B"), p.reals("C"), p.reals("D"),
                        static_cast<int>(p.integer("inputs")));
    } catch (const std::invalid_argument& e) {
      throw ParameterError("A", e.what());
    }
  }
  if (p.reals("den").empty())
    throw ParameterError("preset.name",
                         "preset 'none' needs a model: num and den, or A, B, C (, D)");
  if (p.reals("den").front() == 0.0)
    throw ParameterError("den",
                         "den's first (highest-power) coefficient is 0; the polynomial's "
                         "degree is the list's length - 1, so leave out leading zeros");
  try {
    formula = "num(s)/den(s)";
    return from_transfer_function(p.reals("num"), p.reals("den"));
  } catch (const std::invalid_argument& e) {
    throw ParameterError("den", e.what());
  }
}

}  // namespace

LtiProcess::LtiProcess(const Parameters& p) {
  double preset_dead_time = 0;
  process_ = build_model(p, formula_, preset_dead_time);
  const auto m = static_cast<std::size_t>(process_.inputs());
  if (process_.outputs() != process_.inputs())
    throw ParameterError("C",
                         "the process must be square (one output per input) so that each "
                         "channel pairs an input with an output; it has " +
                             std::to_string(process_.outputs()) + " outputs and " +
                             std::to_string(m) + " inputs");
  channels_ = m;
  period_ = p.real("control_period");

  info_.name = "lti.process";
  info_.control_period = period_;
  info_.duration = p.real("duration");
  const auto& names = p.strings("channels");
  if (!names.empty() && names.size() != m)
    throw ParameterError("channels", "expected " + std::to_string(m) + " names, got " +
                                         std::to_string(names.size()));
  effort_limit_ = p.reals_for("actuator.limit", m);
  noise_std_ = p.reals_for("noise.std", m);
  reference_initial_ = p.reals_for("reference.initial", m);
  reference_step_ = p.reals_for("reference.step_size", m);
  load_size_ = p.reals_for("load.size", m);
  reference_step_time_ = p.real("reference.step_time");
  load_time_ = p.real("load.time");
  divergence_bound_ = p.real("divergence_bound");
  const auto dead_time = p.reals_for("dead_time", m);
  const auto lag = p.reals_for("actuator.lag", m);
  sensor_delay_ = static_cast<int>(p.integer("sensor.delay_ticks"));

  for (std::size_t i = 0; i < m; ++i) {
    ChannelInfo c;
    c.name = !names.empty() ? names[i] : (m == 1 ? "y" : "y" + std::to_string(i + 1));
    c.effort_limit = effort_limit_[i];
    c.position_min = -divergence_bound_;
    c.position_max = divergence_bound_;
    c.position_noise = noise_std_[i];
    info_.channels.push_back(c);
    const int preset_ticks = ticks_of(preset_dead_time, period_, "preset.dead_time");
    delay_ticks_.push_back(preset_ticks + ticks_of(dead_time[i], period_, "dead_time"));
  }
  // Ground truth for traces and objectives; a controller measures only y (through the sensor).
  for (const auto& c : info_.channels) info_.truth_names.push_back(c.name + ".true");
  for (const auto& c : info_.channels) info_.truth_names.push_back(c.name + ".applied");
  info_.events.push_back({reference_step_time_, "setpoint_step"});
  if (std::any_of(load_size_.begin(), load_size_.end(), [](double v) { return v != 0.0; }))
    info_.events.push_back({load_time_, "load_step"});

  // Augment the process with the actuator lags: v = S x + T w is the process input.
  const Eigen::Index n = process_.states(), mi = static_cast<Eigen::Index>(m);
  Eigen::Index lags = 0;
  for (double t : lag) lags += t > 0 ? 1 : 0;
  const Eigen::Index total = lags + n;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(mi, total), t = Eigen::MatrixXd::Zero(mi, 2 * mi);
  Eigen::MatrixXd a_lag = Eigen::MatrixXd::Zero(lags, total),
                  b_lag = Eigen::MatrixXd::Zero(lags, 2 * mi);
  Eigen::Index l = 0;
  for (Eigen::Index i = 0; i < mi; ++i) {
    t(i, mi + i) = 1.0;  // the load enters after the actuator
    if (lag[static_cast<std::size_t>(i)] > 0) {
      const double rate = 1.0 / lag[static_cast<std::size_t>(i)];
      a_lag(l, l) = -rate;
      b_lag(l, i) = rate;
      s(i, l) = 1.0;
      ++l;
    } else {
      t(i, i) = 1.0;
    }
  }
  a_ = Eigen::MatrixXd::Zero(total, total);
  b_ = Eigen::MatrixXd::Zero(total, 2 * mi);
  a_.topRows(lags) = a_lag;
  b_.topRows(lags) = b_lag;
  a_.bottomRows(n) = process_.b * s;
  a_.bottomRightCorner(n, n) += process_.a;
  b_.bottomRows(n) = process_.b * t;
  c_ = process_.d * s;
  c_.rightCols(n) += process_.c;
  d_ = process_.d * t;

  method_ = p.string("integrator.method");
  rtol_ = p.real("integrator.rtol");
  atol_ = p.real("integrator.atol");
  if (method_ == "exact_zoh") {
    stepper_ = make_exact_stepper(a_, b_, period_);
  } else {
    stepper_ = make_cvode_stepper(
        a_, b_, method_ == "adams" ? CvodeMethod::kAdams : CvodeMethod::kBdf, rtol_, atol_);
  }

  x_ = Eigen::VectorXd::Zero(total);
  state_rate_ = Eigen::VectorXd::Zero(total);
  w_ = Eigen::VectorXd::Zero(2 * mi);
  y_true_ = Eigen::VectorXd::Zero(mi);
  y_rate_ = Eigen::VectorXd::Zero(mi);
  input_delay_.resize(m);
  for (std::size_t i = 0; i < m; ++i)
    input_delay_[i].assign(static_cast<std::size_t>(delay_ticks_[i]), 0.0);
  measured_ring_.assign(static_cast<std::size_t>(sensor_delay_ + 1) * m, 0.0);
  rate_ring_.assign(measured_ring_.size(), 0.0);
  reset(0);
}

double LtiProcess::reference(std::size_t channel, double t) const {
  return reference_initial_[channel] + (t >= reference_step_time_ ? reference_step_[channel] : 0.0);
}

void LtiProcess::record_measurement() {
  const std::size_t slot = static_cast<std::size_t>(tick_ % (sensor_delay_ + 1));
  for (std::size_t i = 0; i < channels_; ++i) {
    const double noise = noise_std_[i] > 0 ? noise_std_[i] * normal_(rng_) : 0.0;
    measured_ring_[slot * channels_ + i] = y_true_[static_cast<Eigen::Index>(i)] + noise;
    rate_ring_[slot * channels_ + i] = y_rate_[static_cast<Eigen::Index>(i)];
  }
}

bool LtiProcess::refine_numerics(int factor) {
  if (method_ == "exact_zoh" || factor <= 1) return false;
  const double tighter = std::pow(static_cast<double>(factor), 5.0);
  rtol_ = std::max(1e-15, rtol_ / tighter);
  atol_ = std::max(1e-20, atol_ / tighter);
  stepper_ = make_cvode_stepper(
      a_, b_, method_ == "adams" ? CvodeMethod::kAdams : CvodeMethod::kBdf, rtol_, atol_);
  return true;
}

void LtiProcess::reset(std::uint64_t seed) {
  x_.setZero();
  w_.setZero();
  y_true_.setZero();
  y_rate_.setZero();
  for (auto& line : input_delay_) std::fill(line.begin(), line.end(), 0.0);
  tick_ = 0;
  rng_.seed(seed);
  normal_.reset();
  // Before the first measurement the sensor's delay line holds the initial output.
  for (int k = 0; k <= sensor_delay_; ++k) {
    tick_ = k;
    record_measurement();
  }
  tick_ = 0;
  steps_at_reset_ = stepper_->internal_steps();
  evaluations_at_reset_ = stepper_->rhs_evaluations();
}

void LtiProcess::observe(Observation& out) const {
  if (out.q.size() != channels_ || out.qdd_ref.size() != channels_ ||
      out.extras.size() != info_.extra_names.size())
    out.resize(info_);
  const double t = static_cast<double>(tick_) * period_;
  out.time = t;
  // The sample taken sensor_delay_ ticks ago; with no delay, the current one.
  const std::int64_t delayed = std::max<std::int64_t>(tick_ - sensor_delay_, 0);
  const std::size_t slot = static_cast<std::size_t>(delayed % (sensor_delay_ + 1));
  for (std::size_t i = 0; i < channels_; ++i) {
    out.q[i] = measured_ring_[slot * channels_ + i];
    out.qd[i] = rate_ring_[slot * channels_ + i];
    out.q_ref[i] = reference(i, t);
    out.qd_ref[i] = 0.0;
    out.qdd_ref[i] = 0.0;  // set-point steps: no reference acceleration
  }
}

void LtiProcess::observe_truth(std::span<double> out) const {
  if (out.size() != 2 * channels_) return;
  for (std::size_t i = 0; i < channels_; ++i) {
    out[i] = y_true_[static_cast<Eigen::Index>(i)];
    out[channels_ + i] = w_[static_cast<Eigen::Index>(i)];
  }
}

StepStatus LtiProcess::step(std::span<const double> effort) {
  const double t = static_cast<double>(tick_) * period_;
  const auto m = static_cast<Eigen::Index>(channels_);
  for (std::size_t i = 0; i < channels_; ++i) {
    const double u = effort[i];
    if (!std::isfinite(u)) return {StepCode::kNonFinite, "effort is not finite"};
    const double saturated = std::clamp(u, -effort_limit_[i], effort_limit_[i]);
    auto& line = input_delay_[i];
    double applied = saturated;
    if (!line.empty()) {
      // A ring of whole samples: the slot of tick k holds u_k until tick k + delay reads it.
      const std::size_t slot =
          static_cast<std::size_t>(tick_ % static_cast<std::int64_t>(line.size()));
      applied = line[slot];
      line[slot] = saturated;
    }
    w_[static_cast<Eigen::Index>(i)] = applied;
    w_[m + static_cast<Eigen::Index>(i)] = t >= load_time_ ? load_size_[i] : 0.0;
  }
  if (!stepper_->advance(x_, w_, t, period_)) return {StepCode::kIntegrator, stepper_->failure()};
  ++tick_;
  // The feed-through uses the input held over the period that just ended.
  y_true_.noalias() = c_ * x_;
  y_true_.noalias() += d_ * w_;
  state_rate_.noalias() = a_ * x_;
  state_rate_.noalias() += b_ * w_;
  y_rate_.noalias() = c_ * state_rate_;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (!std::isfinite(y_true_[i]))
      return {StepCode::kNonFinite, "the process output is not finite"};
    if (std::abs(y_true_[i]) > divergence_bound_)
      return {StepCode::kJointLimit, "the process output exceeded divergence_bound"};
  }
  record_measurement();
  return {};
}

nlohmann::json LtiProcess::episode_stats() const {
  return {{"ticks", tick_},
          {"integrator_steps", stepper_->internal_steps() - steps_at_reset_},
          {"rhs_evaluations", stepper_->rhs_evaluations() - evaluations_at_reset_},
          {"model", formula_}};
}

}  // namespace simtune::lti_process
