#include "study_stage_problem.hpp"

#include <algorithm>
#include <cmath>

#include "params/params_json.hpp"
#include "simtune/error.hpp"

namespace simtune::study_problem {

Schema StudyStageProblem::schema() {
  Schema s;
  s.path("spec", std::nullopt, "the study spec (YAML) whose tune stage is wrapped");
  s.integer("stage", -1, "index of the tune stage in the spec's study list; -1 = the first one")
      .with_bounds(-1, 10000);
  s.string("joint", std::string(""), "the joint tuned; empty = the stage's first joint");
  s.boolean(
      "use_reference", false,
      "report reference_cost as the known minimum (for regret), e.g. the best J of a long run");
  s.real("reference_cost", 0.0, "the reference cost used when use_reference is true");
  return s;
}

StudyStageProblem::StudyStageProblem(const Parameters& params) {
  const std::string file = params.string("spec");
  try {
    spec_ = load_spec(file);
  } catch (const InputError& e) {
    throw ParameterError("spec", "'" + file + "' is not a valid spec: " +
                                     (e.diagnostics().empty() ? std::string(e.what())
                                                              : e.diagnostics().front().str()));
  }
  registry_ = std::make_unique<Registry>();
  registry_->discover();
  try {
    validate_spec(spec_, *registry_);
  } catch (const InputError& e) {
    throw ParameterError("spec", "'" + file + "': " +
                                     (e.diagnostics().empty() ? std::string(e.what())
                                                              : e.diagnostics().front().str()));
  }

  // The tune stage.
  const std::int64_t wanted = params.integer("stage");
  std::optional<std::size_t> found;
  for (std::size_t i = 0; i < spec_.study.size(); ++i) {
    const auto kind = spec_.study[i].kind;
    const bool tune = kind == StageKind::kTune || kind == StageKind::kTuneSequential;
    if (wanted < 0 ? tune && !found : static_cast<std::int64_t>(i) == wanted) {
      if (!tune)
        throw ParameterError(
            "stage", "study[" + std::to_string(i) + "] of '" + file +
                         "' is not a tune or tune_sequential stage" +
                         (kind == StageKind::kTuneCoupled
                              ? " (a tune_coupled stage searches several joints at once; this "
                                "problem is one joint's search)"
                              : ""));
      found = i;
    }
  }
  if (!found)
    throw ParameterError(
        "stage", wanted < 0 ? "'" + file + "' has no tune stage"
                            : "'" + file + "' has " + std::to_string(spec_.study.size()) +
                                  " stages; there is no study[" + std::to_string(wanted) + "]");
  stage_index_ = *found;
  const StageSpec& stage = spec_.study[stage_index_];
  std::string joint = params.string("joint");
  if (joint.empty()) joint = stage.joints.front();
  if (std::find(stage.joints.begin(), stage.joints.end(), joint) == stage.joints.end()) {
    std::string listed;
    for (const auto& j : stage.joints) listed += (listed.empty() ? "" : ", ") + j;
    throw ParameterError("joint", "'" + joint + "' is not tuned by study[" +
                                      std::to_string(stage_index_) + "]; it tunes " + listed);
  }
  const ControllerSetSpec* from = nullptr;
  for (const auto& set : spec_.controllers)
    if (set.name == stage.from) from = &set;
  if (!from)
    throw ParameterError("stage", "study[" + std::to_string(stage_index_) + "] starts from '" +
                                      stage.from +
                                      "', a set made by an earlier stage; only sets declared in "
                                      "the spec's controllers can be wrapped");

  factory_ = std::make_unique<TrialFactory>(spec_, *registry_);
  baseline_ = factory_->resolve(*from);
  // The calibrate stages before the tune stage that calibrate this set, as `simtune run` does.
  for (std::size_t i = 0; i < stage_index_; ++i) {
    const StageSpec& st = spec_.study[i];
    if (st.kind != StageKind::kCalibrate ||
        std::find(st.sets.begin(), st.sets.end(), stage.from) == st.sets.end())
      continue;
    for (std::size_t m = 0; m < baseline_.members.size(); ++m) {
      auto& member = baseline_.members[m];
      auto controller = registry_->create<Controller>(*member.record, member.params);
      controller->bind(factory_->plant_info(), member.channels);
      if (!wants_calibration(*controller)) continue;
      const Calibration cal =
          calibrate_controller(*factory_, member, calibration_seed(spec_, i, stage.from, m));
      member.params = parameters_from_json(to_json(cal.parameters), member.record->schema,
                                           "calibration of " + stage.from);
    }
  }
  candidate_ = prepare_candidate(*factory_, stage, baseline_, {joint});
  if (params.boolean("use_reference")) reference_ = params.real("reference_cost");
}

StudyStageProblem::~StudyStageProblem() = default;

Outcome StudyStageProblem::evaluate(std::span<const double> physical_x) {
  if (physical_x.size() != candidate_.dims.size())
    return Outcome::failure(FailureReason::kInvalidParameters,
                            "expected " + std::to_string(candidate_.dims.size()) +
                                " coordinates, got " + std::to_string(physical_x.size()));
  const StageSpec& stage = spec_.study[stage_index_];
  std::string invalid;
  ResolvedSet set = baseline_;
  set.members.push_back(candidate_controller(candidate_, stage, physical_x, &invalid));
  if (!invalid.empty()) return Outcome::failure(FailureReason::kInvalidParameters, invalid);
  const TrialResult result = factory_->evaluate(
      set, episode_seed(spec_), nullptr,
      stage.objective_on_tuned_joints ? candidate_.joints : std::vector<std::string>{});
  return result.outcome;
}

}  // namespace simtune::study_problem
