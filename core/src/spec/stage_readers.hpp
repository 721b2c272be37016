#pragma once
// The readers and validators of the core's stage kinds (spec.cpp), which the table of kinds
// (study/stage_kinds.cpp) names. A kind's body is filled here: CalibrateStageSpec,
// TuneStageSpec (one function per TuneMode), CompareStageSpec.
#include <string>
#include <vector>

#include "spec/spec.hpp"
#include "spec/stage_kind.hpp"

namespace simtune {

void read_calibrate_stage(StudyReader& in, const YAML::Node& node, StageSpec& stage);
void read_tune_stage(StudyReader& in, const YAML::Node& node, StageSpec& stage);
void read_tune_sequential_stage(StudyReader& in, const YAML::Node& node, StageSpec& stage);
void read_tune_coupled_stage(StudyReader& in, const YAML::Node& node, StageSpec& stage);
void read_compare_stage(StudyReader& in, const YAML::Node& node, StageSpec& stage);
// The candidate and optimiser against their plugins, and the search's names against the
// candidate's schema (each must be a tunable parameter).
void validate_tune_stage(const Spec& spec, StageSpec& stage, const Registry& registry,
                         std::vector<Diagnostic>& problems);

// A calibrate or compare stage's `controllers:`: names of known sets, each named once. Offered
// to registered kinds too.
SIMTUNE_API std::vector<std::string> read_stage_sets(StudyReader& in, const YAML::Node& node,
                                                     const std::string& path);

}  // namespace simtune
