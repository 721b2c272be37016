# bench_controllers: the cost per episode of each controller family on the study's plant, and the
# J floor of the grab-and-go episode (docs/performance.md, docs/reproduction.md section 9).
if(TARGET simtune_mobile_manipulator_impl AND TARGET simtune_pid_impl AND
   TARGET simtune_computed_torque_impl AND TARGET simtune_gravity_compensated_pid_impl AND
   TARGET simtune_dob_pid_impl AND TARGET simtune_objectives_impl)
  add_executable(bench_controllers bench_controllers.cpp)
  target_link_libraries(bench_controllers PRIVATE simtune_mobile_manipulator_impl simtune_pid_impl
    simtune_computed_torque_impl simtune_gravity_compensated_pid_impl simtune_dob_pid_impl
    simtune_objectives_impl simtune::build_options)
  target_compile_definitions(bench_controllers PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  set_target_properties(bench_controllers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR})
endif()
