# pid: the `pid` controller with Ziegler-Nichols tuning (simtune_pid_impl) on the shared PID law
# of libs/pid_law, and the plugin module.
add_library(simtune_pid_impl STATIC
  src/oscillation_analysis.cpp
  src/pid_controller.cpp
  src/zn_experiment.cpp
  src/zn_rules.cpp
  src/zn_tuning.cpp)
set_target_properties(simtune_pid_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_pid_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_pid_impl PUBLIC simtune_pid_law simtune::core
  PRIVATE simtune::build_options)

simtune_add_plugin(NAME pid SOURCES src/plugin.cpp LIBRARIES simtune_pid_impl)
