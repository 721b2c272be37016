#include "simtune/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "simtune/error.hpp"

namespace simtune {

namespace {

// Sample times are sums or products of floating-point periods: a window [t, t + w] includes samples
// within this much of its ends, so that "1 s after" includes the sample stamped 0.9999999999 s.
constexpr double kTimeSlack = 1e-9;  // [s]

void check_signal(const std::vector<double>& signal, std::size_t samples, const std::string& what) {
  if (signal.size() != samples)
    throw RuntimeFailure("trace signal '" + what + "' has " + std::to_string(signal.size()) +
                         " samples; the time vector has " + std::to_string(samples));
}

void check_per_channel(const std::vector<std::vector<double>>& signals, const Trace& trace,
                       const char* kind) {
  if (signals.size() != trace.channels.size())
    throw RuntimeFailure(std::string("trace has ") + std::to_string(signals.size()) + " " + kind +
                         " signals for " + std::to_string(trace.channels.size()) + " channels");
  for (std::size_t c = 0; c < signals.size(); ++c)
    check_signal(signals[c], trace.size(), trace.channels[c] + "." + kind);
}

void check_channel_index(const Trace& trace, std::size_t channel) {
  if (channel >= trace.channels.size())
    throw RuntimeFailure("channel index " + std::to_string(channel) + " is out of range; the " +
                         "trace has " + std::to_string(trace.channels.size()) + " channels");
}

double abs_error(const Trace& trace, std::size_t channel, std::size_t k) {
  return std::abs(trace.q_ref[channel][k] - trace.q[channel][k]);
}

// Time at which a linear interpolation between samples k-1 and k crosses `level`
// (y[k-1] and y[k] on opposite sides or touching).
double crossing_time(const std::vector<double>& time, double y_prev, double y_now, std::size_t k,
                     double level) {
  const double dy = y_now - y_prev;
  const double fraction = dy == 0 ? 1.0 : std::clamp((level - y_prev) / dy, 0.0, 1.0);
  return time[k - 1] + fraction * (time[k] - time[k - 1]);
}

bool event_selected(const PlantEvent& event, const MetricOptions& options) {
  if (event.label.empty()) return false;
  if (options.event_labels.empty()) return true;
  return std::find(options.event_labels.begin(), options.event_labels.end(), event.label) !=
         options.event_labels.end();
}

// First sample with time >= t, within kTimeSlack (size() when none).
std::size_t first_sample_at_or_after(const Trace& trace, double t) {
  return static_cast<std::size_t>(
      std::lower_bound(trace.time.begin(), trace.time.end(), t - kTimeSlack) - trace.time.begin());
}

std::vector<ReferenceStep> steps_from_reference_changes(const Trace& trace, std::size_t channel,
                                                        const MetricOptions& options) {
  const auto& ref = trace.q_ref[channel];
  const std::size_t n = ref.size();
  // Runs of moving samples [run_start, run_last], joined when closer than merge_gap.
  struct Run {
    std::size_t start, last;
  };
  std::vector<Run> runs;
  for (std::size_t k = 1; k < n; ++k) {
    if (std::abs(ref[k] - ref[k - 1]) <= options.move_tolerance) continue;
    if (!runs.empty() && trace.time[k] - trace.time[runs.back().last] <= options.merge_gap)
      runs.back().last = k;
    else
      runs.push_back({k, k});
  }
  std::vector<ReferenceStep> steps;
  for (const Run& run : runs) {
    const double from = ref[run.start - 1];
    const double to = ref[run.last];
    if (std::abs(to - from) < options.min_step) continue;  // a wiggle, not a step
    if (!steps.empty()) steps.back().end = run.start;
    steps.push_back({channel, run.start, n, from, to});
  }
  return steps;
}

std::vector<ReferenceStep> steps_from_events(const Trace& trace, std::size_t channel,
                                             const MetricOptions& options) {
  const auto& ref = trace.q_ref[channel];
  const std::size_t n = ref.size();
  std::vector<std::size_t> starts;
  for (const auto& event : trace.events)
    if (event_selected(event, options))
      starts.push_back(first_sample_at_or_after(trace, event.time));
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  std::vector<ReferenceStep> steps;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const std::size_t start = starts[i];
    const std::size_t end = i + 1 < starts.size() ? starts[i + 1] : n;
    if (start >= n || end <= start) continue;
    const double from = ref[start == 0 ? 0 : start - 1];
    const double to = ref[end - 1];
    if (std::abs(to - from) < options.min_step) continue;
    steps.push_back({channel, start, end, from, to});
  }
  return steps;
}

}  // namespace

