#pragma once
// Reading input files the same way everywhere: specs, suites, scenarios, robot models, and a
// plugin's own data files. A plant that reads a data file of its own calls read_input_file() and
// check_yaml_text() and gets the diagnostics simtune gives for its own files.
#include <cstdint>
#include <string>
#include <vector>

#include "simtune/error.hpp"
#include "simtune/export.hpp"

namespace simtune {

// The largest input file simtune reads, in bytes: the environment variable
// SIMTUNE_MAX_INPUT_BYTES when set (a positive integer, optionally followed by K, M or G for
// KiB, MiB, GiB), else 16 MiB. A malformed value is an InputError naming the variable.
SIMTUNE_API std::uint64_t max_input_bytes();

// Reads a whole input file, once. It must be a regular file (a FIFO, a device such as /dev/zero
// or a folder is refused without reading from it) of at most max_input_bytes(); otherwise, or
// when it cannot be opened, throws InputError naming the file. `what` names the kind of file in
// messages ("spec", "scenario", "robot model", ...).
SIMTUNE_API std::string read_input_file(const std::string& path, const std::string& what);

// The deepest nesting of maps and lists that a YAML input may have.
inline constexpr int kMaxYamlNesting = 64;

// Checks a YAML text for what yaml-cpp accepts silently or reports vaguely: a syntax error (its
// line and column), a key given twice in one map (both lines), nesting deeper than
// kMaxYamlNesting. Aliases are not expanded, so the check is linear in the text. Returns every
// problem found, each with the file, line, column and key path; empty when the text is fine.
SIMTUNE_API std::vector<Diagnostic> check_yaml_text(const std::string& text,
                                                    const std::string& file);

// read_input_file() followed by check_yaml_text(); throws InputError with every problem.
SIMTUNE_API std::string read_yaml_input(const std::string& path, const std::string& what);

}  // namespace simtune
