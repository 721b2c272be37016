#include "zn_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "oscillation_analysis.hpp"
#include "simtune/error.hpp"

namespace simtune::pid {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// An oscillation faster than this many control periods comes from the sample-and-hold itself.
constexpr double kMinSamplesPerPeriod = 8;
// The set-point step starts this many measurement floors away, so that an oscillation near the
// ultimate gain (whose swings are about the step) is fitted well above the floor.
constexpr double kStepPerFloor = 3;

const char* const kWhatToEnable =
    "A delay-free rigid joint or a first- or second-order lag has no finite ultimate gain: "
    "model what makes the real loop oscillate (on simbody.mobile_manipulator: "
    "sensor.delay_ticks, actuator.lag; on lti.process: dead_time, sensor.delay_ticks, "
    "actuator.lag), or widen tuning.gain_max";
// The same for the relay experiment, which has no gain range.
const char* const kWhatToEnableRelay =
    "A delay-free rigid joint or a first- or second-order lag gives no relay limit cycle with a "
    "measurable period: model what makes the real loop oscillate (on "
    "simbody.mobile_manipulator: sensor.delay_ticks, actuator.lag; on lti.process: dead_time, "
    "sensor.delay_ticks, actuator.lag), or lengthen tuning.max_duration";

}  // namespace

std::string short_number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

nlohmann::json Trace::decimated(std::size_t points) const {
  nlohmann::json out{{"t", nlohmann::json::array()},
                     {"q", nlohmann::json::array()},
                     {"u", nlohmann::json::array()}};
  if (t.empty() || points == 0) return out;
  const std::size_t stride = std::max<std::size_t>(1, (t.size() + points - 1) / points);
  for (std::size_t i = 0; i < t.size(); i += stride) {
    out["t"].push_back(t[i]);
    out["q"].push_back(q[i]);
    out["u"].push_back(u[i]);
  }
  return out;
}

double sustained_period(const std::vector<TrialRecord>& trials, double ku, double fallback) {
  // Every growing trial near Ku (within 20 % of it in gain) of the same mode (its period within
  // 20 % of the bracket's): their period against their growth, fitted by a line and read at zero
  // growth. Near Ku the period of a linear loop hardly changes; that of a loop with friction
  // changes with how fast the oscillation grows (on the shoulder lift by about -3 ms per unit of
  // growth per period), and the bracket's growing end may grow slowly or fast depending on where
  // the search stopped.
  double sg = 0, st = 0, sgg = 0, sgt = 0, n = 0;
  for (const auto& t : trials) {
    if (!(std::isfinite(t.growth_per_period) && t.growth_per_period > 0 && t.period > 0)) continue;
    if (!(std::abs(std::log(t.kp / ku)) < std::log(1.2) && std::abs(t.period / fallback - 1) < 0.2))
      continue;
    sg += t.growth_per_period;
    st += t.period;
    sgg += t.growth_per_period * t.growth_per_period;
    sgt += t.growth_per_period * t.period;
    n += 1;
  }
  if (n < 2) return fallback;
  const double denominator = n * sgg - sg * sg;
  if (!(denominator > 1e-12 * n * sgg)) return fallback;
  const double at_zero = (sgg * st - sg * sgt) / denominator;
  // An extrapolation far from the measured periods is not trusted.
  return at_zero > 0 && std::abs(at_zero / fallback - 1) < 0.1 ? at_zero : fallback;
}

JointExperiment::JointExperiment(Plant& plant, std::uint64_t seed, ExperimentConfig config)
    : plant_(plant), seed_(seed), config_(std::move(config)) {
  const auto& info = plant_.info();
  joint_ = info.channels.at(config_.channel).name;
  period_ = info.control_period;
  limit_ = info.channels[config_.channel].effort_limit;
  plant_.reset(seed_);
  plant_.observe(obs_);
  operating_point_ = obs_.q_ref;  // the plant's initial reference
  effort_.assign(info.channels.size(), 0.0);
}

void JointExperiment::fail(const std::string& why) const {
  throw RuntimeFailure("Ziegler-Nichols on joint '" + joint_ + "': " + why);
}

void JointExperiment::hold_others(const Observation& obs, std::vector<double>& effort,
                                  bool include_test) const {
  const auto& channels = plant_.info().channels;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (c == config_.channel && !include_test) continue;
    const double u = config_.hold_bias[c] + config_.hold_kp[c] * (operating_point_[c] - obs.q[c]) -
                     config_.hold_kd[c] * obs.qd[c];
    effort[c] = std::clamp(u, -channels[c].effort_limit, channels[c].effort_limit);
  }
}

