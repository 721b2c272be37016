# dob_pid: a disturbance observer around the shared PID law (libs/pid_law), its nominal inertia
# from the controller's own robot model (libs/robot_model) or given, and the plugin module.
add_library(simtune_dob_pid_impl STATIC src/dob_pid.cpp)
set_target_properties(simtune_dob_pid_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_dob_pid_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_dob_pid_impl PUBLIC simtune_pid_law simtune::robot_model
  simtune::core PRIVATE simtune::build_options)

simtune_add_plugin(NAME dob_pid SOURCES src/plugin.cpp LIBRARIES simtune_dob_pid_impl
  USES_SIMBODY)
