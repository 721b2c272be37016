include(GoogleTest)
add_executable(test_gp_ei test_log_ei.cpp test_gaussian_process.cpp)
target_link_libraries(test_gp_ei PRIVATE simtune_gp_ei_impl simtune::build_options
                      GTest::gtest_main)
gtest_discover_tests(test_gp_ei PROPERTIES LABELS "unit")

# The optimiser on the benchmark functions, against random search: built only when those two
# plugins are part of the build (SIMTUNE_ONLY_PLUGINS may leave them out).
if(TARGET simtune_problems_synthetic_impl AND TARGET simtune_baseline_optimizers_impl)
  add_executable(test_gp_ei_on_benchmarks test_gp_ei_optimizer.cpp test_gp_hybrid.cpp)
  target_link_libraries(test_gp_ei_on_benchmarks PRIVATE simtune_gp_ei_impl
    simtune_baseline_optimizers_impl simtune_problems_synthetic_impl simtune::build_options
    GTest::gtest_main)
  gtest_discover_tests(test_gp_ei_on_benchmarks PROPERTIES LABELS "unit")
endif()