std::vector<double> JointExperiment::measure_biases(double settle_time) {
  plant_.reset(seed_);
  const auto ticks = static_cast<std::int64_t>(std::llround(settle_time / period_));
  const std::size_t c = config_.channel;
  const char* const kFix =
      "; lower tuning.hold.kp / tuning.hold.kd, or set tuning.settle_time: 0 and give tuning.bias";
  std::vector<double> sum(effort_.size(), 0.0);
  std::int64_t counted = 0;
  for (std::int64_t k = 0; k < ticks; ++k) {
    plant_.observe(obs_);
    hold_others(obs_, effort_, true);
    if (k >= ticks / 2) {
      // A static load is only measured if the hold PD is not saturated while settling.
      if (std::abs(effort_[c]) >= limit_)
        fail("the hold PD saturated the joint's effort during the settle phase (t = " +
             short_number(obs_.time) + " s)" + kFix);
      for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += effort_[i];
      ++counted;
    }
    const auto status = plant_.step(effort_);
    if (!status.ok())
      fail(std::string("the hold PD did not hold the joint during the settle phase (") +
           status.detail + ")" + kFix);
  }
  for (auto& v : sum) v = counted ? v / static_cast<double>(counted) : 0.0;
  return sum;
}

TrialRecord JointExperiment::p_only_trial(double kp, double step, Trace* trace) {
  TrialRecord record;
  record.kp = kp;
  record.step = step;
  plant_.reset(seed_);
  ExtremumDetector detector(config_.noise_band, config_.skip_extrema + config_.fit_extrema + 4);
  const auto ticks = static_cast<std::int64_t>(std::llround(config_.max_duration / period_));
  const std::size_t c = config_.channel;
  if (trace) {
    trace->t.clear();
    trace->q.clear();
    trace->u.clear();
  }
  const double set_point = operating_point_[c] + step;
  // Below the sensor's floor, or where the P effort of a swing (Kp times it) would not overcome
  // the breakaway friction, a swing is the sensor's or a stick-slip's, not the loop's.
  const double floor = std::max(config_.floor, config_.friction_floor / kp);
  record.floor = floor;
  for (std::int64_t k = 0; k < ticks; ++k) {
    plant_.observe(obs_);
    hold_others(obs_, effort_, false);
    const double u = config_.bias + kp * (set_point - obs_.q[c]);
    if (std::abs(u) > limit_) {
      // Unstable. An oscillation that grew into the limit was measured on its way there: its
      // growth and period (above the floor) give the bracket's growing end a period, so that Tu
      // is interpolated between two measured periods rather than taken from the damped end.
      record.growth_per_period = kInf;
      record.outcome = "saturated at t = " + short_number(obs_.time) + " s";
      const auto grown = analyse_extrema(detector.extrema(), config_.skip_extrema, floor);
      if (grown.oscillating && grown.growth_per_period > 0 && !grown.constant_swings) {
        record.growth_per_period = grown.growth_per_period;
        record.period = grown.period;
        record.swing_min = grown.swing_min;
        record.swing_max = grown.swing_max;
        record.outcome += " (growing)";
      }
      return record;
    }
    effort_[c] = u;
    detector.add(obs_.time, obs_.q[c]);
    if (trace) {
      trace->t.push_back(obs_.time);
      trace->q.push_back(obs_.q[c]);
      trace->u.push_back(u);
    }
    const auto status = plant_.step(effort_);
    if (!status.ok()) {
      record.growth_per_period = kInf;
      record.outcome = std::string("plant stopped: ") + status.detail;
      return record;
    }
    if (detector.extrema().size() >= config_.skip_extrema + config_.fit_extrema + 1) break;
  }
  const auto estimate = analyse_extrema(detector.extrema(), config_.skip_extrema, floor);
  record.swing_max = estimate.swing_max;
  record.swing_min = estimate.swing_min;
  if (estimate.below_floor) {
    record.below_floor = true;
    record.growth_per_period = std::numeric_limits<double>::quiet_NaN();
    record.outcome = "below the measurement floor (largest swing " +
                     short_number(estimate.swing_max) + ", floor " + short_number(floor) + ")";
    return record;
  }
  if (estimate.oscillating && estimate.constant_swings) {
    // Exactly repeating swings are a limit cycle between sensor quantisation levels (or of
    // friction), not a sustained linear oscillation: the linear loop is still damped.
    record.growth_per_period = -kInf;
    record.outcome = "quantisation or friction limit cycle (constant swings)";
    return record;
  }
  if (!estimate.oscillating) {
    record.growth_per_period = -kInf;
    record.outcome =
        estimate.decayed_into_floor
            ? "decayed below the measurement floor (" + short_number(floor) + ")"
            : "no oscillation (" + std::to_string(detector.extrema().size()) + " extrema)";
    return record;
  }
  record.growth_per_period = estimate.growth_per_period;
  record.period = estimate.period;
  record.outcome = "oscillating";
  return record;
}

