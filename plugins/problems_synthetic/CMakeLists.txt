# Synthetic benchmark problems (Branin, Hartmann-3/6, Rosenbrock-5, Ackley-5) behind the Problem
# interface. The implementation is a static library so that tests and bench_optimizers can use it
# without loading the plugin.
add_library(simtune_problems_synthetic_impl STATIC
  src/synthetic_functions.cpp
  src/synthetic_problem.cpp)
set_target_properties(simtune_problems_synthetic_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_problems_synthetic_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_problems_synthetic_impl PUBLIC simtune::core
                      PRIVATE simtune::build_options)

simtune_add_plugin(NAME problems_synthetic SOURCES src/plugin.cpp
                   LIBRARIES simtune_problems_synthetic_impl)
