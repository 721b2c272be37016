# A third-party Problem plugin, built out of tree against the installed SDK: run_external_test.cmake
# describes it with the installed `simtune describe` and benchmarks it with the installed
# `bench_optimizers --plugin-path`, exactly like the built-in synthetic functions.
cmake_minimum_required(VERSION 3.25)
project(simtune_problem_plugin LANGUAGES CXX)

find_package(simtune REQUIRED)

simtune_add_plugin(NAME thirdparty_problems SOURCES pi_gain_bowl.cpp NO_INSTALL)
target_compile_options(simtune_plugin_thirdparty_problems PRIVATE -Wall -Wextra -Wpedantic)