void check_trace_shape(const Trace& trace) {
  const std::size_t n = trace.size();
  for (std::size_t k = 1; k < n; ++k)
    if (!(trace.time[k] >= trace.time[k - 1]))
      throw RuntimeFailure("trace time is not non-decreasing at sample " + std::to_string(k) +
                           " (" + std::to_string(trace.time[k - 1]) + " then " +
                           std::to_string(trace.time[k]) + ")");
  check_per_channel(trace.q, trace, "q");
  check_per_channel(trace.q_ref, trace, "q_ref");
  check_per_channel(trace.effort, trace, "effort");
  if (!trace.effort_limit.empty() && trace.effort_limit.size() != trace.channels.size())
    throw RuntimeFailure("trace has " + std::to_string(trace.effort_limit.size()) +
                         " effort limits for " + std::to_string(trace.channels.size()) +
                         " channels");
  if (trace.extras.size() != trace.extra_names.size())
    throw RuntimeFailure("trace has " + std::to_string(trace.extras.size()) +
                         " extra signals for " + std::to_string(trace.extra_names.size()) +
                         " extra names");
  for (std::size_t i = 0; i < trace.extras.size(); ++i)
    check_signal(trace.extras[i], n, trace.extra_names[i]);
}

double integrate_trapezoid(const std::vector<double>& time, const std::vector<double>& values) {
  const std::size_t n = std::min(time.size(), values.size());
  double sum = 0;
  for (std::size_t k = 1; k < n; ++k)
    sum += 0.5 * (values[k] + values[k - 1]) * (time[k] - time[k - 1]);
  return sum;
}

namespace {
// Trapezoid of f(k) over the trace without allocating a temporary signal.
template <class F>
double integrate_samples(const Trace& trace, F&& f) {
  double sum = 0;
  double previous = trace.size() ? f(0) : 0.0;
  for (std::size_t k = 1; k < trace.size(); ++k) {
    const double current = f(k);
    sum += 0.5 * (current + previous) * (trace.time[k] - trace.time[k - 1]);
    previous = current;
  }
  return sum;
}
}  // namespace

double integral_absolute_error(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  return integrate_samples(trace, [&](std::size_t k) { return abs_error(trace, channel, k); });
}

double integral_squared_error(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  return integrate_samples(trace, [&](std::size_t k) {
    const double e = abs_error(trace, channel, k);
    return e * e;
  });
}

double integral_time_absolute_error(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  if (trace.size() == 0) return 0;
  const double t0 = trace.time.front();
  return integrate_samples(
      trace, [&](std::size_t k) { return (trace.time[k] - t0) * abs_error(trace, channel, k); });
}

double max_absolute_error(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  double peak = 0;
  for (std::size_t k = 0; k < trace.size(); ++k)
    peak = std::max(peak, abs_error(trace, channel, k));
  return peak;
}

std::vector<ReferenceStep> detect_steps(const Trace& trace, std::size_t channel,
                                        const MetricOptions& options) {
  check_channel_index(trace, channel);
  if (trace.size() < 2) return {};
  return options.step_detection == StepDetection::kEvents
             ? steps_from_events(trace, channel, options)
             : steps_from_reference_changes(trace, channel, options);
}

StepResponse analyse_step(const Trace& trace, const ReferenceStep& step,
                          const MetricOptions& options) {
  check_channel_index(trace, step.channel);
  StepResponse r;
  r.step = step;
  const std::size_t end = std::min(step.end, trace.size());
  const double size = step.to - step.from;
  if (step.start >= end || size == 0) return r;  // nothing to normalise by
  const auto& q = trace.q[step.channel];
  const auto& time = trace.time;
  // Normalised response: 0 at the old level, 1 at the target, whatever the step's direction.
  auto y = [&](std::size_t k) { return (q[k] - step.from) / size; };
  const double t_start = time[step.start];
  const double t_end = time[end - 1];

  double peak = -INFINITY;
  for (std::size_t k = step.start; k < end; ++k) peak = std::max(peak, y(k));
  r.overshoot = std::max(0.0, peak - 1.0);

  // Rise: first crossings of rise_low and then rise_high, interpolated between samples.
  std::optional<double> t_low, t_high;
  for (std::size_t k = step.start; k < end && !t_high; ++k) {
    const double yk = y(k);
    const bool first = k == step.start;
    if (!t_low && yk >= options.rise_low)
      t_low = first ? time[k] : crossing_time(time, y(k - 1), yk, k, options.rise_low);
    if (t_low && yk >= options.rise_high)
      t_high = first ? time[k]
                     : std::max(*t_low, crossing_time(time, y(k - 1), yk, k, options.rise_high));
  }
  r.rose = t_high.has_value();
  r.rise_time = r.rose ? *t_high - *t_low : t_end - t_low.value_or(t_start);

  // Settling: the last sample outside the band; the response settles where it re-enters.
  const double band = options.settling_band;
  auto outside = [&](std::size_t k) { return std::abs(y(k) - 1.0) > band; };
  std::size_t last_out = end;  // none
  for (std::size_t k = end; k-- > step.start;) {
    if (outside(k)) {
      last_out = k;
      break;
    }
  }
  if (last_out == end) {
    r.settled = true;
    r.settling_time = 0;
  } else if (last_out + 1 >= end) {
    r.settled = false;
    r.settling_time = t_end - t_start;
  } else {
    const std::size_t k = last_out + 1;
    const double y_out = y(last_out);
    const double boundary = y_out > 1.0 ? 1.0 + band : 1.0 - band;
    r.settled = true;
    r.settling_time = crossing_time(time, y_out, y(k), k, boundary) - t_start;
  }
  return r;
}

