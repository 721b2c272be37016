# Faulty plugins are contained (docs/reliability.md): plugins that throw from every lifecycle
# call, return NaN or take too long, and the tests that run studies with them.
include(GoogleTest)

simtune_add_plugin(NAME faulty_plugins SOURCES faulty_plugins.cpp
  OUTPUT_DIR ${PROJECT_BINARY_DIR}/tests/plugins/faulty NO_INSTALL)

add_executable(faults_tests faults_test.cpp kill_resume_test.cpp)
target_link_libraries(faults_tests PRIVATE simtune::core simtune::build_options GTest::gtest_main
  yaml-cpp SQLite::SQLite3)
target_include_directories(faults_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(faults_tests PRIVATE
  TEST_PLUGIN_ROOT="${PROJECT_BINARY_DIR}/tests/plugins"
  SIMTUNE_BINARY="$<TARGET_FILE:simtune>")
add_dependencies(faults_tests simtune simtune_plugin_faulty_plugins)
gtest_discover_tests(faults_tests PROPERTIES LABELS "integration" DISCOVERY_TIMEOUT 60)
