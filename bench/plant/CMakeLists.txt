# bench_plant: wall time, real-time factor, steps and accuracy of the simbody.mobile_manipulator
# plant on the 25 s grab_and_go episode for each Simbody integrator (docs/plant.md, Performance),
# and with MuJoCo found, the same episode on a MuJoCo peer of the plant (--mujoco).
if(NOT TARGET simtune_mobile_manipulator_impl)
  return()  # the plant's plugin is not part of this build (SIMTUNE_ONLY_PLUGINS)
endif()
add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE simtune_mobile_manipulator_impl simtune::build_options)
target_compile_definitions(bench_plant PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
set_target_properties(bench_plant PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR})

include(SimtuneMujoco)
if(NOT SIMTUNE_HAVE_MUJOCO)
  return()
endif()
add_library(simtune_mujoco_peer STATIC mujoco_arm.cpp mujoco_peer.cpp)
target_include_directories(simtune_mujoco_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_mujoco_peer
  PUBLIC simtune_mobile_manipulator_impl simtune::build_options
  PRIVATE simtune::mujoco)
target_link_libraries(bench_plant PRIVATE simtune_mujoco_peer)
target_compile_definitions(bench_plant PRIVATE SIMTUNE_HAVE_MUJOCO)

if(SIMTUNE_BUILD_TESTS)
  # The Simbody plant and its MuJoCo peer on the same episode: two engines, one trajectory.
  include(GoogleTest)
  add_executable(test_mujoco_peer test_mujoco_peer.cpp)
  target_link_libraries(test_mujoco_peer PRIVATE simtune_mujoco_peer GTest::gtest_main)
  target_compile_definitions(test_mujoco_peer PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  gtest_discover_tests(test_mujoco_peer PROPERTIES LABELS "physics" DISCOVERY_TIMEOUT 60)
endif()
