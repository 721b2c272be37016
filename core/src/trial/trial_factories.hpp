#pragma once
// The trial factories of a run or bench, and their numbering. A task names its factory by index
// (TrialTask::factory), and every process that evaluates tasks (rank 0's threads, --isolate
// children, MPI workers) builds this list from the same input, so the numbering lives here and
// nowhere else: for a run, factory 0 is the spec's own plant, then every stage's cases in stage
// order (case c of stage s is first_case(s) + c); for a bench, factory i is suite case i.
#include <cstddef>
#include <memory>
#include <vector>

#include "trial/trial.hpp"

namespace simtune {

class SIMTUNE_API TrialFactories {
 public:
  // A run's: the spec's plant and its stages' cases (the specs are copied and owned, so the
  // factories outlive the caller's spec).
  TrialFactories(const ValidatedSpec& spec, const Registry& registry);
  // One factory per spec, in order (a bench's suite cases).
  TrialFactories(std::vector<ValidatedSpec> specs, const Registry& registry);

  [[nodiscard]] const TrialFactory& operator[](std::size_t i) const { return *factories_.at(i); }
  [[nodiscard]] const TrialFactory& front() const { return *factories_.front(); }
  [[nodiscard]] std::size_t size() const { return factories_.size(); }
  // The factory of stage `stage_index`'s first case (a run's list only).
  [[nodiscard]] std::size_t first_case(std::size_t stage_index) const {
    return first_case_.at(stage_index);
  }
  // What executors take.
  [[nodiscard]] std::vector<const TrialFactory*> pointers() const;

 private:
  std::vector<std::unique_ptr<const ValidatedSpec>> specs_;  // stable: factories keep references
  std::vector<std::unique_ptr<TrialFactory>> factories_;
  std::vector<std::size_t> first_case_;  // per stage of a run
};

}  // namespace simtune
