#pragma once
// The table of stage kinds. A kind (`stage: NAME` in a spec) is one StageKind: how its keys are
// read, validated and checked, how it runs, how its summary is written to and read from
// summary.json, and what `simtune run` prints of it. The core's kinds are the rows of
// study/stage_kinds.cpp; a program (or a test) adds one with register_stage_kind. Nothing else in
// the core names a kind: the spec reader, the study, summary.json and the CLI go through the row.
#include <yaml-cpp/yaml.h>

#include <any>
#include <cstddef>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "simtune/error.hpp"
#include "simtune/export.hpp"

namespace simtune {

class Registry;
class SpecReader;
class TrialFactory;
struct ComponentSpec;
struct Spec;
class ValidatedSpec;
struct StageSpec;
struct StageContext;
struct StudyState;
struct StageResult;

// What every stage reader shares: the reader, the spec read so far and the controller sets a
// stage may name (the spec's, and those that earlier stages make).
struct StudyReader {
  SpecReader& r;
  const Spec& spec;
  std::set<std::string> known_sets;

  // An error at `at` unless `name` is a known set.
  SIMTUNE_API void check_set(const YAML::Node& at, const std::string& path,
                             const std::string& name);
};

// What a stage's check sees before anything runs: the validated spec, its plugins, the trial
// factory of the spec's plant (its channels) and the stage's index.
struct StageCheck {
  const ValidatedSpec& spec;
  const Registry& registry;
  const TrialFactory& factory;
  std::size_t index;
};

struct StageKind {
  const char* name;  // as a spec writes it, and summary.json's "stage"
  // Its cases (or, with none, the spec's plant) are tuned on: no held-out case may be one of them.
  bool tunes = false;
  bool needs_objective = false;  // its trials are scored
  // load_spec: reads the stage's keys (`stage:` included in what it allows) into `stage.body`;
  // problems go to the reader.
  void (*read)(StudyReader& in, const YAML::Node& node, StageSpec& stage) = nullptr;
  // validate_spec: the body's components against their plugins' schemas (null: none).
  void (*validate)(const Spec& spec, StageSpec& stage, const Registry& registry,
                   std::vector<Diagnostic>& problems) = nullptr;
  // Building the study: what needs the plant or a built plugin (joint names, an optimiser that
  // fits its space), before anything runs (null: nothing).
  void (*check)(const StageCheck& check, std::vector<Diagnostic>& problems) = nullptr;
  // The components of its body whose inputs the journal fingerprints for --resume (files their
  // parameters name, plugin libraries); null: none.
  std::vector<const ComponentSpec*> (*components)(const StageSpec& stage) = nullptr;
  // Runs the stage; returns its summary, the body of its StageResult.
  std::any (*run)(const StageContext& context, StudyState& state) = nullptr;
  // The summary as summary.json's stage object holds it (beside "index" and "stage"), and back.
  nlohmann::json (*summary_to_json)(const std::any& summary) = nullptr;
  std::any (*summary_from_json)(const nlohmann::json& stage) = nullptr;
  // What `simtune run` prints of the stage's result after the run (null: nothing).
  void (*print)(std::ostream& out, const StageResult& result) = nullptr;
};

// summary_to_json / summary_from_json for a summary type with to_json/from_json.
template <class Summary>
nlohmann::json summary_json(const std::any& summary) {
  return std::any_cast<const Summary&>(summary);
}
template <class Summary>
std::any summary_of_json(const nlohmann::json& stage) {
  return stage.get<Summary>();
}

// The kind named `name`, or null.
SIMTUNE_API const StageKind* find_stage_kind(std::string_view name);
// Every kind's name: the core's in their order, then the registered ones in theirs.
SIMTUNE_API std::vector<std::string> stage_kind_names();
// Adds a kind (kept for the life of the process). A name already taken is a std::logic_error.
SIMTUNE_API void register_stage_kind(const StageKind& kind);

}  // namespace simtune
