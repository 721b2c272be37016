# The Python module `simtune` (docs/python.md): the compiled part `simtune._simtune` (pybind11,
# src/module.cpp, on the study API) and the pure-Python package around it (simtune/*.py, with
# type stubs). Built for Debian's Python 3 with its numpy, pandas and scipy: the interpreter is
# named (SIMTUNE_PYTHON, default /usr/bin/python3), never taken from PATH, where another python3
# may come first. In the build tree the package is build/<preset>/python/simtune, importable with
# PYTHONPATH=build/<preset>/python; installed, it goes to <prefix>/lib/python3/dist-packages.
set(SIMTUNE_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "The Python interpreter the module is built for and its tests run with")
option(SIMTUNE_BUILD_PYTHON "Build the Python module when pybind11 and Python 3 are found" ON)
if(NOT SIMTUNE_BUILD_PYTHON)
  return()
endif()
if(SIMTUNE_SANITIZE)
  # An extension module built with the sanitizers needs their runtimes preloaded into python3.
  message(STATUS "simtune: Python module skipped in a sanitizer build")
  return()
endif()
set(Python3_EXECUTABLE ${SIMTUNE_PYTHON})
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "simtune: Python module skipped (no Python 3 development files for "
                 "${SIMTUNE_PYTHON}; install python3-dev)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "simtune: Python module skipped (pybind11 not found; install pybind11-dev)")
  return()
endif()
message(STATUS "simtune: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION})")

set(SIMTUNE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(SIMTUNE_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH
    "Where the simtune package is installed, relative to the prefix")

# NO_EXTRAS: no link-time optimisation (its serial-LTRANS note is the build's only warning).
pybind11_add_module(simtune_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(simtune_python PROPERTIES
  OUTPUT_NAME _simtune
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${SIMTUNE_PYTHON_DIR}/simtune
  # <prefix>/lib/python3/dist-packages/simtune/ -> <prefix>/lib (libsimtune.so)
  INSTALL_RPATH "$ORIGIN/../../..")
target_link_libraries(simtune_python PRIVATE simtune::core simtune::build_options)

# The pure-Python part, copied next to the compiled module (configure_file re-copies on change).
file(GLOB SIMTUNE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/simtune/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/simtune/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/simtune/py.typed)
foreach(f ${SIMTUNE_PYTHON_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SIMTUNE_PYTHON_DIR}/simtune/${name} COPYONLY)
endforeach()

install(TARGETS simtune_python LIBRARY DESTINATION ${SIMTUNE_PYTHON_INSTALL_DIR}/simtune)
install(FILES ${SIMTUNE_PYTHON_SOURCES} DESTINATION ${SIMTUNE_PYTHON_INSTALL_DIR}/simtune)

if(SIMTUNE_BUILD_TESTS)
  # One CTest test per pytest file, so that ctest -j runs them side by side. Every test names
  # the interpreter, the package folder, the CLI (for the identity tests) and the plugins.
  set(python_test_env
      "PYTHONPATH=${SIMTUNE_PYTHON_DIR}"
      "SIMTUNE_CLI=$<TARGET_FILE:simtune>"
      "SIMTUNE_PLUGIN_PATH=${SIMTUNE_PLUGIN_DIR}"
      "SIMTUNE_SOURCE_ROOT=${PROJECT_SOURCE_DIR}"
      "PYTHONDONTWRITEBYTECODE=1")
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS "python" ENVIRONMENT
                         "${python_test_env}")
  endforeach()
  # The module from an install prefix, on its own.
  add_test(NAME python.installed
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/python_installed
                   -DPYTHON=${Python3_EXECUTABLE}
                   -DPYTHON_INSTALL_DIR=${SIMTUNE_PYTHON_INSTALL_DIR}
                   -DCHECK_SCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/tests/installed_check.py
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_installed_test.cmake)
  set_tests_properties(python.installed PROPERTIES LABELS "python")
  # The example runs as a user runs it, into a fresh folder.
  set(example_out ${CMAKE_CURRENT_BINARY_DIR}/example_tune_joint_scipy)
  add_test(NAME python.example_tune_joint_scipy.clean
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${example_out})
  set_tests_properties(python.example_tune_joint_scipy.clean PROPERTIES LABELS "python"
                       FIXTURES_SETUP example_tune_joint_scipy)
  add_test(NAME python.example_tune_joint_scipy
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/tune_joint_scipy.py
                   --out ${example_out} --jobs 2
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.example_tune_joint_scipy PROPERTIES LABELS "python" ENVIRONMENT
                       "${python_test_env}" FIXTURES_REQUIRED example_tune_joint_scipy)
endif()
