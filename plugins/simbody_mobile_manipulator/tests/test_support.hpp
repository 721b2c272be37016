#pragma once
// Helpers for the plant's tests: paths into models/, parameter sets completed against the schema,
// temporary files.
#include <map>
#include <string>

#include "mobile_manipulator_plant.hpp"
#include "simtune/parameters.hpp"

namespace simtune::mobile_manipulator::testing {

std::string model_path(const std::string& relative);  // SIMTUNE_SOURCE_ROOT/models/<relative>

// Parameters for the plant: `values` override the schema defaults.
Parameters plant_parameters(const std::map<std::string, Value>& values);

// Writes `text` to a fresh file in the temporary folder and returns its path.
std::string write_temp_file(const std::string& name, const std::string& text);

}  // namespace simtune::mobile_manipulator::testing
