# bench_optimizers: optimiser plugins on Problem plugins (built-in or third-party), seeds x
# evaluations, simple regret or best cost, and optimiser overhead; per-seed rows for
# compare_optimizers.py. Built on the public study API alone (simtune/study_api.hpp: no core/src
# header, no yaml-cpp), as a program of a user of the SDK would be, and installed with the SDK.
add_executable(bench_optimizers bench_optimizers.cpp)
target_link_libraries(bench_optimizers PRIVATE simtune::core nlohmann_json::nlohmann_json
                      simtune::build_options)
set_target_properties(bench_optimizers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR}
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The plugins are runtime dependencies: build them with the program.
foreach(plugin gp_ei baseline_optimizers problems_synthetic)
  if(TARGET simtune_plugin_${plugin})  # SIMTUNE_ONLY_PLUGINS may leave some out
    add_dependencies(bench_optimizers simtune_plugin_${plugin})
  endif()
endforeach()
install(TARGETS bench_optimizers RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# compare_optimizers.py (significance tests on --per-seed output) is a script, not a program; the
# test runs the bench on Branin and the script on hand-made samples with known p-values. It needs
# scipy in Debian's interpreter (python3-scipy, scripts/setup.sh).
if(SIMTUNE_BUILD_TESTS AND EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import scipy"
                  RESULT_VARIABLE simtune_bench_optimizers_scipy OUTPUT_QUIET ERROR_QUIET)
  if(simtune_bench_optimizers_scipy EQUAL 0)
    add_test(NAME bench.optimizers_per_seed
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_bench_optimizers.py
                     $<TARGET_FILE:bench_optimizers>)
    set_tests_properties(bench.optimizers_per_seed PROPERTIES LABELS integration TIMEOUT 600
                         ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  else()
    message(WARNING "/usr/bin/python3 has no scipy: bench.optimizers_per_seed is not registered "
                    "(scripts/setup.sh installs python3-scipy)")
  endif()
endif()
