#include "test_support.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace simtune::mobile_manipulator::testing {

std::string model_path(const std::string& relative) {
  return std::string(SIMTUNE_SOURCE_ROOT) + "/models/" + relative;
}

Parameters plant_parameters(const std::map<std::string, Value>& values) {
  Parameters given;
  for (const auto& [key, value] : values) given.set(key, value);
  return complete(MobileManipulatorPlant::schema(), given);
}

std::string write_temp_file(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("simtune_mm_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace simtune::mobile_manipulator::testing