TrialRecord JointExperiment::raised_trial(double kp, Trace* trace) {
  // The effort left for the step: half of what the bias leaves below the limit.
  const double room = 0.5 * (limit_ - std::abs(config_.bias)) / kp;
  double step =
      std::max({config_.excitation / kp, kStepPerFloor * config_.floor, config_.min_kick / kp});
  step = std::min(step, room);
  if (config_.excitation < 0) step = -step;  // a negative excitation steps the other way
  for (int raise = 0;; ++raise) {
    TrialRecord record = p_only_trial(kp, step, trace);
    if (!record.below_floor) return record;
    if (raise >= config_.max_raises) {
      // Swings that stay at the sensor's level while the step grew 2^raises-fold are not the
      // loop's response: the loop itself does not oscillate above the floor.
      record.below_floor = false;
      record.growth_per_period = -kInf;
      record.outcome = "no oscillation above the measurement floor (largest swing " +
                       short_number(record.swing_max) + ", floor " + short_number(record.floor) +
                       ") after " + std::to_string(raise) + " raises of the step";
      return record;
    }
    below_floor_.push_back(record);
    if (2 * std::abs(step) > room)
      fail("at Kp = " + short_number(kp) +
           " the swings of the P-only trial stay below the measurement floor (largest swing " +
           short_number(record.swing_max) + ", floor " + short_number(record.floor) + ": " +
           config_.floor_source + ") with a set-point step of " + short_number(std::abs(step)) +
           ", the most that half the effort left above the bias allows: the trial would measure "
           "the sensor, not the loop; lower tuning.floor.quanta or tuning.floor.noise_std");
    step *= 2;
  }
}

