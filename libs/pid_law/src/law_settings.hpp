#pragma once
// The parameters that the `pid` and `nonlinear_pid` controllers share (derivative filter,
// anti-windup, integral limits, feed-forward, output limits), declared once and read once.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "pid_law.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"

namespace simtune::pid_law {

// Adds derivative.*, antiwindup.*, integral.*, output_limit, feed_forward.*, bumpless_reset.
void add_law_parameters(Schema& schema);

// Reads the law settings of each owned channel. `nominal` are the linear gains per owned channel
// that define the filter's N form (Tf = Td / N) and the automatic tracking time
// (Tt = sqrt(Ti * Td), or Ti when Td = 0). Throws ParameterError naming the key.
std::vector<LawSettings> read_law_settings(const Parameters& params, const PlantInfo& info,
                                           std::span<const std::size_t> channels,
                                           std::span<const LinearGains> nominal);

// reals_for() that also accepts an empty list, which then means "not given".
std::vector<double> optional_reals_for(const Parameters& params, const std::string& name,
                                       std::size_t n, double when_empty);

// The joint names of the owned channels, for telemetry and reports.
std::vector<std::string> owned_names(const PlantInfo& info, std::span<const std::size_t> channels);

}  // namespace simtune::pid_law
