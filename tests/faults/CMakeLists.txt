# Faulty plugins are contained (docs/reliability.md): plugins that throw from every lifecycle
# call, return NaN or take too long, and the tests that run studies with them.
include(GoogleTest)

simtune_add_plugin(NAME faulty_plugins SOURCES faulty_plugins.cpp
  OUTPUT_DIR ${PROJECT_BINARY_DIR}/tests/plugins/faulty NO_INSTALL)

# One library per manifest fault (bad_manifest_plugin.cpp): 0 is a valid manifest whose create()
# returns null; 1-7 and 9 are refused at load; 8 crashes in its manifest function and 10's create()
# returns a bad pointer, each in its own folder, so that only the tests that want them load them.
foreach(fault RANGE 10)
  if(fault EQUAL 8)
    set(bad_manifest_dir ${PROJECT_BINARY_DIR}/tests/plugins/crashing_manifest)
  elseif(fault EQUAL 10)
    set(bad_manifest_dir ${PROJECT_BINARY_DIR}/tests/plugins/bad_pointer)
  else()
    set(bad_manifest_dir ${PROJECT_BINARY_DIR}/tests/plugins/bad_manifest)
  endif()
  simtune_add_plugin(NAME bad_manifest_${fault} SOURCES bad_manifest_plugin.cpp
    OUTPUT_DIR ${bad_manifest_dir} NO_INSTALL)
  target_compile_definitions(simtune_plugin_bad_manifest_${fault} PRIVATE BAD_MANIFEST=${fault})
  list(APPEND bad_manifest_targets simtune_plugin_bad_manifest_${fault})
endforeach()

add_executable(faults_tests faults_test.cpp kill_resume_test.cpp plugin_loading_test.cpp
  run_folder_test.cpp refusals_test.cpp)
target_link_libraries(faults_tests PRIVATE simtune::core simtune_testing simtune::build_options GTest::gtest_main
  yaml-cpp SQLite::SQLite3)
target_include_directories(faults_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(faults_tests PRIVATE
  TEST_PLUGIN_ROOT="${PROJECT_BINARY_DIR}/tests/plugins"
  SIMTUNE_BINARY="$<TARGET_FILE:simtune>")
add_dependencies(faults_tests simtune simtune_plugin_faulty_plugins ${bad_manifest_targets})
gtest_discover_tests(faults_tests PROPERTIES LABELS "integration" DISCOVERY_TIMEOUT 60)
