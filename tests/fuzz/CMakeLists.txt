# Fuzzing the loaders (docs/reliability.md). Two parts:
#  - always: fuzz_regressions, a GoogleTest that replays every crashing input kept in
#    regressions/<target>/ and every seed through the same harness the fuzzers use;
#  - with SIMTUNE_FUZZ=ON (clang, `cmake --preset fuzz`): one libFuzzer executable per loader and
#    two CTest tests per target: `fuzz.<target>` (label `fuzz`) tries SIMTUNE_FUZZ_RUNS inputs from
#    a fixed seed, the same on every machine; `fuzz_explore.<target>` (label `fuzz_explore`)
#    searches for SIMTUNE_FUZZ_SECONDS and grows the corpus in build/<dir>/tests/fuzz/corpus/.
#    Build them with `cmake --build --preset fuzz --target simtune_fuzz_all`, run with
#    `ctest --preset fuzz -L fuzz` or `-L fuzz_explore`.
include(GoogleTest)
if(NOT TARGET simtune_mobile_manipulator_impl)
  return()  # the harness reads scenarios and URDFs with the plant's code (SIMTUNE_ONLY_PLUGINS)
endif()

set(fuzz_source_root ${CMAKE_CURRENT_SOURCE_DIR})

add_library(simtune_fuzz_harness STATIC loader_harness.cpp)
target_include_directories(simtune_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(simtune_fuzz_harness PUBLIC simtune::core simtune::build_options
  simtune::mobile_manipulator_impl yaml-cpp)
target_compile_definitions(simtune_fuzz_harness PRIVATE
  SIMTUNE_FUZZ_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/good"
  SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
add_dependencies(simtune_fuzz_harness simtune_plugin_test_plugins)

add_executable(fuzz_regressions regression_test.cpp)
target_link_libraries(fuzz_regressions PRIVATE simtune_fuzz_harness GTest::gtest_main)
target_compile_definitions(fuzz_regressions PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
gtest_discover_tests(fuzz_regressions PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

if(NOT SIMTUNE_FUZZ)
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SIMTUNE_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()
set(SIMTUNE_FUZZ_SECONDS 60 CACHE STRING
  "Fuzzing time per target for the `fuzz_explore` CTest tests [s]")
set(SIMTUNE_FUZZ_RUNS 30000 CACHE STRING
  "Inputs per target for the `fuzz` CTest tests (fixed seed: the same inputs on every machine)")
set(SIMTUNE_FUZZ_SEED 20261215 CACHE STRING "libFuzzer -seed of the `fuzz` CTest tests")
set(SIMTUNE_FUZZ_INPUT_TIMEOUT 20 CACHE STRING "libFuzzer -timeout: one input slower than this [s] is a hang")

# Every simtune target gets coverage instrumentation and the sanitizers, so the fuzzers see the
# core, the test plugins and the mobile manipulator code (Debian's yaml-cpp, urdfdom, Simbody
# and FCL are not instrumented: crashes there are still caught, coverage is not guided there).
target_compile_options(simtune_build_options INTERFACE -fsanitize=fuzzer-no-link)
if(NOT SIMTUNE_SANITIZE)
  target_compile_options(simtune_build_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(simtune_build_options INTERFACE -fsanitize=address,undefined)
endif()
# Simbody's headers pun matrix rows (see the file): not instrumented by UBSan.
target_compile_options(simtune_build_options INTERFACE
  -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/simbody_ignorelist.txt)

add_custom_target(simtune_fuzz_all)
# target -> seed directories (those that exist in this checkout) and its dictionary.
set(fuzz_seeds_spec ${fuzz_source_root}/seeds/spec ${PROJECT_SOURCE_DIR}/bench/specs)
set(fuzz_seeds_suite ${fuzz_source_root}/seeds/suite ${PROJECT_SOURCE_DIR}/models/suites
  ${PROJECT_SOURCE_DIR}/bench/specs)
set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/models/scenarios)
set(fuzz_seeds_urdf ${PROJECT_SOURCE_DIR}/models/robots)
set(fuzz_dict_spec spec)
set(fuzz_dict_suite spec)
set(fuzz_dict_scenario scenario)
set(fuzz_dict_urdf urdf)

foreach(target spec suite scenario urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE simtune_fuzz_harness)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(simtune_fuzz_all fuzz_${target})

  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target})
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  set(dirs_without_corpus)
  foreach(seed_dir ${fuzz_seeds_${target}} ${fuzz_source_root}/regressions/${target})
    if(IS_DIRECTORY ${seed_dir})
      list(APPEND dirs_without_corpus ${seed_dir})
    endif()
  endforeach()
  set(dirs ${corpus} ${dirs_without_corpus})
  set(options -timeout=${SIMTUNE_FUZZ_INPUT_TIMEOUT} -rss_limit_mb=2560 -max_len=16384
      -dict=${fuzz_source_root}/dictionaries/${fuzz_dict_${target}}.dict
      -artifact_prefix=${artifacts}/ -print_final_stats=1)
  set(environment
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  # The gate: a fixed number of inputs from a fixed seed, mutated from the sources into a corpus
  # folder emptied first (libFuzzer writes into its first folder; nothing a previous run found
  # changes what this one tries). As much search on a fast machine as on a slow one; not
  # bit-for-bit the same inputs, since coverage feedback also sees timing-dependent branches
  # (the episode's wall-time budget checks), which differ by a few edges between two runs.
  set(gate_corpus ${CMAKE_CURRENT_BINARY_DIR}/gate_corpus/${target})
  add_test(NAME fuzz.${target}
    COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" fuzz
            ${gate_corpus} $<TARGET_FILE:fuzz_${target}> -seed=${SIMTUNE_FUZZ_SEED}
            -runs=${SIMTUNE_FUZZ_RUNS} ${options} ${gate_corpus} ${dirs_without_corpus})
  set_tests_properties(fuzz.${target} PROPERTIES LABELS "fuzz" TIMEOUT 1800
    ENVIRONMENT "${environment}")
  # Exploration: SIMTUNE_FUZZ_SECONDS of search that grows the corpus (the first directory
  # receives new inputs; the others, the sources, are only read). What it finds depends on the
  # machine's speed and on earlier runs; CI reports it rather than failing on it.
  add_test(NAME fuzz_explore.${target}
    COMMAND fuzz_${target} -max_total_time=${SIMTUNE_FUZZ_SECONDS} ${options} ${dirs})
  math(EXPR budget "${SIMTUNE_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz_explore.${target} PROPERTIES LABELS "fuzz_explore" TIMEOUT ${budget}
    ENVIRONMENT "${environment}")
endforeach()
