#pragma once
// Where trials run. A study or bench hands batches of independent trials to an executor; the
// local one runs them on threads, an isolating one (isolated_executor.*) in forked
// children, an MPI one (mpi_executor.*) on other ranks. Results
// come back by index, so they do not depend on where or in which order trials ran.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "trial/trial.hpp"

namespace simtune {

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

// Makes the executor for a run from its trial factories and the --jobs value (default: threads).
using ExecutorFactory = std::function<std::unique_ptr<TrialExecutor>(
    std::vector<const TrialFactory*> factories, std::size_t jobs)>;

SIMTUNE_API std::unique_ptr<TrialExecutor> make_local_executor(
    std::vector<const TrialFactory*> factories, std::size_t jobs);

}  // namespace simtune
