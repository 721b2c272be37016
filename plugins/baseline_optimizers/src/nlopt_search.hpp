#pragma once
// nlopt: a derivative-free local method from NLopt (BOBYQA, Nelder-Mead, COBYLA or Subplex)
// driven through ask/tell.
//
// NLopt is callback-driven: it calls f(x) and wants the value back before it continues. Here it
// runs on a dedicated worker thread whose objective callback hands x over to ask(), then blocks
// until tell() hands the value back. The handoff is strictly sequential (one point in flight), so
// the asks are the same for the same seed and tells whatever the thread timing. When NLopt stops
// (converged), a new run starts from a seeded random point with the remaining budget.
//
// Initial guesses are evaluated first and the best one becomes the first start point. A failed
// trial is fed to NLopt as a penalty: the worst successful cost seen plus the spread of the
// successful costs (1 if there is none, 1e10 if nothing has succeeded yet). Extra points asked
// while an NLopt point is still in flight (batches) are uniform random fills.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"

namespace simtune::baseline_optimizers {

class NloptSearch : public Optimizer {
 public:
  static Schema schema();
  explicit NloptSearch(const Parameters& params);
  ~NloptSearch() override;
  NloptSearch(const NloptSearch&) = delete;
  NloptSearch& operator=(const NloptSearch&) = delete;

  void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) override;
  [[nodiscard]] std::vector<double> ask() override;
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

  [[nodiscard]] std::size_t restarts() const { return runs_started_ > 0 ? runs_started_ - 1 : 0; }

 private:
  void start_run();
  void stop_worker();
  void worker_main(std::vector<double> x0, int max_evaluations);
  double exchange(const double* x);  // worker side of the handoff
  static double objective(unsigned n, const double* x, double* grad, void* self);
  [[nodiscard]] double penalty() const;
  std::vector<double> random_point();

  // Configuration.
  int algorithm_;  // nlopt::algorithm
  double initial_step_;
  double xtol_;

  // Run state (main thread only).
  SearchSpace space_;
  std::size_t budget_ = 0;
  std::size_t told_ = 0;
  std::size_t next_guess_ = 0;
  std::mt19937_64 rng_;
  std::optional<std::vector<double>> in_flight_;  // NLopt's point, asked and not yet told
  std::optional<std::vector<double>> best_x_;
  double best_ok_ = 0, worst_ok_ = 0;
  bool any_ok_ = false;
  std::size_t runs_started_ = 0;
  int evaluations_in_run_ = 0;

  // Handoff between the worker and ask/tell, guarded by mutex_.
  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::vector<double>> request_;  // posted by the worker
  std::optional<double> reply_;                 // posted by tell()
  bool stopping_ = false;
  bool worker_done_ = false;
};

}  // namespace simtune::baseline_optimizers
