# gp_ei: Gaussian-process Bayesian optimisation (Eigen for the linear algebra, NLopt for the
# hyper-parameter fit and the acquisition search). A static library that the plugin, the tests
# and bench_optimizers link.
find_package(NLopt QUIET)
if(NOT NLopt_FOUND)
  message(FATAL_ERROR "gp_ei needs NLopt: install the Debian package 'libnlopt-cxx-dev' "
                      "(scripts/setup.sh installs every dependency)")
endif()

add_library(simtune_gp_ei_impl STATIC
  log_ei.cpp
  gaussian_process.cpp
  hyperparameter_fit.cpp
  acquisition.cpp
  acquisition_maximiser.cpp
  space_filling_design.cpp
  gp_ei_optimizer.cpp
  local_quadratic.cpp
  gp_hybrid_optimizer.cpp)
set_target_properties(simtune_gp_ei_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_gp_ei_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_gp_ei_impl
  PUBLIC simtune::core simtune_optimizer_common Eigen3::Eigen
  PRIVATE simtune::build_options NLopt::nlopt)

simtune_add_plugin(NAME gp_ei SOURCES plugin.cpp LIBRARIES simtune_gp_ei_impl)

if(SIMTUNE_BUILD_TESTS)
  include(GoogleTest)
  add_executable(test_gp_ei
    tests/test_log_ei.cpp
    tests/test_gaussian_process.cpp
    tests/test_gp_ei_optimizer.cpp
    tests/test_gp_hybrid.cpp)
  target_link_libraries(test_gp_ei PRIVATE simtune_gp_ei_impl simtune_baseline_optimizers_impl
                        simtune_problems_synthetic_impl simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_gp_ei PROPERTIES LABELS "unit")
endif()
