# The `simtune` command-line program.
add_executable(simtune main.cpp commands.cpp bench_traces.cpp)
set_target_properties(simtune PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR}
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(simtune PRIVATE simtune::core simtune::build_options CLI11::CLI11
  yaml-cpp Boost::filesystem)
target_include_directories(simtune PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_compile_definitions(simtune PRIVATE
  SIMTUNE_REPORT_SCRIPT_BUILD="${PROJECT_SOURCE_DIR}/core/report/simtune_report.py"
  SIMTUNE_REPORT_SCRIPT_INSTALL_SUBDIR="${CMAKE_INSTALL_DATADIR}/simtune/simtune_report.py")
install(TARGETS simtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
