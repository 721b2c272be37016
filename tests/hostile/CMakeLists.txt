# Hostile trials (docs/reliability.md): wild pid / nonlinear_pid parameters on the Simbody plant.
include(GoogleTest)
foreach(needed simbody_mobile_manipulator pid nonlinear_pid objectives)
  if(NOT TARGET simtune_plugin_${needed})
    return()  # a plugin it runs is not part of this build (SIMTUNE_ONLY_PLUGINS)
  endif()
endforeach()

# 1,000 trials take about two minutes in Release; the sanitizer build runs fewer (each trial is
# several times slower there) so that CI stays within its budget.
if(SIMTUNE_SANITIZE)
  set(hostile_default 200)
else()
  set(hostile_default 1000)
endif()
set(SIMTUNE_HOSTILE_TRIALS ${hostile_default} CACHE STRING
  "Trials of the hostile-trials test (the environment variable of the same name overrides)")

add_executable(hostile_trials_test hostile_trials_test.cpp)
target_link_libraries(hostile_trials_test PRIVATE simtune::core simtune::build_options
  GTest::gtest_main yaml-cpp)
target_include_directories(hostile_trials_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(hostile_trials_test PRIVATE
  SIMTUNE_HOSTILE_DEFAULT_TRIALS=${SIMTUNE_HOSTILE_TRIALS}
  SIMTUNE_HOSTILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SIMTUNE_HOSTILE_PLUGIN_DIR="${SIMTUNE_PLUGIN_DIR}")
add_dependencies(hostile_trials_test simtune_plugin_simbody_mobile_manipulator simtune_plugin_pid
  simtune_plugin_nonlinear_pid simtune_plugin_objectives)
gtest_discover_tests(hostile_trials_test PROPERTIES LABELS "integration;hostile" TIMEOUT 900
  DISCOVERY_TIMEOUT 60)