std::map<std::string, double> peak_error_after_events(const Trace& trace, std::size_t channel,
                                                      const MetricOptions& options) {
  check_channel_index(trace, channel);
  std::map<std::string, double> peaks;
  for (const auto& event : trace.events) {
    if (!event_selected(event, options)) continue;
    double peak = 0;
    for (std::size_t k = first_sample_at_or_after(trace, event.time);
         k < trace.size() && trace.time[k] <= event.time + options.event_window + kTimeSlack; ++k)
      peak = std::max(peak, abs_error(trace, channel, k));
    auto [it, inserted] = peaks.emplace(event.label, peak);
    if (!inserted) it->second = std::max(it->second, peak);
  }
  return peaks;
}

double peak_effort(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  double peak = 0;
  for (double u : trace.effort[channel]) peak = std::max(peak, std::abs(u));
  return peak;
}

double rms_effort(const Trace& trace, std::size_t channel) {
  check_channel_index(trace, channel);
  const auto& u = trace.effort[channel];
  if (u.empty()) return 0;
  double sum = 0;
  for (double v : u) sum += v * v;
  return std::sqrt(sum / static_cast<double>(u.size()));
}

std::optional<double> saturated_fraction(const Trace& trace, std::size_t channel,
                                         const MetricOptions& options) {
  check_channel_index(trace, channel);
  if (channel >= trace.effort_limit.size()) return std::nullopt;
  const double limit = trace.effort_limit[channel];
  if (!(limit > 0) || !std::isfinite(limit)) return std::nullopt;
  const auto& u = trace.effort[channel];
  if (u.empty()) return 0.0;
  const double threshold = (1.0 - options.saturation_eps) * limit;
  const auto saturated =
      std::count_if(u.begin(), u.end(), [&](double v) { return std::abs(v) >= threshold; });
  return static_cast<double>(saturated) / static_cast<double>(u.size());
}

std::optional<double> min_clearance(const Trace& trace, const MetricOptions& options) {
  const std::size_t i = trace.extra_index(options.clearance_name);
  if (i >= trace.extras.size() || trace.extras[i].empty()) return std::nullopt;
  return *std::min_element(trace.extras[i].begin(), trace.extras[i].end());
}

std::map<std::string, double> standard_metrics(const Trace& trace, const MetricOptions& options) {
  check_trace_shape(trace);
  std::map<std::string, double> m;
  if (trace.size() == 0) return m;
  double iae_sum = 0, ise_sum = 0, itae_sum = 0;
  std::optional<double> peak_ratio;
  for (std::size_t c = 0; c < trace.channels.size(); ++c) {
    const std::string& ch = trace.channels[c];
    const double iae = integral_absolute_error(trace, c);
    const double ise = integral_squared_error(trace, c);
    const double itae = integral_time_absolute_error(trace, c);
    m["iae." + ch] = iae;
    m["ise." + ch] = ise;
    m["itae." + ch] = itae;
    m["max_abs_error." + ch] = max_absolute_error(trace, c);
    iae_sum += iae;
    ise_sum += ise;
    itae_sum += itae;

    const auto steps = detect_steps(trace, c, options);
    m["steps." + ch] = static_cast<double>(steps.size());
    if (!steps.empty()) {
      double overshoot = 0, rise = 0, settling = 0, unsettled = 0;
      for (const auto& step : steps) {
        const StepResponse r = analyse_step(trace, step, options);
        overshoot = std::max(overshoot, r.overshoot);
        rise = std::max(rise, r.rise_time);
        settling = std::max(settling, r.settling_time);
        if (!r.settled || !r.rose) unsettled += 1;
      }
      m["overshoot." + ch] = overshoot;
      m["rise_time." + ch] = rise;
      m["settling_time." + ch] = settling;
      m["unsettled_steps." + ch] = unsettled;
    }

    const auto event_peaks = peak_error_after_events(trace, c, options);
    if (!event_peaks.empty()) {
      double worst = 0;
      for (const auto& [label, peak] : event_peaks) {
        m["peak_error_after." + label + "." + ch] = peak;
        worst = std::max(worst, peak);
      }
      m["peak_error_after_events." + ch] = worst;
    }

    const double peak = peak_effort(trace, c);
    m["peak_effort." + ch] = peak;
    m["rms_effort." + ch] = rms_effort(trace, c);
    if (const auto fraction = saturated_fraction(trace, c, options)) {
      m["saturated_fraction." + ch] = *fraction;
      peak_ratio = std::max(peak_ratio.value_or(0.0), peak / trace.effort_limit[c]);
    }
  }
  m["iae"] = iae_sum;
  m["ise"] = ise_sum;
  m["itae"] = itae_sum;
  if (peak_ratio) m["peak_effort_ratio"] = *peak_ratio;
  if (const auto clearance = min_clearance(trace, options)) m["min_clearance"] = *clearance;
  return m;
}

}  // namespace simtune
