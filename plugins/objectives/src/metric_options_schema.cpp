#include "metric_options_schema.hpp"

namespace simtune::objectives {

void add_metric_parameters(Schema& schema) {
  const MetricOptions d;
  schema.choice("metrics.steps", "reference", {"reference", "events"},
                "detect reference steps from changes of q_ref, or start one at each event");
  schema.real("metrics.min_step", d.min_step, "smallest reference change counted as a step")
      .with_unit("rad")
      .with_bounds(0.0, std::nullopt);
  schema.real("metrics.merge_gap", d.merge_gap, "reference changes closer than this are one step")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  schema.real("metrics.rise_low", d.rise_low, "rise time starts at this fraction of the step")
      .with_bounds(0.0, 1.0);
  schema.real("metrics.rise_high", d.rise_high, "rise time ends at this fraction of the step")
      .with_bounds(0.0, 1.0);
  schema
      .real("metrics.settling_band", d.settling_band,
            "settled = within this fraction of the step size of the target")
      .with_bounds(1e-6, 1.0);
  schema
      .real("metrics.event_window", d.event_window,
            "peak error after an event is taken over this long a window")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  schema.string_list("metrics.event_labels", std::vector<std::string>{},
                     "events used for event metrics; empty = every labelled event");
  schema
      .real("metrics.saturation_eps", d.saturation_eps,
            "saturated when |effort| >= (1 - eps) * effort limit")
      .with_bounds(0.0, 1.0);
  schema.string("metrics.clearance", d.clearance_name,
                "name of the plant extra carrying the clearance to obstacles");
}

MetricOptions metric_options_from(const Parameters& params) {
  MetricOptions o;
  o.step_detection = params.string("metrics.steps") == "events" ? StepDetection::kEvents
                                                                : StepDetection::kReferenceChanges;
  o.min_step = params.real("metrics.min_step");
  o.merge_gap = params.real("metrics.merge_gap");
  o.rise_low = params.real("metrics.rise_low");
  o.rise_high = params.real("metrics.rise_high");
  if (!(o.rise_low < o.rise_high))
    throw ParameterError("metrics.rise_low", "rise_low (" + std::to_string(o.rise_low) +
                                                 ") must be below rise_high (" +
                                                 std::to_string(o.rise_high) + ")");
  o.settling_band = params.real("metrics.settling_band");
  o.event_window = params.real("metrics.event_window");
  o.event_labels = params.strings("metrics.event_labels");
  o.saturation_eps = params.real("metrics.saturation_eps");
  o.clearance_name = params.string("metrics.clearance");
  return o;
}

}  // namespace simtune::objectives
