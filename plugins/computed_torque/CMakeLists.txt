# computed_torque: computed-torque tracking (M^ v + c^ + g^, optional base feed-forward) on the
# controller's own robot model (libs/robot_model), and the plugin module.
add_library(simtune_computed_torque_impl STATIC src/computed_torque.cpp)
set_target_properties(simtune_computed_torque_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_computed_torque_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_computed_torque_impl PUBLIC simtune::robot_model simtune::core
  PRIVATE simtune::build_options)

simtune_add_plugin(NAME computed_torque SOURCES src/plugin.cpp
  LIBRARIES simtune_computed_torque_impl USES_SIMBODY)
