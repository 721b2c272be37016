# Comparator optimisers (random_search, sobol, nlopt). A static library so that the tests and
# bench_optimizers link the classes directly; the Sobol' generator and the begin()/tell() checks
# come from libs/optimizer_support.
find_package(NLopt QUIET)
if(NOT NLopt_FOUND)
  message(FATAL_ERROR "baseline_optimizers needs NLopt: install the Debian package "
                      "'libnlopt-cxx-dev' (scripts/setup.sh installs every dependency)")
endif()

add_library(simtune_baseline_optimizers_impl STATIC
  src/random_search.cpp
  src/sobol_search.cpp
  src/nlopt_search.cpp)
set_target_properties(simtune_baseline_optimizers_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_baseline_optimizers_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_baseline_optimizers_impl
  PUBLIC simtune::core simtune_optimizer_support Threads::Threads
  PRIVATE simtune::build_options NLopt::nlopt)

simtune_add_plugin(NAME baseline_optimizers SOURCES src/plugin.cpp
                   LIBRARIES simtune_baseline_optimizers_impl)