UltimateGainResult JointExperiment::ultimate_gain() {
  UltimateGainResult result;
  Trace trace, best_trace;
  double best_growth = kInf;
  auto run = [&](double kp) {
    below_floor_.clear();
    auto record = raised_trial(kp, &trace);
    for (auto& attempt : below_floor_) result.trials.push_back(std::move(attempt));
    result.trials.push_back(record);
    if (std::isfinite(record.growth_per_period) &&
        std::abs(record.growth_per_period) < best_growth) {
      best_growth = std::abs(record.growth_per_period);
      std::swap(best_trace, trace);
    }
    return record;
  };
  auto too_many = [&] { return static_cast<int>(result.trials.size()) >= config_.max_trials; };

  // Bracket: lo decays, hi grows (or saturates).
  TrialRecord lo, hi;
  constexpr double kFactor = 2.0;
  TrialRecord first = run(config_.gain_start);
  if (first.growth_per_period < 0) {
    lo = first;
    for (;;) {
      const double kp = lo.kp * kFactor;
      if (kp > config_.gain_max || too_many())
        fail("no sustained oscillation for Kp up to tuning.gain_max = " +
             short_number(config_.gain_max) + " (at Kp = " + short_number(lo.kp) + ": " +
             lo.outcome + "). " + kWhatToEnable);
      TrialRecord r = run(kp);
      if (r.growth_per_period < 0)
        lo = r;
      else {
        hi = r;
        break;
      }
    }
  } else {
    hi = first;
    for (;;) {
      const double kp = hi.kp / kFactor;
      if (kp < config_.gain_min || too_many())
        fail("the loop is unstable (or saturates) for every Kp down to tuning.gain_min = " +
             short_number(config_.gain_min) + " (at Kp = " + short_number(hi.kp) + ": " +
             hi.outcome +
             "); lower tuning.gain_min or tuning.excitation, or give tuning.bias for a static "
             "load");
      TrialRecord r = run(kp);
      if (r.growth_per_period >= 0)
        hi = r;
      else {
        lo = r;
        break;
      }
    }
  }

  // Refine on x = ln Kp: Illinois regula falsi while both ends have finite growth, else bisection.
  int retained = 0;  // +1: lo kept twice in a row, -1: hi kept twice
  double g_lo = lo.growth_per_period, g_hi = hi.growth_per_period;
  while (hi.kp / lo.kp - 1.0 > config_.tolerance && !too_many()) {
    const double x_lo = std::log(lo.kp), x_hi = std::log(hi.kp);
    double x = 0.5 * (x_lo + x_hi);
    if (std::isfinite(g_lo) && std::isfinite(g_hi)) {
      x = x_lo - g_lo * (x_hi - x_lo) / (g_hi - g_lo);
      const double margin = 0.01 * (x_hi - x_lo);
      x = std::clamp(x, x_lo + margin, x_hi - margin);
    }
    TrialRecord r = run(std::exp(x));
    if (std::abs(r.growth_per_period) < 1e-7) {
      lo = hi = r;
      g_lo = g_hi = r.growth_per_period;
      break;
    }
    if (r.growth_per_period < 0) {
      lo = r;
      g_lo = r.growth_per_period;
      if (retained == -1) g_hi *= 0.5;
      retained = -1;
    } else {
      hi = r;
      g_hi = r.growth_per_period;
      if (retained == 1) g_lo *= 0.5;
      retained = 1;
    }
  }

  // Interpolate the zero-growth point between the final bracket ends.
  const bool both = std::isfinite(lo.growth_per_period) && std::isfinite(hi.growth_per_period) &&
                    hi.growth_per_period != lo.growth_per_period;
  double weight = 0.5;  // share of hi
  if (both) weight = -lo.growth_per_period / (hi.growth_per_period - lo.growth_per_period);
  weight = std::clamp(weight, 0.0, 1.0);
  result.ku = std::exp((1 - weight) * std::log(lo.kp) + weight * std::log(hi.kp));
  // The bracket's period is the growing end's. A linear loop's period hardly changes across a
  // bracket 0.1 % wide, so this is the interpolated period to within that; a loop with Coulomb
  // friction jumps from a decaying transient (whose friction-slowed period can be 20 % longer) to
  // a growing oscillation within the bracket, and an interpolation between the two would depend
  // on how far the growth jumped, i.e. on where the search happened to stop.
  result.tu = hi.period > 0 ? hi.period : lo.period;
  result.tu = sustained_period(result.trials, result.ku, result.tu);
  if (!(result.tu > 0))
    fail("the Kp bracket [" + short_number(lo.kp) + ", " + short_number(hi.kp) +
         "] closed without a measurable oscillation period (" + hi.outcome + "). " + kWhatToEnable);
  if (result.tu < kMinSamplesPerPeriod * period_)
    fail("the oscillation at Kp = " + short_number(result.ku) + " has a period of " +
         short_number(result.tu) + " s, only " + short_number(result.tu / period_) +
         " control periods: it comes from the sample-and-hold, not from the plant. " +
         kWhatToEnable);
  result.trace = std::move(best_trace);
  return result;
}

RelayResult JointExperiment::relay() {
  // The relay's effort must overcome the breakaway friction, and its limit cycle must swing above
  // the measurement floor: d is raised (doubled) until it does, within the effort limit.
  double d = std::max(config_.relay_amplitude, config_.min_kick);
  const double room = limit_ - std::abs(config_.bias);
  for (int raise = 0;; ++raise) {
    RelayResult result = relay_with(std::min(d, room));
    if (!(config_.floor > 0) || result.amplitude >= config_.floor) return result;
    if (raise >= config_.max_raises || d >= room)
      fail("the relay limit cycle swings below the measurement floor (amplitude " +
           short_number(result.amplitude) + ", floor " + short_number(config_.floor) + ": " +
           config_.floor_source + ") with a relay amplitude of " + short_number(std::min(d, room)) +
           (d >= room ? ", the most the effort limit leaves" : "") +
           ": it would measure the sensor, not the loop; raise tuning.relay.amplitude or lower "
           "tuning.floor.quanta / tuning.floor.noise_std");
    d *= 2;
  }
}

