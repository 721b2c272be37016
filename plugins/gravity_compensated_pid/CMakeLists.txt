# gravity_compensated_pid: the shared PID law (libs/pid_law) plus the gravity (and optional base
# motion) feed-forward of the controller's own robot model (libs/robot_model), and the module.
add_library(simtune_gravity_compensated_pid_impl STATIC src/gravity_compensated_pid.cpp)
set_target_properties(simtune_gravity_compensated_pid_impl PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_gravity_compensated_pid_impl PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_gravity_compensated_pid_impl PUBLIC simtune_pid_law
  simtune::robot_model simtune::core PRIVATE simtune::build_options)

simtune_add_plugin(NAME gravity_compensated_pid SOURCES src/plugin.cpp
  LIBRARIES simtune_gravity_compensated_pid_impl USES_SIMBODY)
