#pragma once
// The study spec: YAML with spec_version 1 (docs/spec.md). Loading is two steps: load_spec()
// checks the structure; validate_spec() checks every component's parameters against its plugin's
// schema. Both collect every problem and throw one InputError.
#include <yaml-cpp/yaml.h>

#include <any>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "episode/episode.hpp"
#include "plugin/registry.hpp"
#include "simtune/error.hpp"
#include "simtune/parameters.hpp"
#include "spec/cases.hpp"

namespace simtune {

inline constexpr int kSpecVersion = 1;

// `plugin:` plus parameters. `raw` keeps the user's YAML (flattened to dotted names) until the
// plugin's schema tells how to read it; `params` is the validated result.
struct ComponentSpec {
  std::string plugin;
  std::string key_path;  // e.g. "controllers.baseline[0]"
  SourceMark mark;
  std::vector<std::pair<std::string, YAML::Node>> raw;
  Parameters params;                     // filled by validate_spec
  const PluginRecord* record = nullptr;  // filled by validate_spec: read through plugin_record()

  // The plugin validate_spec found. Consumers take a ValidatedSpec, so from them the record is
  // always set; kept as a defensive check for code that reads a plain Spec: before validation
  // (or when it found none) a std::logic_error naming the component, never a null dereference.
  [[nodiscard]] SIMTUNE_API const PluginRecord& plugin_record() const;
};

struct ControllerEntry {
  ComponentSpec component;
  bool all_joints = false;
  std::vector<std::string> joints;
  SourceMark joints_mark;
};

struct ControllerSetSpec {
  std::string name;
  SourceMark mark;
  std::vector<ControllerEntry> entries;
};

struct SearchParamSpec {
  std::string name;
  double lower = 0;
  double upper = 1;
  bool log = false;
  SourceMark mark;
};

// A case of a stage: the spec's plant with the case's overrides, run on `seeds` episode seeds.
struct PlantCase : CaseSpec {
  ComponentSpec plant;  // filled by validate_spec (stage cases) or load_suite
  std::int64_t seeds = 1;
};

// How a multi-case tune stage turns a candidate's per-episode costs into the one the optimiser
// sees: their mean, their maximum, or their CVaR at level alpha (the mean of the worst
// ceil(alpha * n)).
enum class Aggregate { kNone, kMean, kMax, kCvar };
const char* to_string(Aggregate a);

// stage: calibrate.
struct CalibrateStageSpec {
  std::vector<std::string> sets;
};

// tune: one candidate over the stage's joints; tune_sequential: joint by joint, each from the
// previous best; tune_coupled: one candidate per joint, all their parameters in one search space.
enum class TuneMode { kTogether, kSequential, kCoupled };

// stage: tune, tune_sequential, tune_coupled.
struct TuneStageSpec {
  TuneMode mode = TuneMode::kTogether;
  std::string from;    // the set to start from
  std::string output;  // the name of the resulting set (default "tuned")
  std::vector<std::string> joints;
  ComponentSpec candidate;  // the controller placed on the joint(s)
  std::vector<SearchParamSpec> search;
  // Write the replaced controller's linear gains into the candidate's seeded_by parameters.
  bool seed_from_baseline = true;
  ComponentSpec optimizer;
  std::int64_t evaluations = 20;
  std::int64_t batch = 1;  // points asked at once
  // Score only the tuned joint(s) while tuning (the study's per-joint J); false: all joints.
  bool objective_on_tuned_joints = true;
  Aggregate aggregate = Aggregate::kNone;
  double alpha = 0;  // cvar's level
  // With cases: when set, a failed case counts with this cost; otherwise the candidate fails.
  std::optional<double> failed_case_cost;
};

// stage: compare.
struct CompareStageSpec {
  std::vector<std::string> sets;
};

struct StageKind;  // spec/stage_kind.hpp: one row of the table of stage kinds

// One element of `study:`. What every stage has (its kind, place and cases) is here; what only
// its kind has is its body, of the type its kind's reader put there (CalibrateStageSpec,
// TuneStageSpec, CompareStageSpec, or a registered kind's own), read with as<T>().
struct StageSpec {
  const StageKind* kind = nullptr;  // its row of the table: never null once read
  std::string key_path;             // "study[1]"
  SourceMark mark;
  // tune*: the training cases, every candidate on each (empty: the spec's plant alone);
  // compare: the cases with their roles (train, held_out). Kept outside the body because the
  // trial factories are numbered over every stage's cases, whatever its kind.
  std::vector<PlantCase> cases;
  SourceMark cases_mark;
  // The suite files the cases were read from, each with the hash of the bytes read (fingerprinted
  // for --resume: a case's seeds, names and overrides come from there).
  std::vector<std::pair<std::string, std::string>> case_files;
  std::any body;

