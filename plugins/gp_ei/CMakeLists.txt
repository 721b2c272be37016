# gp_ei: Gaussian-process Bayesian optimisation (Eigen for the linear algebra, NLopt for the
# hyper-parameter fit and the acquisition search), and gp_hybrid (GP-EI with a local quadratic
# phase). A static library that the plugin, the tests and bench_optimizers link.
find_package(NLopt QUIET)
if(NOT NLopt_FOUND)
  message(FATAL_ERROR "gp_ei needs NLopt: install the Debian package 'libnlopt-cxx-dev' "
                      "(scripts/setup.sh installs every dependency)")
endif()

add_library(simtune_gp_ei_impl STATIC
  src/log_ei.cpp
  src/gaussian_process.cpp
  src/hyperparameter_fit.cpp
  src/acquisition.cpp
  src/acquisition_maximiser.cpp
  src/space_filling_design.cpp
  src/gp_ei_optimizer.cpp
  src/local_quadratic.cpp
  src/gp_hybrid_optimizer.cpp)
set_target_properties(simtune_gp_ei_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_gp_ei_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_gp_ei_impl
  PUBLIC simtune::core simtune_optimizer_support Eigen3::Eigen
  PRIVATE simtune::build_options NLopt::nlopt)

simtune_add_plugin(NAME gp_ei SOURCES src/plugin.cpp LIBRARIES simtune_gp_ei_impl)
