# libsimtune: interfaces, parameters, plugin ABI and registry, spec, episode loop, studies,
# journal. Never includes Simbody or SUNDIALS (plugins do).
file(GLOB_RECURSE SIMTUNE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(simtune_core SHARED ${SIMTUNE_CORE_SOURCES})
add_library(simtune::core ALIAS simtune_core)
set_target_properties(simtune_core PROPERTIES
  OUTPUT_NAME simtune
  LIBRARY_OUTPUT_DIRECTORY ${SIMTUNE_LIB_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN OFF
  VERSION ${PROJECT_VERSION}
  SOVERSION 0)
target_include_directories(simtune_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_core
  PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE simtune::build_options yaml-cpp Boost::filesystem SQLite::SQLite3 Threads::Threads
          ${CMAKE_DL_LIBS})
target_compile_definitions(simtune_core PRIVATE
  SIMTUNE_BUILD_PLUGIN_DIR="${SIMTUNE_PLUGIN_DIR}"
  SIMTUNE_INSTALL_PLUGIN_SUBDIR="${CMAKE_INSTALL_LIBDIR}/simtune/plugins")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
include(SimtuneMpi OPTIONAL)
