# The plugin SDK from the outside: install this build into a temporary prefix, build the template
# plugin project (docs/examples), plugins the loader must refuse (tests/external/broken_plugins)
# and the plugin guide's walk-through against it, and load them with the installed `simtune`
# (run_external_test.cmake says what is checked).
# It runs the first-party Simbody plant, iae_cost and random_search; a build without them
# (SIMTUNE_ONLY_PLUGINS) has nothing to run the plugins with.
foreach(needed simbody_mobile_manipulator objectives baseline_optimizers)
  if(NOT TARGET simtune_plugin_${needed})
    message(STATUS "tests/external: plugin folder '${needed}' is not built; "
                   "the out-of-tree plugin test is not registered")
    return()
  endif()
endforeach()

# Under SIMTUNE_SANITIZE the installed libsimtune carries the sanitizer runtimes into every
# program an author links against it, which is not the SDK authors get; the release build runs the
# full test, and the sanitizer build reports it as skipped (SIMTUNE_EXTERNAL_UNDER_SANITIZERS=ON
# runs it there too).
option(SIMTUNE_EXTERNAL_UNDER_SANITIZERS "Run tests/external in a sanitizer build as well" OFF)
if(SIMTUNE_SANITIZE AND NOT SIMTUNE_EXTERNAL_UNDER_SANITIZERS)
  add_test(NAME external.plugin_sdk COMMAND ${CMAKE_COMMAND} -E echo
    "SKIPPED: the out-of-tree plugin SDK test runs in the release build, not under "
    "SIMTUNE_SANITIZE (set SIMTUNE_EXTERNAL_UNDER_SANITIZERS=ON to run it here)")
  set_tests_properties(external.plugin_sdk PROPERTIES LABELS integration
                       SKIP_REGULAR_EXPRESSION "SKIPPED:")
  return()
endif()

set(SIMTUNE_EXTERNAL_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME external.plugin_sdk
  COMMAND ${CMAKE_COMMAND}
    -DSIMTUNE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DSIMTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${SIMTUNE_EXTERNAL_WORK_DIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_external_test.cmake)
# It installs everything the build produced (so it runs after a full build, as in CI) and builds
# three small projects with two jobs each.
set_tests_properties(external.plugin_sdk PROPERTIES
  LABELS integration
  TIMEOUT 1500
  PROCESSORS 2)
