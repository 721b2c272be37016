# nonlinear_pid: the study's gain-scheduled PID on the shared PID law of libs/pid_law.
add_library(simtune_nonlinear_pid_impl STATIC src/nonlinear_pid.cpp)
set_target_properties(simtune_nonlinear_pid_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_nonlinear_pid_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_nonlinear_pid_impl PUBLIC simtune_pid_law simtune::core
  PRIVATE simtune::build_options)

simtune_add_plugin(NAME nonlinear_pid SOURCES src/plugin.cpp LIBRARIES simtune_nonlinear_pid_impl)
