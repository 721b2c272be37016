# lti.process: linear processes on SUNDIALS CVODE. SUNDIALS is linked statically and its symbols
# are kept out of the plugin's dynamic symbol table (--exclude-libs,ALL): libSimTKmath exports an
# old copy of the N_Vector API, and a dynamic SUNDIALS in the same process as the Simbody plugin
# would bind to the wrong functions (docs/architecture.md). tests/ checks both plugins side by side.
set(simtune_sundials_static "")
foreach(component cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint
                  sunnonlinsolnewton generic)
  find_library(SIMTUNE_SUNDIALS_${component} NAMES libsundials_${component}.a)
  if(NOT SIMTUNE_SUNDIALS_${component})
    message(FATAL_ERROR "lti_process needs the static SUNDIALS library libsundials_${component}.a: "
                        "install the Debian package 'libsundials-dev'")
  endif()
  list(APPEND simtune_sundials_static ${SIMTUNE_SUNDIALS_${component}})
endforeach()

add_library(simtune_lti_process_impl STATIC
  src/cvode_stepper.cpp
  src/exact_zoh_stepper.cpp
  src/lti_process.cpp
  src/presets.cpp
  src/state_space.cpp)
set_target_properties(simtune_lti_process_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_lti_process_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_lti_process_impl
  PUBLIC simtune::core Eigen3::Eigen
  PRIVATE simtune::build_options ${simtune_sundials_static})

simtune_add_plugin(NAME lti_process SOURCES src/plugin.cpp LIBRARIES simtune_lti_process_impl)
target_link_options(simtune_plugin_lti_process PRIVATE -Wl,--exclude-libs,ALL)
