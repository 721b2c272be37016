# `simtune report DIR` runs simtune_report.py with Debian's interpreter, which has
# python3-matplotlib (a pyenv `python3` earlier on PATH may not).
set(SIMTUNE_REPORT_PYTHON /usr/bin/python3)
install(PROGRAMS simtune_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/simtune)

if(SIMTUNE_BUILD_TESTS)
  if(EXISTS ${SIMTUNE_REPORT_PYTHON})
    # Generates run and bench directories in a temporary folder, runs the script on them and
    # checks the figures (PNG magic, SVG), report.md and the exit codes 2 and 3.
    add_test(NAME report.figures
             COMMAND ${SIMTUNE_REPORT_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_simtune_report.py)
    set_tests_properties(report.figures PROPERTIES LABELS integration TIMEOUT 300
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  else()
    message(WARNING "${SIMTUNE_REPORT_PYTHON} not found: the report test is not registered "
                    "(scripts/setup.sh installs python3-matplotlib)")
  endif()
endif()
