#include "quadratic_cost.hpp"

#include <cmath>
#include <sstream>

#include "metric_options_schema.hpp"
#include "simtune/error.hpp"

namespace simtune::objectives {

namespace {
constexpr const char* kName = "quadratic_cost";

std::string describe_non_finite(const Trace& trace, std::size_t c,
                                const std::vector<SamplePoint>& points) {
  for (const auto& point : points) {
    const double values[] = {point.read(trace.q[c]), point.read(trace.q_ref[c]),
                             point.read(trace.effort[c])};
    const char* names[] = {"q", "q_ref", "effort"};
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(values[i])) {
        std::ostringstream out;
        out << names[i] << " of joint '" << trace.channels[c] << "' is " << values[i]
            << " at t = " << trace.time[point.lower] << " s";
        return out.str();
      }
    }
  }
  return "the sum overflowed for joint '" + trace.channels[c] + "'";
}
}  // namespace

Schema QuadraticCost::schema() {
  Schema s;
  add_joints_parameter(s);
  s.real_list("p", std::vector<double>{1.0},
              "weight of the squared position error (one value, or one per scored joint)")
      .with_bounds(0.0, std::nullopt);
  s.real_list("q", std::vector<double>{0.5},
              "weight of the squared effort (one value, or one per scored joint)")
      .with_bounds(0.0, std::nullopt);
  s.integer("samples", 246,
            "N: the cost sums k = 0..N, i.e. N + 1 points evenly spaced over the trace")
      .with_bounds(1.0, 1e7);
  s.choice("sampling", "nearest", {"nearest", "linear"},
           "read each point at the nearest recorded sample or interpolate linearly");
  s.boolean("normalise", false,
            "divide the error by angle_scale and the effort by the effort limit (default: the "
            "study's raw form)");
  s.real_list("angle_scale", std::vector<double>{0.1},
              "error scale when normalise is on (one value, or one per scored joint)")
      .with_unit("rad")
      .with_bounds(1e-12, std::nullopt);
  add_metric_parameters(s);
  return s;
}

QuadraticCost::QuadraticCost(const Parameters& params)
    : joints_(params.strings("joints"), "joints"),
      p_(params.reals("p")),
      q_(params.reals("q")),
      angle_scale_(params.reals("angle_scale")),
      intervals_(static_cast<std::size_t>(params.integer("samples"))),
      reading_(params.string("sampling") == "linear" ? SampleReading::kLinear
                                                     : SampleReading::kNearest),
      normalise_(params.boolean("normalise")),
      metric_options_(metric_options_from(params)) {
  check_per_joint_length(p_, joints_, "p");
  check_per_joint_length(q_, joints_, "q");
  check_per_joint_length(angle_scale_, joints_, "angle_scale");
}

Score QuadraticCost::evaluate(const Trace& trace) const {
  check_trace_shape(trace);
  if (trace.size() == 0) throw RuntimeFailure(std::string(kName) + ": the trace has no samples");
  const auto channels = joints_.resolve(trace, kName);
  const auto p = per_selected_joint(p_, channels.size(), "p", kName);
  const auto q = per_selected_joint(q_, channels.size(), "q", kName);
  const auto scale = per_selected_joint(angle_scale_, channels.size(), "angle_scale", kName);
  const auto points = even_sample_points(trace.time, intervals_, reading_);

  Score score;
  score.metrics = standard_metrics(trace, metric_options_);
  double total_error = 0, total_effort = 0;
  for (std::size_t j = 0; j < channels.size(); ++j) {
    const std::size_t c = channels[j];
    double error_scale = 1, effort_scale = 1;
    if (normalise_) {
      error_scale = scale[j];
      effort_scale = c < trace.effort_limit.size() ? trace.effort_limit[c] : 0.0;
      if (!(effort_scale > 0) || !std::isfinite(effort_scale))
        throw RuntimeFailure(std::string(kName) +
                             ": normalise needs a positive effort limit for "
                             "joint '" +
                             trace.channels[c] + "'; the trace has none");
    }
    double error_term = 0, effort_term = 0;
    for (const auto& point : points) {
      const double e = (point.read(trace.q[c]) - point.read(trace.q_ref[c])) / error_scale;
      const double u = point.read(trace.effort[c]) / effort_scale;
      error_term += p[j] * e * e;
      effort_term += q[j] * u * u;
    }
    if (!std::isfinite(error_term + effort_term))
      throw RuntimeFailure(std::string(kName) + ": the cost is not finite (" +
                           describe_non_finite(trace, c, points) + ")");
    const std::string& name = trace.channels[c];
    score.metrics["cost." + name] = error_term + effort_term;
    score.metrics["cost_error." + name] = error_term;
    score.metrics["cost_effort." + name] = effort_term;
    total_error += error_term;
    total_effort += effort_term;
  }
  score.cost = total_error + total_effort;
  if (!std::isfinite(score.cost))
    throw RuntimeFailure(std::string(kName) + ": the total cost overflowed");
  score.metrics["cost"] = score.cost;
  score.metrics["cost_error"] = total_error;
  score.metrics["cost_effort"] = total_effort;
  return score;
}

}  // namespace simtune::objectives
