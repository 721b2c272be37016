// libFuzzer target: the URDF-to-Simbody builder (robot description, Simbody system, FCL monitor).
#include <cstddef>
#include <cstdint>

#include "loader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  simtune::fuzz::check_urdf(data, size);
  return 0;
}
