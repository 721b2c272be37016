#pragma once
// The loaders under test, each driven from raw bytes. The same functions run under libFuzzer
// (fuzz_*.cpp) and in the normal build's regression test (regression_test.cpp), so an input that
// once crashed a fuzz target is replayed through exactly the same path.
//
// The contract checked: a loader either accepts the input or throws one of simtune's documented
// input errors (InputError, ParameterError, RuntimeFailure). These are caught here. Anything else
// — another exception type, a crash, a sanitizer report, a hang — escapes and is a finding.
// Each returns true when the input was accepted, false when it was rejected cleanly.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace simtune::fuzz {

// Where the harness writes each input (the loaders read files). One file per process and loader.
std::filesystem::path scratch_file(const std::string& name);

// load_spec + validate_spec against a registry of the test plugins (tests/plugins).
bool check_spec(const std::uint8_t* data, std::size_t size);
// load_suite against the same registry.
bool check_suite(const std::uint8_t* data, std::size_t size);
// The mobile manipulator's scenario loader, for the channels of the shipped UR5 model.
bool check_scenario(const std::uint8_t* data, std::size_t size);
// URDF -> RobotDescription -> Simbody system (topology, default state realised to
// Acceleration, one integrator step) and the FCL clearance monitor, as the plant builds them.
bool check_urdf(const std::uint8_t* data, std::size_t size);

}  // namespace simtune::fuzz