  // The kind's name as a spec writes it (`stage: NAME`).
  [[nodiscard]] SIMTUNE_API const char* kind_name() const;
  // The body as its type; a body of another type is a programming error (std::logic_error).
  template <class T>
  [[nodiscard]] const T& as() const {
    if (const T* b = std::any_cast<T>(&body)) return *b;
    throw std::logic_error(key_path + " (stage: " + kind_name() + ") is read as another kind");
  }
  template <class T>
  [[nodiscard]] T& as() {
    return const_cast<T&>(std::as_const(*this).as<T>());
  }
  template <class T>
  [[nodiscard]] bool is() const {
    return std::any_cast<T>(&body) != nullptr;
  }
};

struct Spec {
  std::filesystem::path file;
  std::filesystem::path dir;
  std::string hash;  // of the spec file's bytes
  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  ComponentSpec plant;
  std::vector<ControllerSetSpec> controllers;
  ComponentSpec objective;
  EpisodeSettings episode;
  std::vector<StageSpec> study;
  // A case's spec (stage_case_specs, suite_case_specs): the case's controller parameters.
  std::vector<ParameterOverride> controller_overrides;
};

struct Suite;
class ValidatedSpec;
// Checks plugins exist and parameters against their schemas, fills every component's params and
// record, and gives the spec back as validated; throws InputError with every problem.
[[nodiscard]] SIMTUNE_API ValidatedSpec validate_spec(Spec spec, const Registry& registry);
// One spec per stage case, in the order of the stages and their cases (TrialFactories numbers
// the factories built from them); validated, as their plants were with the spec.
SIMTUNE_API std::vector<ValidatedSpec> stage_case_specs(const ValidatedSpec& spec);
// bench/bench.hpp: one spec per suite case, whose plants load_suite validated.
SIMTUNE_API std::vector<ValidatedSpec> suite_case_specs(const Suite& suite);

// A spec whose components validate_spec resolved: every plugin record it needs is set and every
// component's parameters are read against its plugin's schema. Only validation makes one
// (validate_spec, and the case specs derived from a validated spec or a loaded suite), so a
// consumer that takes one (TrialFactory, TrialFactories, Study, a stage's check and run) cannot be
// handed a spec that was not validated. Read-only: the Spec inside is reached with -> or *, or
// wherever a const Spec& is read.
class ValidatedSpec {
 public:
  const Spec& operator*() const { return spec_; }
  const Spec* operator->() const { return &spec_; }
  // Implicit: a function that only reads a Spec (episode_seed, declared_set) takes it as it is.
  operator const Spec&() const { return spec_; }
  // The seed is not validated: a run with another seed (`simtune run --seed`) is as valid.
  void reseed(std::uint64_t seed) { spec_.seed = seed; }

 private:
  explicit ValidatedSpec(Spec spec) : spec_(std::move(spec)) {}
  friend ValidatedSpec validate_spec(Spec spec, const Registry& registry);
  friend std::vector<ValidatedSpec> stage_case_specs(const ValidatedSpec& spec);
  friend std::vector<ValidatedSpec> suite_case_specs(const Suite& suite);

  Spec spec_;
};

// Reads an `episode:` block of a spec or a suite into `out`: a map with record_every (>= 1) and
// max_saturation_time, divergence_margin, trial_timeout (>= 0 s); anything else, a value out of
// range or of the wrong type is a diagnostic in `problems` (all of them, not the first).
SIMTUNE_API void read_episode_settings(const YAML::Node& node, const std::string& file,
                                       EpisodeSettings& out, std::vector<Diagnostic>& problems);

// Parses and checks the structure; throws InputError with every problem.
SIMTUNE_API Spec load_spec(const std::filesystem::path& file);
// The same for a spec given as text, read as if it were `file` (which need not exist): messages
// name `file`, and paths inside the spec are relative to its folder.
SIMTUNE_API Spec load_spec_text(const std::string& text, const std::filesystem::path& file);

// Converts a component's raw YAML to Parameters against a schema; appends problems. Paths are
// resolved relative to `base_dir`. Used for specs, suites and candidates.
SIMTUNE_API Parameters read_parameters(const ComponentSpec& component, const Schema& schema,
                                       const std::filesystem::path& base_dir,
                                       std::vector<Diagnostic>& problems);
// `params` (a controller's validated parameters, on `schema`) with every override whose key the
// schema declares, each checked as the spec's own values are; the other overrides are skipped.
// Problems go to `problems` (and the value is left as it was).
SIMTUNE_API Parameters with_controller_overrides(Parameters params, const Schema& schema,
                                                 const std::vector<ParameterOverride>& overrides,
                                                 std::vector<Diagnostic>& problems);
// Check time of a case's controller overrides against the controllers a run can use: each key
// must be a parameter of at least one of them, and its value valid for each that declares it.
SIMTUNE_API void check_controller_overrides(const std::vector<ParameterOverride>& overrides,
                                            const std::vector<const PluginRecord*>& controllers,
                                            std::vector<Diagnostic>& problems);
SIMTUNE_API SourceMark mark_of(const YAML::Node& node, const std::string& file);
SIMTUNE_API std::string fnv1a_hex(const std::string& bytes);

}  // namespace simtune
