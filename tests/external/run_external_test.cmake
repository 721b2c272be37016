# The plugin SDK as a third-party author meets it, driven by `cmake -P`:
#   1. installs the just-built simtune into a fresh prefix (cmake --install) and checks the layout
#      (public headers only, the CMake package, libsimtune, plugins, models);
#   2. configures and builds docs/examples/ against that prefix with its own cmake invocation and
#      runs its unit tests; checks that the plugin exports nothing but its manifest function;
#   3. with SIMTUNE_PLUGIN_PATH pointing at the result, asks the installed `simtune` for its plugins
#      (--json) and for a schema, and runs a spec that uses the new controller and objective with
#      the first-party simbody.mobile_manipulator plant: both load, and switching the controller's
#      gravity estimate off changes the cost;
#   4. builds plugins that the loader must refuse (the next ABI, a bad manifest, an undefined
#      symbol, no manifest, ...), makes unsafe and duplicate copies, and checks that each refusal
#      is the message that docs/plugin-guide.md shows;
#   5. follows docs/plugin-guide.md's walk-through literally: writes the files it shows into an
#      empty folder, builds them the way it says and checks that `simtune plugins` lists the
#      plugin;
#   6. builds a third-party Problem plugin (problem_plugin/), shows it with `simtune describe` and
#      benchmarks it with the installed `bench_optimizers` through --plugin-path and
#      SIMTUNE_PLUGIN_PATH.
#
# Variables (all required): SIMTUNE_BUILD_DIR, SIMTUNE_SOURCE_DIR, WORK_DIR, GENERATOR,
# CXX_COMPILER, BUILD_TYPE.
cmake_minimum_required(VERSION 3.25)

foreach(var SIMTUNE_BUILD_DIR SIMTUNE_SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_external_test.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(logs ${WORK_DIR}/logs)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${logs})
# Nothing from the caller's environment may decide what is found.
unset(ENV{SIMTUNE_PLUGIN_PATH})
unset(ENV{simtune_DIR})

set_property(GLOBAL PROPERTY external_test_steps 0)
# run(<label> <command...>): runs a command, keeps its output in logs/, stops the test with the
# output if it fails. The output is left in run_output.
function(run label)
  get_property(n GLOBAL PROPERTY external_test_steps)
  math(EXPR n "${n} + 1")
  set_property(GLOBAL PROPERTY external_test_steps ${n})
  string(REGEX REPLACE "[^A-Za-z0-9]+" "_" file_label "${label}")
  set(log ${logs}/${n}_${file_label}.log)
  string(TIMESTAMP started "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 900)
  string(TIMESTAMP finished "%s")
  math(EXPR seconds "${finished} - ${started}")
  message(STATUS "[${n}] ${label} (${seconds} s)")
  file(WRITE ${log} "$ ${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}\n--- exit: ${rc}\n")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step '${label}' failed (exit ${rc}):\n  ${ARGN}\n"
                        "--- stdout\n${out}\n--- stderr\n${err}\n(log: ${log})")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
  set(run_errors "${err}" PARENT_SCOPE)
endfunction()

function(expect condition_text)
  message(FATAL_ERROR "expectation failed: ${condition_text}")
endfunction()

# configure_and_build(<label> <source> <binary>): the author's own cmake invocation.
function(configure_and_build label source binary)
  run("configure ${label}" ${CMAKE_COMMAND} -S ${source} -B ${binary} -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
      -DCMAKE_PREFIX_PATH=${prefix})
  # It must have found the simtune just installed, not another one on the machine.
  file(STRINGS ${binary}/CMakeCache.txt found_dir REGEX "^simtune_DIR:")
  if(NOT found_dir STREQUAL "simtune_DIR:PATH=${prefix}/lib/cmake/simtune")
    expect("${label} found simtune at '${found_dir}', not in ${prefix}/lib/cmake/simtune")
  endif()
  run("build ${label}" ${CMAKE_COMMAND} --build ${binary} --parallel 2)
  set(run_output "${run_output}" PARENT_SCOPE)
