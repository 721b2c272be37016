#pragma once
// Runs a study from spec text, as `simtune run` would, for tests: the text is written to a file of
// its own (the spec hash is of the file's bytes, so the same text gives the same hash wherever it
// is), loaded and validated against the test and first-party plugins, and run into `out`.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "spec/spec.hpp"
#include "study/study.hpp"
#include "test_support.hpp"

namespace simtune::testing {

// With the run's options as given (out_dir, jobs, executor, ...).
inline nlohmann::json run_study_text(const std::string& text, const RunOptions& options) {
  TempDir spec_dir;
  const auto file = spec_dir.write("study.yaml", text);
  auto registry = test_and_first_party_registry();
  const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  Study study(spec, *registry, options);
  return study.run();
}

inline nlohmann::json run_study_text(const std::string& text, const std::filesystem::path& out,
                                     std::size_t jobs, bool resume = false) {
  RunOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.resume = resume;
  o.progress = false;
  return run_study_text(text, o);
}

}  // namespace simtune::testing