RelayResult JointExperiment::relay_with(double relay_amplitude) {
  RelayResult result;
  plant_.reset(seed_);
  const std::size_t c = config_.channel;
  const auto ticks = static_cast<std::int64_t>(std::llround(config_.max_duration / period_));
  double bias = config_.bias;
  const double eps = config_.relay_hysteresis;
  int state = +1;
  double last_up = -1, sum_u = 0, q_max = -kInf, q_min = kInf;
  std::int64_t samples = 0;
  std::vector<double> periods, amplitudes;
  double d_applied = 0;
  Trace& trace = result.trace;
  constexpr std::size_t kWarmupPeriods = 2, kCompare = 3;
  bool switched = false;  // the relay changed state at least once
  double first_error = std::numeric_limits<double>::quiet_NaN(), last_error = 0;
  for (std::int64_t k = 0; k < ticks; ++k) {
    plant_.observe(obs_);
    hold_others(obs_, effort_, false);
    const double e = operating_point_[c] - obs_.q[c];
    if (std::isnan(first_error)) first_error = e;
    last_error = e;
    if (state > 0 && e < -eps) {
      state = -1;
      switched = true;
    }
    if (state < 0 && e > eps) {
      state = +1;
      // An upward switch closes a period.
      if (last_up >= 0) {
        periods.push_back(obs_.time - last_up);
        amplitudes.push_back(0.5 * (q_max - q_min));
        if (config_.relay_adapt_bias && samples > 0) bias = sum_u / static_cast<double>(samples);
      }
      last_up = obs_.time;
      sum_u = 0;
      samples = 0;
      q_max = -kInf;
      q_min = kInf;
      const std::size_t n = periods.size();
      if (n >= kWarmupPeriods + kCompare) {
        bool converged = true;
        for (std::size_t i = n - kCompare; i + 1 < n; ++i) {
          converged = converged && std::abs(periods[i] - periods[n - 1]) <= 0.01 * periods[n - 1] &&
                      std::abs(amplitudes[i] - amplitudes[n - 1]) <= 0.01 * amplitudes[n - 1];
        }
        if (converged) {
          result.converged = true;
          break;
        }
      }
    }
    const double d = std::min(relay_amplitude, limit_ - std::abs(bias));
    if (!(d > 0))
      fail("the relay has no room: bias " + short_number(bias) +
           " leaves nothing of the effort limit " + short_number(limit_) +
           " for tuning.relay.amplitude");
    d_applied = d;
    const double u = bias + state * d;
    effort_[c] = u;
    if (last_up >= 0) {
      sum_u += u;
      ++samples;
      q_max = std::max(q_max, obs_.q[c]);
      q_min = std::min(q_min, obs_.q[c]);
    }
    trace.t.push_back(obs_.time);
    trace.q.push_back(obs_.q[c]);
    trace.u.push_back(u);
    const auto status = plant_.step(effort_);
    if (!status.ok()) {
      if (!switched) break;  // the output ran away before the first switch: diagnosed below
      fail(std::string("the plant stopped during the relay experiment: ") + status.detail +
           "; an output that runs away under relay feedback comes from an open-loop unstable "
           "process, which the relay experiment does not identify");
    }
  }
  const std::size_t n = periods.size();
  if (!switched && std::isfinite(last_error) &&
      std::abs(last_error) > std::abs(first_error) + eps) {
    // The relay never switched back: the output moved away from the set point under an effort
    // that should have brought it there.
    const double moved = first_error - last_error;  // change of the output
    if (moved * state < 0)
      fail("the output moved against the effort (by " + short_number(moved) +
           " under a relay effort of " + short_number(state * d_applied) + " for " +
           short_number(config_.max_duration) +
           " s): the process gain on this channel is negative; Ziegler-Nichols assumes a positive "
           "gain: reverse the sign of the channel (or of the controller's output)");
    fail("the output ran away from the set point (error from " + short_number(first_error) +
         " to " + short_number(last_error) +
         ") and the relay never switched back: the open-loop process is unstable, and the relay "
         "experiment identifies stable processes only");
  }
  if (n < kWarmupPeriods + kCompare)
    fail("the relay produced no sustained oscillation within tuning.max_duration = " +
         short_number(config_.max_duration) + " s (" + std::to_string(n) + " periods). " +
         kWhatToEnableRelay);
  double period = 0, amplitude = 0;
  for (std::size_t i = n - kCompare; i < n; ++i) {
    period += periods[i] / kCompare;
    amplitude += amplitudes[i] / kCompare;
  }
  if (period < kMinSamplesPerPeriod * period_)
    fail("the relay limit cycle has a period of " + short_number(period) + " s, only " +
         short_number(period / period_) +
         " control periods: it comes from the sample-and-hold, not from the plant. " +
         kWhatToEnableRelay);
  if (!(amplitude > 0)) fail("the relay limit cycle has zero amplitude");
  result.amplitude = amplitude;
  result.relay_amplitude = d_applied;
  result.bias = bias;
  result.periods = static_cast<int>(n);
  result.tu = period;
  result.ku = 4 * d_applied / (std::numbers::pi * amplitude);
  return result;
}

}  // namespace simtune::pid