endfunction()

# ---------------------------------------------------------------------------------------------
# 1. Install into a fresh prefix.
run("install simtune" ${CMAKE_COMMAND} --install ${SIMTUNE_BUILD_DIR} --prefix ${prefix})
set(simtune ${prefix}/bin/simtune)
foreach(f bin/simtune include/simtune/plugin.hpp include/simtune/simtune.hpp
          include/simtune/version.hpp lib/cmake/simtune/simtuneConfig.cmake
          lib/cmake/simtune/simtuneConfigVersion.cmake lib/cmake/simtune/simtuneTargets.cmake
          lib/cmake/simtune/SimtunePlugin.cmake share/simtune/models/robots/mir100_ur5_bh282.urdf)
  if(NOT EXISTS ${prefix}/${f})
    expect("the install has ${f}")
  endif()
endforeach()
file(GLOB libsimtune ${prefix}/lib/libsimtune.so*)
if(NOT libsimtune)
  expect("the install has lib/libsimtune.so")
endif()
file(GLOB first_party ${prefix}/lib/simtune/plugins/simtune_*.so)
if(NOT first_party)
  expect("the install has first-party plugins in lib/simtune/plugins")
endif()
# Internals stay private: only the headers of core/include are installed.
file(GLOB installed_headers RELATIVE ${prefix}/include/simtune ${prefix}/include/simtune/*)
file(GLOB public_headers RELATIVE ${SIMTUNE_SOURCE_DIR}/core/include/simtune
     ${SIMTUNE_SOURCE_DIR}/core/include/simtune/*.hpp)
list(SORT installed_headers)
list(SORT public_headers)
if(NOT installed_headers STREQUAL public_headers)
  expect("installed headers (${installed_headers}) are exactly the public ones (${public_headers})")
endif()

# The ABI number, from the installed header (what an author compiles against).
file(STRINGS ${prefix}/include/simtune/version.hpp abi_line REGEX "^#define SIMTUNE_ABI_VERSION ")
string(REGEX REPLACE "^#define SIMTUNE_ABI_VERSION ([0-9]+).*$" "\\1" abi "${abi_line}")
math(EXPR next_abi "${abi} + 1")

# ---------------------------------------------------------------------------------------------
# 2. The template project, built out of tree, and its unit tests.
set(examples_build ${WORK_DIR}/examples)
configure_and_build(docs/examples ${SIMTUNE_SOURCE_DIR}/docs/examples ${examples_build})
run("unit tests of docs/examples" ${CMAKE_CTEST_COMMAND} --test-dir ${examples_build}
    --output-on-failure --no-tests=error)
set(example_plugin ${examples_build}/plugins/simtune_example_plugins.so)
if(NOT EXISTS ${example_plugin})
  expect("simtune_add_plugin() put the plugin at ${example_plugin}")
endif()
# Hidden visibility: the manifest function is the plugin's only own export.
find_program(NM nm)
if(NM)
  run("exported symbols" ${NM} -D -C --defined-only ${example_plugin})
  if(NOT run_output MATCHES "simtune_plugin_manifest")
    expect("the plugin exports simtune_plugin_manifest:\n${run_output}")
  endif()
  if(run_output MATCHES "example::")
    expect("the plugin exports none of its own classes (hidden visibility):\n${run_output}")
  endif()
else()
  message(STATUS "nm not found: the exported-symbol check is skipped")
endif()

# ---------------------------------------------------------------------------------------------
# 3. The installed simtune finds the new plugins through SIMTUNE_PLUGIN_PATH.
set(ENV{SIMTUNE_PLUGIN_PATH} ${examples_build}/plugins)
run("simtune plugins --json" ${simtune} plugins --json)
set(listing "${run_output}")
string(JSON count ERROR_VARIABLE json_error LENGTH "${listing}")
if(json_error)
  expect("`simtune plugins --json` prints JSON (${json_error}):\n${listing}")
endif()
set(found_kinds "")
set(mobile_manipulator_library "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${listing}" ${i} name)
  string(JSON kind GET "${listing}" ${i} kind)
  string(JSON library GET "${listing}" ${i} library)
  if(name STREQUAL "example.gravity_pd" OR name STREQUAL "example.effort_weighted_ise")
    if(NOT library STREQUAL example_plugin)
      expect("${name} comes from ${example_plugin}, not ${library}")
    endif()
    list(APPEND found_kinds "${name}=${kind}")
  endif()
  if(name STREQUAL "simbody.mobile_manipulator")
    set(mobile_manipulator_library ${library})
  endif()
endforeach()
list(SORT found_kinds)
if(NOT found_kinds STREQUAL "example.effort_weighted_ise=objective;example.gravity_pd=controller")
  expect("the example's controller and objective are listed (found: '${found_kinds}'):\n${listing}")
endif()
# First-party plugins come from the install prefix, not from the build tree.
if(NOT mobile_manipulator_library MATCHES "^${prefix}/lib/simtune/plugins/")
  expect("simbody.mobile_manipulator is loaded from ${prefix}/lib/simtune/plugins "
         "(found: '${mobile_manipulator_library}')")
endif()

run("simtune describe example.gravity_pd --json" ${simtune} describe example.gravity_pd --json)
set(schema "${run_output}")
string(JSON n_params LENGTH "${schema}" parameters)
math(EXPR last "${n_params} - 1")
set(checked "")
foreach(i RANGE ${last})
  string(JSON pname GET "${schema}" parameters ${i} name)
  if(pname STREQUAL "gravity.time_constant")
    string(JSON unit GET "${schema}" parameters ${i} unit)
    string(JSON tunable GET "${schema}" parameters ${i} tunable)
    string(JSON scale GET "${schema}" parameters ${i} scale)
    if(NOT unit STREQUAL "s" OR NOT tunable STREQUAL "ON" OR NOT scale STREQUAL "log")
      expect("gravity.time_constant is tunable on a log scale in s (${unit}, ${tunable}, ${scale})")
    endif()
    list(APPEND checked ${pname})
  elseif(pname STREQUAL "kp")
    string(JSON relative_to GET "${schema}" parameters ${i} relative_to)
    if(NOT relative_to STREQUAL "kp")
      expect("kp is relative to the baseline kp (found '${relative_to}')")
    endif()
    list(APPEND checked ${pname})
  endif()
endforeach()
if(NOT checked MATCHES "kp" OR NOT checked MATCHES "gravity.time_constant")
  expect("describe shows kp and gravity.time_constant:\n${schema}")
endif()

# A spec with the first-party plant, the example controller (with and without its gravity
# estimate) and the example objective.
set(spec ${WORK_DIR}/external_plugins.yaml)
set(SIMTUNE_MODELS ${prefix}/share/simtune/models)
set(SCENARIO ${CMAKE_CURRENT_LIST_DIR}/hold_carry_pose.yaml)
configure_file(${CMAKE_CURRENT_LIST_DIR}/external_plugins.yaml.in ${spec} @ONLY)
file(READ ${spec} spec_text)
run("simtune check" ${simtune} check ${spec})
run("simtune run" ${simtune} run ${spec} --out ${WORK_DIR}/run --jobs 2)
file(READ ${WORK_DIR}/run/summary.json summary)
foreach(controller_set pd pd_gravity tuned)
  string(JSON ok ERROR_VARIABLE json_error GET "${summary}" compare ${controller_set} ok)
  if(json_error OR NOT ok STREQUAL "ON")
    string(JSON message ERROR_VARIABLE ignored GET "${summary}" compare ${controller_set} message)
    expect("the ${controller_set} episode succeeds (${json_error}${message})")
  endif()
  string(JSON cost_${controller_set} GET "${summary}" compare ${controller_set} cost)
  # The cost is the example objective's: its metrics are in the result.
  string(JSON ise_${controller_set} ERROR_VARIABLE json_error GET "${summary}" compare ${controller_set} metrics
         ise.shoulder_lift)
  if(json_error)
    expect("the ${controller_set} result carries the example objective's metric ise.shoulder_lift")
  endif()
endforeach()
message(STATUS "cost without the gravity estimate ${cost_pd}, with it ${cost_pd_gravity}; "
               "ISE of shoulder_lift ${ise_pd} and ${ise_pd_gravity}")
# The estimate removes the standing error that gravity leaves under a plain PD, so the costs
# differ and the one with the estimate is lower (exact numbers depend on the model).
if(NOT cost_pd_gravity LESS cost_pd)
  expect("the gravity estimate lowers the cost (${cost_pd_gravity} vs ${cost_pd})")
endif()
if(NOT ise_pd_gravity LESS ise_pd)
  expect("the gravity estimate lowers the shoulder_lift ISE (${ise_pd_gravity} vs ${ise_pd})")
endif()
# The tune stage seeded the candidate from the baseline's linear gains on shoulder_lift (a plain
# PD: kp = 400, ki = 0, kd = 40) and ran its trials.
string(JSON tune_stage GET "${summary}" stages 0)
string(JSON seeded_kp GET "${tune_stage}" joints 0 seeded_from kp)
string(JSON seeded_kd GET "${tune_stage}" joints 0 seeded_from kd)
string(JSON tune_failures GET "${tune_stage}" joints 0 failures)
if(NOT seeded_kp EQUAL 400 OR NOT seeded_kd EQUAL 40 OR NOT tune_failures EQUAL 0)
  expect("the candidate is seeded with kp 400, kd 40 and its trials succeed "
         "(kp ${seeded_kp}, kd ${seeded_kd}, failures ${tune_failures})")
endif()
# Only shoulder_lift gains the estimate, so the tuned set lies between the two others.
if(NOT cost_tuned LESS cost_pd OR NOT ise_tuned LESS ise_pd)
  expect("the tuned shoulder_lift lowers the cost and its ISE (${cost_tuned} vs ${cost_pd}, "
         "${ise_tuned} vs ${ise_pd})")
endif()
# The controller's telemetry reaches the trace.
file(STRINGS ${WORK_DIR}/run/traces/compare_pd_gravity.csv header LIMIT_COUNT 1)
if(NOT header MATCHES "shoulder_lift\\.gravity_estimate")
  expect("the trace has the telemetry column shoulder_lift.gravity_estimate: ${header}")
endif()

# ---------------------------------------------------------------------------------------------
# 4. Every refusal of the loader, each with the message that docs/plugin-guide.md shows. The
#    guide's messages are compared with paths, quoted names and numbers blanked out (they differ
#    per machine, per plugin and per ABI); the wrong-ABI message is also checked with its numbers.
file(READ ${SIMTUNE_SOURCE_DIR}/docs/plugin-guide.md guide)
function(normalised out text)
  string(REGEX REPLACE "/[^ :'\n]+" "PATH" text "${text}")
  string(REGEX REPLACE "'[A-Za-z0-9_.]+'" "'NAME'" text "${text}")
  string(REGEX REPLACE "[0-9]+" "N" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
normalised(guide_normalised "${guide}")
# expect_refusal(<listing> <library file> <keyword>): `simtune plugins` names the file with a
# reason that contains <keyword> and that the guide shows.
function(expect_refusal listing file keyword)
  string(FIND "${listing}" "  ${file}: " at)
  if(at EQUAL -1)
    expect("`simtune plugins` reports ${file} as refused:\n${listing}")
  endif()
  string(LENGTH "  ${file}: " skip)
  math(EXPR at "${at} + ${skip}")
  string(SUBSTRING "${listing}" ${at} -1 reason)
  string(FIND "${reason}" "\n" eol)
  string(SUBSTRING "${reason}" 0 ${eol} reason)
  if(NOT reason MATCHES "${keyword}")
    expect("the refusal of ${file} is about '${keyword}': ${reason}")
  endif()
  normalised(reason_normalised "${reason}")
  string(FIND "${guide_normalised}" "${reason_normalised}" in_guide)
  if(in_guide EQUAL -1)
    expect("docs/plugin-guide.md shows the message\n  ${reason}\n(compared as: ${reason_normalised})")
  endif()
  message(STATUS "refused as the guide says: ${reason}")
  set(refusal_reason "${reason}" PARENT_SCOPE)
endfunction()

set(broken_build ${WORK_DIR}/broken_plugins)
configure_and_build(broken_plugins ${CMAKE_CURRENT_LIST_DIR}/broken_plugins ${broken_build})
set(broken ${broken_build}/plugins)
run("simtune plugins with the broken plugins" ${simtune} --plugin-path ${broken} plugins)
set(listing "${run_output}")
expect_refusal("${listing}" ${broken}/simtune_broken_future_abi.so "ABI")
if(NOT refusal_reason STREQUAL
   "built against simtune ABI ${next_abi}, this is ABI ${abi}: rebuild the plugin against this simtune")
  expect("the next-ABI plugin is refused naming ABI ${next_abi} and ${abi}: ${refusal_reason}")
endif()
expect_refusal("${listing}" ${broken}/simtune_broken_layout_mismatch.so "layout mismatch")
expect_refusal("${listing}" ${broken}/simtune_broken_null_manifest.so "returned null")
expect_refusal("${listing}" ${broken}/simtune_broken_missing_table.so "no table")
expect_refusal("${listing}" ${broken}/simtune_broken_incomplete_entry.so "incomplete")
expect_refusal("${listing}" ${broken}/simtune_broken_throwing_schema.so "threw: duplicate parameter .kp.")
expect_refusal("${listing}" ${broken}/simtune_broken_undefined_symbol.so "undefined symbol")
expect_refusal("${listing}" ${broken}/simtune_broken_no_manifest.so "not a simtune plugin")
string(FIND "${listing}" "could not be loaded" problems_at)
string(SUBSTRING "${listing}" 0 ${problems_at} loaded_table)
if(loaded_table MATCHES "broken\\.")
  expect("nothing of a refused library is registered:\n${listing}")
endif()
if(NOT listing MATCHES "example\\.gravity_pd")
  expect("a refused library does not stop the others from loading:\n${listing}")
endif()

# Unsafe files: world-writable, and (when this runs as root) owned by another user.
unset(ENV{SIMTUNE_PLUGIN_PATH})
set(unsafe ${WORK_DIR}/unsafe)
file(MAKE_DIRECTORY ${unsafe})
file(COPY_FILE ${example_plugin} ${unsafe}/simtune_example_copy.so)
file(CHMOD ${unsafe}/simtune_example_copy.so PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ
     WORLD_READ WORLD_WRITE)
run("simtune plugins with a world-writable plugin" ${simtune} --plugin-path ${unsafe} plugins)
expect_refusal("${run_output}" ${unsafe}/simtune_example_copy.so "world-writable")
run("simtune plugins --allow-unsafe-plugins" ${simtune} --plugin-path ${unsafe}
    --allow-unsafe-plugins plugins)
if(NOT run_output MATCHES "example\\.gravity_pd")
  expect("--allow-unsafe-plugins loads the world-writable copy:\n${run_output}")
endif()
file(CHMOD ${unsafe}/simtune_example_copy.so PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ
     WORLD_READ)
execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(uid STREQUAL "0")
  execute_process(COMMAND chown 65534 ${unsafe}/simtune_example_copy.so RESULT_VARIABLE chown_rc)
  if(chown_rc EQUAL 0)
    run("simtune plugins with a foreign-owned plugin" ${simtune} --plugin-path ${unsafe} plugins)
    expect_refusal("${run_output}" ${unsafe}/simtune_example_copy.so "owned by user id")
    execute_process(COMMAND chown 0 ${unsafe}/simtune_example_copy.so)
  endif()
else()
  message(STATUS "not root: the foreign-owner refusal is not checked")
endif()

# Two libraries registering one name: an input error naming both files (exit 2).
set(ENV{SIMTUNE_PLUGIN_PATH} ${examples_build}/plugins)
execute_process(COMMAND ${simtune} --plugin-path ${unsafe} plugins RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  expect("a duplicate plugin name stops `simtune plugins` with exit 2 (got ${rc}):\n${out}${err}")
endif()
string(REGEX MATCH "error: (duplicate [^\n]*)" duplicate_line "${err}")
set(duplicate_reason "${CMAKE_MATCH_1}")
if(NOT duplicate_reason MATCHES "example\\.gravity_pd'.*simtune_example_copy\\.so"
   OR NOT duplicate_reason MATCHES "simtune_example_plugins\\.so")
  expect("the duplicate error names the plugin and both files: ${err}")
endif()
normalised(duplicate_normalised "${duplicate_reason}")
string(FIND "${guide_normalised}" "${duplicate_normalised}" in_guide)
if(in_guide EQUAL -1)
  expect("docs/plugin-guide.md shows the message\n  ${duplicate_reason}")
endif()

# A spec naming a plugin that is not there: a located error listing what exists (exit 2).
string(REPLACE "example.gravity_pd" "example.gravity_pdd" misspelt "${spec_text}")
file(WRITE ${WORK_DIR}/misspelt.yaml "${misspelt}")
execute_process(COMMAND ${simtune} check ${WORK_DIR}/misspelt.yaml RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES
   "misspelt\\.yaml:[0-9]+:[0-9]+: [^\n]*unknown controller plugin 'example\\.gravity_pdd'; available: [^\n]*example\\.gravity_pd")
  expect("a misspelt plugin name is a located error listing the available ones (exit ${rc}):\n${err}")
endif()
if(NOT guide MATCHES "unknown controller plugin '")
  expect("docs/plugin-guide.md shows the unknown-plugin message")
endif()

# ---------------------------------------------------------------------------------------------
# 5. The guide's walk-through, literally: every block marked <!-- file: PATH --> is written to
#    PATH in an empty folder, then built as the guide says.
set(walkthrough ${WORK_DIR}/walkthrough)
file(MAKE_DIRECTORY ${walkthrough})
set(rest "${guide}")
set(written "")
while(TRUE)
  string(REGEX MATCH "<!-- file: ([^ ]+) -->" marker "${rest}")
  if(NOT marker)
    break()
  endif()
  set(path ${CMAKE_MATCH_1})
  string(FIND "${rest}" "${marker}" at)
  string(LENGTH "${marker}" marker_length)
  math(EXPR after "${at} + ${marker_length}")
  string(SUBSTRING "${rest}" ${after} -1 rest)
  # The fenced block right after the marker: skip the opening fence line, stop at the closing one.
  string(FIND "${rest}" "```" open)
  string(SUBSTRING "${rest}" ${open} -1 rest)
  string(FIND "${rest}" "\n" eol)
  math(EXPR body_start "${eol} + 1")
  string(SUBSTRING "${rest}" ${body_start} -1 rest)
  string(FIND "${rest}" "\n```" close)
  if(close EQUAL -1)
    expect("the guide's block for ${path} is closed")
  endif()
  math(EXPR body_length "${close} + 1")
  string(SUBSTRING "${rest}" 0 ${body_length} body)
  string(SUBSTRING "${rest}" ${body_length} -1 rest)
  # The guide installs simtune into /opt/simtune; here it is the temporary prefix.
  string(REPLACE "/opt/simtune" "${prefix}" body "${body}")
  file(WRITE ${walkthrough}/${path} "${body}")
  list(APPEND written ${path})
endwhile()
if(NOT written MATCHES "CMakeLists.txt")
  expect("the guide's walk-through has a CMakeLists.txt block (found: ${written})")
endif()
message(STATUS "walk-through files: ${written}")
configure_and_build(walkthrough ${walkthrough} ${walkthrough}/build)
set(ENV{SIMTUNE_PLUGIN_PATH} ${walkthrough}/build/plugins)
run("simtune plugins (walk-through)" ${simtune} plugins --json)
set(listing "${run_output}")
string(JSON count LENGTH "${listing}")
math(EXPR last "${count} - 1")
set(walkthrough_plugins "")
foreach(i RANGE ${last})
  string(JSON library GET "${listing}" ${i} library)
  if(library MATCHES "^${walkthrough}/build/plugins/")
    string(JSON name GET "${listing}" ${i} name)
    list(APPEND walkthrough_plugins ${name})
  endif()
endforeach()
# The guide names the plugin its walk-through builds; `simtune plugins` must list it.
string(REGEX MATCH "SIMTUNE_REGISTER_CONTROLLER\\([A-Za-z_:]+, \"([^\"]+)\"" registration "${guide}")
if(NOT registration OR NOT CMAKE_MATCH_1 IN_LIST walkthrough_plugins)
  expect("the walk-through's plugin '${CMAKE_MATCH_1}' is listed (found: '${walkthrough_plugins}')")
endif()
run("simtune -v plugins (walk-through)" ${simtune} -v plugins)
if(run_output MATCHES "could not be loaded")
  expect("no load problems in the walk-through:\n${run_output}")
endif()

# The guide's spec runs with the walk-through's controller.
file(GLOB walkthrough_specs ${walkthrough}/*.yaml)
if(NOT walkthrough_specs)
  expect("the guide's walk-through has a spec block")
endif()
foreach(walkthrough_spec ${walkthrough_specs})
  run("simtune check (walk-through)" ${simtune} check ${walkthrough_spec})
  get_filename_component(spec_name ${walkthrough_spec} NAME_WE)
  run("simtune run (walk-through)" ${simtune} run ${walkthrough_spec} --out
      ${walkthrough}/out/${spec_name} --jobs 2 --no-traces)
  file(READ ${walkthrough}/out/${spec_name}/summary.json walkthrough_summary)
  string(JSON failed GET "${walkthrough_summary}" failed)
  if(NOT failed STREQUAL "OFF")
    expect("the guide's spec ${walkthrough_spec} runs without failed trials:\n${walkthrough_summary}")
  endif()
endforeach()

# ---------------------------------------------------------------------------------------------
# 6. A third-party Problem plugin (tests/external/problem_plugin): the installed `simtune
#    describe` shows its dimensions, bounds and known minimum, and the installed
#    `bench_optimizers` benchmarks it next to a built-in synthetic function, found through
#    --plugin-path and through SIMTUNE_PLUGIN_PATH.
unset(ENV{SIMTUNE_PLUGIN_PATH})
set(problem_build ${WORK_DIR}/problem_plugin_build)
configure_and_build(problem_plugin ${CMAKE_CURRENT_LIST_DIR}/problem_plugin ${problem_build})
set(problem_plugins ${problem_build}/plugins)
set(bench_optimizers ${prefix}/bin/bench_optimizers)
if(NOT EXISTS ${bench_optimizers})
  expect("the install has bin/bench_optimizers")
endif()
run("simtune describe a third-party problem" ${simtune} --plugin-path ${problem_plugins}
    describe pi_gain_bowl:kp_opt=5)
foreach(needle "Problem pi_gain_bowl:kp_opt=5: 2 dimensions" "kp" "ki" "0.01" "1000" "log"
               "known minimum: 1")
  string(FIND "${run_output}" "${needle}" at)
  if(at EQUAL -1)
    expect("simtune describe shows '${needle}':\n${run_output}")
  endif()
endforeach()
run("simtune describe a third-party problem --json" ${simtune} --plugin-path ${problem_plugins}
    describe pi_gain_bowl:kp_opt=5 --json)
string(JSON upper GET "${run_output}" problem dimensions 0 upper)
string(JSON known GET "${run_output}" problem known_minimum)
if(NOT upper EQUAL 1000 OR NOT known EQUAL 1)
  expect("describe --json gives kp's upper bound 1000 and known minimum 1:\n${run_output}")
endif()

# Its own data file, read with the SDK's diagnosing reader (simtune/input_reader.hpp): a good
# file is used; every mistake of a bad one is reported at its line with its key, exit 2.
file(WRITE ${WORK_DIR}/optimum_good.yaml "kp: 5\nki: 0.25\n")
run("simtune describe a problem with its own good data file" ${simtune} --plugin-path
    ${problem_plugins} describe pi_gain_bowl:optimum_file=${WORK_DIR}/optimum_good.yaml)
file(WRITE ${WORK_DIR}/optimum_bad.yaml "kp: 5\nki: -1\nkd: 3\n")
execute_process(COMMAND ${simtune} --plugin-path ${problem_plugins} describe
                        pi_gain_bowl:optimum_file=${WORK_DIR}/optimum_bad.yaml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2
   OR NOT err MATCHES "optimum_bad\\.yaml:2:5: ki: value -1 is out of range; allowed: \\[0\\.001, 1000\\]"
   OR NOT err MATCHES "optimum_bad\\.yaml:3:1: kd: unknown key 'kd'; allowed: kp, ki")
  expect("a bad data file of a third-party plugin gives exit 2 and both problems at their "
         "lines (exit ${rc}):\n${err}")
endif()

set(bench_args --problem pi_gain_bowl:kp_opt=5 --problems branin --seeds 3 --evaluations 15
    --optimizers gp_hybrid,nlopt_bobyqa,random_search --json)
run("bench_optimizers --plugin-path" ${bench_optimizers} --plugin-path ${problem_plugins}
    ${bench_args})
set(by_flag "${run_output}")
string(JSON rows LENGTH "${by_flag}")
if(NOT rows EQUAL 6)
  expect("bench_optimizers reports 3 optimizers x 2 problems:\n${by_flag}")
endif()
set(third_party_rows 0)
math(EXPR last "${rows} - 1")
foreach(i RANGE ${last})
  string(JSON problem GET "${by_flag}" ${i} problem)
  string(JSON optimizer GET "${by_flag}" ${i} optimizer)
  string(JSON regret GET "${by_flag}" ${i} regret_median_15)
  if(problem STREQUAL "pi_gain_bowl:kp_opt=5")
    math(EXPR third_party_rows "${third_party_rows} + 1")
    string(JSON known GET "${by_flag}" ${i} known_minimum)
    if(NOT known EQUAL 1 OR regret LESS 0)
      expect("${optimizer} on the third-party problem: known minimum 1, regret >= 0 (${regret})")
    endif()
    # The bowl is smooth in log gains: the model-based optimisers get close in 15 evaluations.
    if(NOT optimizer STREQUAL "random_search" AND NOT regret LESS 0.05)
      expect("${optimizer} reaches regret < 0.05 on the log-gain bowl (got ${regret})")
    endif()
  endif()
endforeach()
if(NOT third_party_rows EQUAL 3)
  expect("three rows for the third-party problem:\n${by_flag}")
endif()
set(ENV{SIMTUNE_PLUGIN_PATH} ${problem_plugins})
run("bench_optimizers with SIMTUNE_PLUGIN_PATH" ${bench_optimizers} ${bench_args})
unset(ENV{SIMTUNE_PLUGIN_PATH})
# The same numbers, timings aside.
string(REGEX REPLACE "\"(last_)?overhead_ms\": [^,\n]*" "" by_env "${run_output}")
string(REGEX REPLACE "\"(last_)?overhead_ms\": [^,\n]*" "" by_flag "${by_flag}")
if(NOT by_env STREQUAL by_flag)
  expect("SIMTUNE_PLUGIN_PATH gives the same benchmark as --plugin-path")
endif()
execute_process(COMMAND ${bench_optimizers} ${bench_args} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "pi_gain_bowl")
  expect("without the plugin path bench_optimizers exits 2 naming the missing problem "
         "(exit ${rc}):\n${err}")
endif()

message(STATUS "external plugin SDK: all checks passed")
