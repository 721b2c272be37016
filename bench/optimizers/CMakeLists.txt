# bench_optimizers: every optimizer on every synthetic problem, seeds x evaluations, simple regret
# and optimiser overhead. Links the plugins' static libraries directly.
add_executable(bench_optimizers bench_optimizers.cpp)
target_link_libraries(bench_optimizers PRIVATE simtune_gp_ei_impl simtune_baseline_optimizers_impl
                      simtune_problems_synthetic_impl nlohmann_json::nlohmann_json
                      simtune::build_options)
set_target_properties(bench_optimizers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${SIMTUNE_BIN_DIR})
