# bench/seeds/seed_sweep.py: one spec on several seeds (`simtune run --seed`), the spread of its
# compare stage (docs/reproduction.md). A script, not a program; its test runs it on a small study.
if(SIMTUNE_BUILD_TESTS AND EXISTS /usr/bin/python3)
  add_test(NAME bench.seed_sweep
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_seed_sweep.py
                   $<TARGET_FILE:simtune> ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/tests/plugins/good)
  set_tests_properties(bench.seed_sweep PROPERTIES LABELS integration TIMEOUT 600
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
