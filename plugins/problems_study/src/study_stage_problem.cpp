#include "study_stage_problem.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "simtune/error.hpp"

namespace simtune::problems_study {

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

namespace {
std::string first_problem(const InputError& e) {
  return e.diagnostics().empty() ? std::string(e.what()) : e.diagnostics().front().str();
}
}  // namespace

StudyStageProblem::StudyStageProblem(const Parameters& params) {
  const std::string file = params.string("spec");
  const api::Plugins plugins;
  std::optional<api::StudySpec> spec;
  try {
    spec = api::StudySpec::load(file, plugins);
  } catch (const InputError& e) {
    throw ParameterError("spec", "'" + file + "' is not a valid spec: " + first_problem(e));
  }
  // The stage and the joint, checked here so that each error names its parameter.
  const nlohmann::json stages = spec->stages();
  const std::int64_t wanted = params.integer("stage");
  std::optional<std::size_t> found;
  for (std::size_t i = 0; i < stages.size() && !found; ++i) {
    const std::string kind = stages[i]["stage"];
    const bool tune = kind == "tune" || kind == "tune_sequential";
    if (wanted < 0 ? tune : static_cast<std::int64_t>(i) == wanted) {
      if (!tune)
        throw ParameterError(
            "stage", "study[" + std::to_string(i) + "] of '" + file +
                         "' is not a tune or tune_sequential stage" +
                         (kind == "tune_coupled"
                              ? " (a tune_coupled stage searches several joints at once; this "
                                "problem is one joint's search)"
                              : ""));
      found = i;
    }
  }
  if (!found)
    throw ParameterError(
        "stage", wanted < 0 ? "'" + file + "' has no tune stage"
                            : "'" + file + "' has " + std::to_string(stages.size()) +
                                  " stages; there is no study[" + std::to_string(wanted) + "]");
  const auto joints = stages[*found]["joints"].get<std::vector<std::string>>();
  std::string joint = params.string("joint");
  if (joint.empty()) joint = joints.front();
  if (std::find(joints.begin(), joints.end(), joint) == joints.end()) {
    std::string listed;
    for (const auto& j : joints) listed += (listed.empty() ? "" : ", ") + j;
    throw ParameterError("joint", "'" + joint + "' is not tuned by study[" +
                                      std::to_string(*found) + "]; it tunes " + listed);
  }
  try {
    problem_ = std::make_unique<api::StageProblem>(spec->problem(found, joint));
  } catch (const InputError& e) {
    throw ParameterError("stage", "'" + file + "': " + first_problem(e));
  }
  space_ = SearchSpace(problem_->dimensions());
  space_.initial_guesses.push_back(space_.to_unit(problem_->initial_point()));
  if (params.boolean("use_reference")) reference_ = params.real("reference_cost");
}

StudyStageProblem::~StudyStageProblem() = default;

Outcome StudyStageProblem::evaluate(std::span<const double> physical_x) {
  if (physical_x.size() != space_.size())
    return Outcome::failure(FailureReason::kInvalidParameters,
                            "expected " + std::to_string(space_.size()) + " coordinates, got " +
                                std::to_string(physical_x.size()));
  const api::Evaluation e = problem_->evaluate(physical_x);
  if (e.ok) return Outcome::success(e.cost);
  return Outcome::failure(failure_reason_from_string(e.reason).value_or(FailureReason::kPlantError),
                          e.message);
}

}  // namespace simtune::problems_study
