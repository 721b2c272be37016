// libFuzzer target: the bench suite loader (load_suite).
#include <cstddef>
#include <cstdint>

#include "loader_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  simtune::fuzz::check_suite(data, size);
  return 0;
}
