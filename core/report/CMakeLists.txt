# `simtune report DIR` runs simtune_report.py with Debian's interpreter, which has
# python3-matplotlib (a pyenv `python3` earlier on PATH may not).
set(SIMTUNE_REPORT_PYTHON /usr/bin/python3)
install(PROGRAMS simtune_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/simtune)
# The summary.json schemas the script validates against (docs/schemas in the source tree).
install(FILES ${PROJECT_SOURCE_DIR}/docs/schemas/run_summary.schema.json
              ${PROJECT_SOURCE_DIR}/docs/schemas/bench_summary.schema.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/simtune/schemas)
# report.html: its Python module, the replay script and the page template, next to the script.
install(FILES html_report.py replay.js report_template.html
        DESTINATION ${CMAKE_INSTALL_DATADIR}/simtune)

if(SIMTUNE_BUILD_TESTS)
  if(EXISTS ${SIMTUNE_REPORT_PYTHON})
    # Generates run and bench directories in a temporary folder, runs the script on them and
    # checks the figures (PNG magic, SVG), report.md and the exit codes 2 and 3.
    add_test(NAME report.figures
             COMMAND ${SIMTUNE_REPORT_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_simtune_report.py)
    set_tests_properties(report.figures PROPERTIES LABELS integration TIMEOUT 300
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    # The report of a real `simtune run` and `simtune bench` (a small lti.process study), their
    # summaries validated against docs/schemas (python3-jsonschema).
    add_test(NAME report.real_run
             COMMAND ${SIMTUNE_REPORT_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_real_run.py
                     $<TARGET_FILE:simtune> ${PROJECT_SOURCE_DIR})
    set_tests_properties(report.real_run PROPERTIES LABELS integration TIMEOUT 300
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    # report.html without a browser: the URDF reader, the resampling, the inlined page.
    add_test(NAME report.html
             COMMAND ${SIMTUNE_REPORT_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_html_report.py)
    set_tests_properties(report.html PROPERTIES LABELS unit TIMEOUT 300
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    # report.html in headless Chromium (software WebGL), opened from file:// with the network
    # off, on a short study and a two-case bench run here with the real plant.
    find_program(SIMTUNE_CHROMIUM NAMES chromium chromium-browser)
    execute_process(COMMAND ${SIMTUNE_REPORT_PYTHON} -c "import websocket, numpy, PIL"
                    RESULT_VARIABLE simtune_browser_test_modules OUTPUT_QUIET ERROR_QUIET)
    if(SIMTUNE_CHROMIUM AND EXISTS /usr/share/javascript/three/build/three.min.js
       AND simtune_browser_test_modules EQUAL 0)
      add_test(NAME report.html_browser
               COMMAND ${SIMTUNE_REPORT_PYTHON}
                       ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_html_browser.py
                       $<TARGET_FILE:simtune> ${PROJECT_SOURCE_DIR})
      set_tests_properties(report.html_browser PROPERTIES LABELS integration TIMEOUT 900
                           ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;SIMTUNE_CHROMIUM=${SIMTUNE_CHROMIUM}")
    else()
      message(WARNING "chromium, libjs-three or python3-websocket not found: the report.html "
                      "browser test is not registered (scripts/setup.sh installs chromium, "
                      "libjs-three and python3-websocket)")
    endif()
  else()
    message(WARNING "${SIMTUNE_REPORT_PYTHON} not found: the report tests are not registered "
                    "(scripts/setup.sh installs python3-matplotlib)")
  endif()
endif()
