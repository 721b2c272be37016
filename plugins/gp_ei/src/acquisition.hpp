#pragma once
// The acquisition that gp_ei maximises, in log space:
//
//   a(x) = log EI(x)                       expected improvement below the incumbent (log_ei.hpp)
//        + log P(feasible | x)             when some trials failed (feasibility classifier)
//        + sum_j log phi_j(x)              local penalisation of pending batch points
//
// P(feasible | x) = Phi(m(x) / 0.2), where m is the posterior mean of a GP regressed on labels
// +1 (success) / -1 (failure) with a constant prior mean equal to the average label (so that where
// most trials failed, unexplored space counts as probably failing): least-squares classification
// with a probit link (Rasmussen & Williams 2006, section 6.5). The link uses the mean only, with a
// fixed sharpness, because the objective's GP (which never sees failures) tends to extrapolate low
// costs into a failing region: there the classifier's variance is still large between failures, and
// a variance-aware probit (m / sqrt(s2 + noise)) was measured to let EI pull most asks into the
// failing half of a test problem. Unexplored regions get P = 0.5, a region between failures P ~
// Phi(-2.5..-5).
//
// Local penalisation (Gonzalez, Dai, Hennig, Lawrence, "Batch Bayesian optimization via local
// penalization", AISTATS 2016), written for minimisation: a pending point x_j with posterior
// (mu_j, s_j) cannot hide a value below the best observation M within the ball of radius
// (mu_j - M)/L, L a Lipschitz constant of the posterior mean, so
//   phi_j(x) = Phi((L |x - x_j| - mu_j + M) / s_j).
#include <cstddef>
#include <vector>

#include "gaussian_process.hpp"

namespace simtune::gp_ei {

struct LocalPenalty {
  std::vector<double> centre;
  double mean = 0;   // posterior mean at the centre
  double sigma = 1;  // posterior standard deviation at the centre
};

class Acquisition {
 public:
  // `feasibility` may be null; it models labels minus `feasibility_mean` (its prior mean).
  // `lipschitz` and `best_observed` are used only with penalties.
  Acquisition(const GaussianProcess& model, double incumbent, double xi,
              const GaussianProcess* feasibility, double feasibility_mean,
              std::vector<LocalPenalty> penalties, double lipschitz, double best_observed);

  [[nodiscard]] std::size_t dims() const { return model_.dims(); }
  // log-acquisition at x; fills grad (dims values) when not null.
  double evaluate(const double* x, double* grad) const;
  // log-acquisition at the columns of X (dims x m), without gradients: one batched prediction.
  void evaluate_many(const Eigen::MatrixXd& X, std::vector<double>& out) const;

 private:
  [[nodiscard]] double combine(const double* x, double mean, double var,
                               double feasibility_m) const;
  const GaussianProcess& model_;
  double incumbent_;
  double xi_;
  const GaussianProcess* feasibility_;
  double feasibility_mean_;
  std::vector<LocalPenalty> penalties_;
  double lipschitz_;
  double best_observed_;
  mutable std::vector<double> d_mean_, d_var_;
};

// Largest posterior-mean gradient norm over `points` (each dims values): the Lipschitz estimate
// of Gonzalez et al. 2016 (who take the maximum over a sample of the domain).
double estimate_lipschitz(const GaussianProcess& model,
                          const std::vector<std::vector<double>>& points);

}  // namespace simtune::gp_ei
