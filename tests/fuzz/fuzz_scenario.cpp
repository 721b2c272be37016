// libFuzzer target: the mobile manipulator's scenario loader.
#include <cstddef>
#include <cstdint>

#include "loader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  simtune::fuzz::check_scenario(data, size);
  return 0;
}
