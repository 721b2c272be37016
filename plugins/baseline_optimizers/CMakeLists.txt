# Comparator optimisers (random_search, sobol, nlopt) and the pieces every simtune optimiser
# shares (Sobol' generator, begin/tell checks). Static libraries so that tests, gp_ei and
# bench_optimizers link them directly.
find_package(NLopt QUIET)
if(NOT NLopt_FOUND)
  message(FATAL_ERROR "baseline_optimizers needs NLopt: install the Debian package "
                      "'libnlopt-cxx-dev' (scripts/setup.sh installs every dependency)")
endif()

add_library(simtune_optimizer_common STATIC sobol_sequence.cpp optimizer_checks.cpp)
set_target_properties(simtune_optimizer_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_optimizer_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_optimizer_common PUBLIC simtune::core PRIVATE simtune::build_options)

add_library(simtune_baseline_optimizers_impl STATIC
  random_search.cpp
  sobol_search.cpp
  nlopt_search.cpp)
set_target_properties(simtune_baseline_optimizers_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_baseline_optimizers_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_baseline_optimizers_impl
  PUBLIC simtune::core simtune_optimizer_common Threads::Threads
  PRIVATE simtune::build_options NLopt::nlopt)

simtune_add_plugin(NAME baseline_optimizers SOURCES plugin.cpp
                   LIBRARIES simtune_baseline_optimizers_impl)

if(SIMTUNE_BUILD_TESTS)
  include(GoogleTest)
  add_executable(test_baseline_optimizers
    tests/test_sobol_sequence.cpp
    tests/test_baseline_optimizers.cpp)
  target_link_libraries(test_baseline_optimizers PRIVATE simtune_baseline_optimizers_impl
                        simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_baseline_optimizers PROPERTIES LABELS "unit")
endif()
