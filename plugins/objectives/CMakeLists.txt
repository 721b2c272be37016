# Objectives: quadratic_cost (the study's J) and the integral-error costs. The implementation is a
# static library so that the unit tests construct the classes directly.
add_library(simtune_objectives_impl STATIC
  src/even_samples.cpp
  src/integral_error_cost.cpp
  src/joint_selection.cpp
  src/metric_options_schema.cpp
  src/quadratic_cost.cpp)
set_target_properties(simtune_objectives_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_objectives_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_objectives_impl PUBLIC simtune::core PRIVATE simtune::build_options)

simtune_add_plugin(NAME objectives SOURCES src/plugin.cpp LIBRARIES simtune_objectives_impl)
