#include "exec/executor.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "exec/parallel.hpp"

namespace simtune {

TrialExecutor::~TrialExecutor() = default;

LocalExecutor::LocalExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs)
    : factories_(std::move(factories)), jobs_(jobs == 0 ? default_jobs() : jobs) {}

// The longest episodes start first (by their factory's scenario duration; ties keep the batch's
// order): a multi-case batch whose long case came last would otherwise leave that case running
// alone at the end (three cases of 25, 12 and 12 s on two threads: 37 s instead of 25). Results
// are still written by index, so the order changes no number.
void LocalExecutor::evaluate(std::span<TrialTask> tasks) {
  std::vector<std::size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto duration = [&](std::size_t i) {
    const std::size_t f = tasks[i].factory;
    return f < factories_.size() ? factories_[f]->plant_info().duration : 0.0;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return duration(a) > duration(b); });
  parallel_for(tasks.size(), jobs_, [&](std::size_t k) {
    TrialTask& task = tasks[order[k]];
    task.result = evaluate_task(factories_, task);
  });
}

std::unique_ptr<TrialExecutor> make_local_executor(std::vector<const TrialFactory*> factories,
                                                   std::size_t jobs) {
  return std::make_unique<LocalExecutor>(std::move(factories), jobs);
}

}  // namespace simtune
