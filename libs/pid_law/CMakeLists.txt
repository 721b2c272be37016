# The discrete PID law and its shared parameters (derivative filter, anti-windup, limits), used
# by the `pid`, `nonlinear_pid`, `gravity_compensated_pid` and `dob_pid` plugins (seeded_gains: the
# seeded, optionally relative kp, ki, kd of the last two). Tested through the controllers.
add_library(simtune_pid_law STATIC src/law_settings.cpp src/pid_law.cpp src/seeded_gains.cpp)
set_target_properties(simtune_pid_law PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_pid_law PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_pid_law PUBLIC simtune::core PRIVATE simtune::build_options)
