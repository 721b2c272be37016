#pragma once
// Standard control-performance metrics over a recorded Trace, shared by every objective and by
// reports: integral errors (IAE, ISE, ITAE), step-response figures (overshoot, 10-90 % rise time,
// settling time) per reference step, the peak error after scenario events, effort statistics
// (peak, RMS, fraction of time saturated) and the minimum clearance.
//
// Conventions (all documented here so that reports can rely on them):
// - The error is e = q_ref - q (its sign matters only for overshoot, which uses the step's
//   direction). Time integrals use the trapezoidal rule over the trace's time vector; ITAE weighs
//   |e| with the time since the trace's first sample.
// - Effort statistics treat the recorded effort as zero-order held over each sample (that is what
//   the plant received), so RMS and the saturated fraction are plain averages over samples, which
//   is the exact time average for a held signal on a uniform grid.
// - Metrics are finite whenever the trace is finite. Keys that have nothing to measure are left
//   out rather than set to NaN: no reference steps -> no overshoot/rise/settling keys for that
//   channel; no selected events -> no peak_error_after_events keys; no "clearance" extra -> no
//   min_clearance; a channel without a positive effort limit -> no saturated_fraction.
// - A step whose response has not reached the rise threshold, or has not settled, by the end of
//   its window (the next step or the end of the trace) gets the window's length as its rise or
//   settling time (a censored value: a lower bound) and counts in "unsettled_steps.<channel>".
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "simtune/export.hpp"
#include "simtune/trace.hpp"

namespace simtune {

enum class StepDetection : unsigned char {
  // A step is a change of the reference from one level to another: a run of samples in which
  // q_ref moves (by more than move_tolerance per sample), runs closer than merge_gap joined. A
  // true jump is a run of one sample; a jerk-limited ramp is a longer run. Handles both.
  kReferenceChanges,
  // Each selected PlantEvent (see event_labels) starts a step window from the reference level
  // just before the event to the level at the end of the window.
  kEvents,
};

struct MetricOptions {
  // Step responses.
  StepDetection step_detection = StepDetection::kReferenceChanges;
  double min_step = 1e-3;        // [rad] smaller reference changes are not steps
  double move_tolerance = 1e-9;  // [rad per sample] below this the reference counts as still
  double merge_gap = 0.02;       // [s] reference runs closer than this are one step
  double rise_low = 0.1;         // rise time runs from rise_low to rise_high of the step
  double rise_high = 0.9;
  double settling_band = 0.02;  // settled = within this fraction of |step size| of the target
  // Events.
  double event_window = 1.0;              // [s] peak error is taken over [t_event, t_event + w]
  std::vector<std::string> event_labels;  // events used; empty = every event with a label
  // Effort: saturated when |effort| >= (1 - saturation_eps) * effort_limit.
  double saturation_eps = 1e-3;
  // Name of the plant extra that carries the clearance [m] to the nearest obstacle.
  std::string clearance_name = "clearance";
};

// One detected reference step of one channel. Samples [start, end) are its window.
struct ReferenceStep {
  std::size_t channel = 0;
  std::size_t start = 0;  // first sample whose reference differs from the old level
  std::size_t end = 0;    // one past the last sample of the window
  double from = 0;        // reference level before the step
  double to = 0;          // reference level the step goes to (at the end of its change)
};

struct StepResponse {
  ReferenceStep step;
  double overshoot = 0;      // max excursion beyond the target, as a fraction of |to - from|
  double rise_time = 0;      // [s] from rise_low to rise_high of the step (censored, see above)
  double settling_time = 0;  // [s] from the step's start until it stays in the band (censored)
  bool rose = false;         // reached rise_high inside the window
  bool settled = false;      // inside the band at the end of the window, and stays there
};

// Throws RuntimeFailure naming the offending signal if the trace's arrays are inconsistent
// (a channel's q, q_ref or effort does not have one value per time sample, ...).
SIMTUNE_API void check_trace_shape(const Trace& trace);

// Trapezoidal integral of `values` over `time` (same length; 0 for fewer than 2 samples).
SIMTUNE_API double integrate_trapezoid(const std::vector<double>& time,
                                       const std::vector<double>& values);

// Integral error figures of one channel (index into trace.channels).
SIMTUNE_API double integral_absolute_error(const Trace& trace, std::size_t channel);
SIMTUNE_API double integral_squared_error(const Trace& trace, std::size_t channel);
SIMTUNE_API double integral_time_absolute_error(const Trace& trace, std::size_t channel);
SIMTUNE_API double max_absolute_error(const Trace& trace, std::size_t channel);

SIMTUNE_API std::vector<ReferenceStep> detect_steps(const Trace& trace, std::size_t channel,
                                                    const MetricOptions& options);
SIMTUNE_API StepResponse analyse_step(const Trace& trace, const ReferenceStep& step,
                                      const MetricOptions& options);

// Peak |error| of a channel over [t, t + event_window] after each selected event, keyed by event
// label (the maximum when a label repeats). Empty when no event is selected.
SIMTUNE_API std::map<std::string, double> peak_error_after_events(const Trace& trace,
                                                                  std::size_t channel,
                                                                  const MetricOptions& options);

SIMTUNE_API double peak_effort(const Trace& trace, std::size_t channel);
SIMTUNE_API double rms_effort(const Trace& trace, std::size_t channel);
// Fraction of samples in saturation; nullopt when the channel has no positive effort limit.
SIMTUNE_API std::optional<double> saturated_fraction(const Trace& trace, std::size_t channel,
                                                     const MetricOptions& options);
// Minimum of the clearance extra; nullopt when the trace has no such extra.
SIMTUNE_API std::optional<double> min_clearance(const Trace& trace, const MetricOptions& options);

// Every metric above in one map, with these keys (<ch> = channel name, <label> = event label):
//   iae.<ch> ise.<ch> itae.<ch> max_abs_error.<ch>       and the channel sums iae, ise, itae
//   steps.<ch> (count, always present) unsettled_steps.<ch> (when steps > 0)
//   overshoot.<ch> rise_time.<ch> settling_time.<ch>     worst over the channel's steps
//   peak_error_after_events.<ch>                         worst over the selected events
//   peak_error_after.<label>.<ch>                        per event label
//   peak_effort.<ch> rms_effort.<ch> saturated_fraction.<ch>
//   peak_effort_ratio                                    max over channels of peak / limit
//   min_clearance
// An empty trace (no samples) gives an empty map. Throws RuntimeFailure for inconsistent shapes.
SIMTUNE_API std::map<std::string, double> standard_metrics(const Trace& trace,
                                                           const MetricOptions& options);

}  // namespace simtune
