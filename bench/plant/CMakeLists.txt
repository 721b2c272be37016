# bench_plant: wall time, real-time factor, steps and accuracy of the simbody.mobile_manipulator
# plant on the 25 s grab_and_go episode for each Simbody integrator (docs/plant.md, Performance).
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE simtune_mobile_manipulator_impl simtune::build_options)
target_compile_definitions(bench_plant PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
set_target_properties(bench_plant PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR})
