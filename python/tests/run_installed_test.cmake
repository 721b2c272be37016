# python.installed: `import simtune` from an install prefix, as docs/python.md says. Installs the
# build into WORK_DIR/prefix, then runs installed_check.py with only the prefix's package on
# PYTHONPATH and no SIMTUNE_PLUGIN_PATH, so the module must find libsimtune and the plugins of
# the prefix by itself.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} failed (${rc})")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=SIMTUNE_PLUGIN_PATH
          PYTHONPATH=${WORK_DIR}/prefix/${PYTHON_INSTALL_DIR} PYTHONDONTWRITEBYTECODE=1
          ${PYTHON} ${CHECK_SCRIPT} ${WORK_DIR}/prefix
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module failed its check (${rc})")
endif()
