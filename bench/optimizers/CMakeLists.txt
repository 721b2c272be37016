# bench_optimizers: optimiser plugins on Problem plugins (built-in or third-party), seeds x
# evaluations, simple regret or best cost, and optimiser overhead. Loads everything through the
# plugin registry, as `simtune` does, and is installed with the SDK.
add_executable(bench_optimizers bench_optimizers.cpp)
target_link_libraries(bench_optimizers PRIVATE simtune::core nlohmann_json::nlohmann_json
                      simtune::build_options)
target_include_directories(bench_optimizers PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
set_target_properties(bench_optimizers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR}
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The plugins are runtime dependencies: build them with the program.
foreach(plugin gp_ei baseline_optimizers problems_synthetic)
  if(TARGET simtune_plugin_${plugin})  # SIMTUNE_ONLY_PLUGINS may leave some out
    add_dependencies(bench_optimizers simtune_plugin_${plugin})
  endif()
endforeach()
install(TARGETS bench_optimizers RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
