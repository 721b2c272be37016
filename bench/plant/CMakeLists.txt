# bench_plant: wall time, real-time factor, steps and accuracy of the simbody.mobile_manipulator
# plant on the 25 s grab_and_go episode for each Simbody integrator (docs/plant.md, Performance).
if(NOT TARGET simtune_mobile_manipulator_impl)
  return()  # the plant's plugin is not part of this build (SIMTUNE_ONLY_PLUGINS)
endif()
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE simtune_mobile_manipulator_impl simtune::build_options)
target_compile_definitions(bench_plant PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
set_target_properties(bench_plant PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR})
