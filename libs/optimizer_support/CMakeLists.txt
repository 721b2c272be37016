# What every simtune optimiser shares: the Sobol' generator and the begin()/tell() input checks.
add_library(simtune_optimizer_support STATIC src/sobol_sequence.cpp src/optimizer_checks.cpp)
set_target_properties(simtune_optimizer_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_optimizer_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_optimizer_support PUBLIC simtune::core
  PRIVATE simtune::build_options)

if(SIMTUNE_BUILD_TESTS)
  include(GoogleTest)
  add_executable(test_optimizer_support tests/test_sobol_sequence.cpp)
  target_link_libraries(test_optimizer_support PRIVATE simtune_optimizer_support
    simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_optimizer_support PROPERTIES LABELS "unit")
endif()
