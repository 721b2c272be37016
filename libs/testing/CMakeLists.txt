# Header-only helpers for the tests of the core, the libraries and the plugins: validated
# parameters from a few given values, a closed loop without the core's episode loop, and the
# expected-exception assertions. Only test executables link it.
if(SIMTUNE_BUILD_TESTS)
  add_library(simtune_testing INTERFACE)
  target_include_directories(simtune_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(simtune_testing INTERFACE simtune::core GTest::gtest)
endif()
