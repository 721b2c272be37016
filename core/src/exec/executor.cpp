#include "exec/executor.hpp"

#include "exec/parallel.hpp"

namespace simtune {

TrialExecutor::~TrialExecutor() = default;

LocalExecutor::LocalExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs)
    : factories_(std::move(factories)), jobs_(jobs == 0 ? default_jobs() : jobs) {}

void LocalExecutor::evaluate(std::span<TrialTask> tasks) {
  parallel_for(tasks.size(), jobs_,
               [&](std::size_t i) { tasks[i].result = evaluate_task(factories_, tasks[i]); });
}

std::unique_ptr<TrialExecutor> make_local_executor(std::vector<const TrialFactory*> factories,
                                                   std::size_t jobs) {
  return std::make_unique<LocalExecutor>(std::move(factories), jobs);
}

}  // namespace simtune
