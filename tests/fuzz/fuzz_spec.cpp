// libFuzzer target: the spec loader: load_spec, validate_spec and the checks of `simtune check`.
#include <cstddef>
#include <cstdint>

#include "loader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  simtune::fuzz::check_spec(data, size);
  return 0;
}
