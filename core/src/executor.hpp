#pragma once
// Where trials run. A study or bench hands batches of independent trials to an executor; the
// local one runs them on threads, an MPI one (core/src/mpi_executor.*) on other ranks. Results
// come back by index, so they do not depend on where or in which order trials ran.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "study.hpp"

namespace simtune {

struct TrialTask {
  std::size_t factory = 0;  // index into the executor's factories (a bench case; 0 in studies)
  ResolvedSet set;
  std::uint64_t seed = 0;
  // When not empty, the objective scores only these joints (a tune stage's tuned joints);
  // applies to objectives whose schema has a `joints` parameter.
  std::vector<std::string> objective_joints;
  TrialResult result;  // filled by the executor
};

class SIMTUNE_API TrialExecutor {
 public:
  virtual ~TrialExecutor();
  virtual void evaluate(std::span<TrialTask> tasks) = 0;
  // How many trials it runs at once; callers size their batches by it.
  [[nodiscard]] virtual std::size_t width() const = 0;
};

class SIMTUNE_API LocalExecutor final : public TrialExecutor {
 public:
  LocalExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs);
  void evaluate(std::span<TrialTask> tasks) override;
  [[nodiscard]] std::size_t width() const override { return jobs_; }

 private:
  std::vector<const TrialFactory*> factories_;
  std::size_t jobs_;
};

SIMTUNE_API std::unique_ptr<TrialExecutor> make_local_executor(
    std::vector<const TrialFactory*> factories, std::size_t jobs);

// Wire format of a task (factory index, set, seed, objective joints) and of a trial's result, for
// executors that cross process boundaries. task_from_json rebuilds the set against the registry.
SIMTUNE_API nlohmann::json task_to_json(const TrialTask& task, const PlantInfo& info);
SIMTUNE_API TrialTask task_from_json(const nlohmann::json& j, const Registry& registry,
                                     const PlantInfo& info);
SIMTUNE_API nlohmann::json result_to_json(const TrialResult& r);
SIMTUNE_API TrialResult result_from_json(const nlohmann::json& j);

}  // namespace simtune
