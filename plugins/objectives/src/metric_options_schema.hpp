#pragma once
// The `metrics.*` parameters every objective shares: how the standard metrics (simtune/metrics.hpp)
// that go into Score::metrics are measured.
#include "simtune/metrics.hpp"
#include "simtune/parameters.hpp"

namespace simtune::objectives {

void add_metric_parameters(Schema& schema);
// Throws ParameterError for inconsistent combinations (rise_low >= rise_high).
MetricOptions metric_options_from(const Parameters& params);

}  // namespace simtune::objectives
