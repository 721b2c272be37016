# Synthetic benchmark problems (Branin, Hartmann-3/6, Rosenbrock-5, Ackley-5) behind the Problem
# interface. The implementation is a static library so that tests and bench_optimizers can use it
# without loading the plugin.
add_library(simtune_problems_synthetic_impl STATIC
  synthetic_functions.cpp
  synthetic_problem.cpp)
set_target_properties(simtune_problems_synthetic_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_problems_synthetic_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_problems_synthetic_impl PUBLIC simtune::core
                      PRIVATE simtune::build_options)

simtune_add_plugin(NAME problems_synthetic SOURCES plugin.cpp
                   LIBRARIES simtune_problems_synthetic_impl)

if(SIMTUNE_BUILD_TESTS)
  include(GoogleTest)
  add_executable(test_problems_synthetic tests/test_synthetic_functions.cpp)
  target_link_libraries(test_problems_synthetic PRIVATE simtune_problems_synthetic_impl
                        simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_problems_synthetic PROPERTIES LABELS "unit")
endif()
