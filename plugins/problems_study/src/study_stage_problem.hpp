#pragma once
// The `study_stage` Problem: one joint of one tune stage of a spec, as the study evaluates it, so
// that every optimiser can be benchmarked on the real controller-tuning task (bench_optimizers
// --problem study_stage:spec=bench/specs/paper.yaml,joint=shoulder_lift).
//
// Built on the public study API (simtune/study_api.hpp: StudySpec::problem), once: the spec is
// loaded and validated, the set the stage starts from is resolved and calibrated by the spec's
// calibrate stages (the same controllers, seeds and experiments as `simtune run`), and the
// candidate is seeded from the controller it replaces. Every other joint keeps that set's (e.g.
// Ziegler-Nichols) controller. evaluate() runs one episode with the candidate at the given
// parameters on the study's episode seed and returns its cost J, or the trial's failure. The
// search space is the stage's `search` block with the candidate's own values (the ZN-equivalent
// point) as initial guess. Plugins are found through SIMTUNE_PLUGIN_PATH and the plugin folder
// next to libsimtune.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>

#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "simtune/study_api.hpp"

namespace simtune::problems_study {

class StudyStageProblem : public Problem {
 public:
  static Schema schema();
  explicit StudyStageProblem(const Parameters& params);
  ~StudyStageProblem() override;

  [[nodiscard]] const SearchSpace& space() const override { return space_; }
  [[nodiscard]] Outcome evaluate(std::span<const double> physical_x) override;
  [[nodiscard]] std::optional<double> known_minimum() const override { return reference_; }

  // The gains the candidate was seeded with ({kp, ki, kd, from}; {} when none).
  [[nodiscard]] nlohmann::json seeded_from() const { return problem_->seeded_from(); }

 private:
  std::unique_ptr<api::StageProblem> problem_;
  SearchSpace space_;
  std::optional<double> reference_;
};

}  // namespace simtune::problems_study
