#include "nlopt_search.hpp"

#include <algorithm>
#include <nlopt.hpp>
#include <string>

#include "optimizer_checks.hpp"
#include "simtune/error.hpp"

namespace simtune::baseline_optimizers {

Schema NloptSearch::schema() {
  Schema s;
  s.choice("method", "bobyqa", {"bobyqa", "neldermead", "cobyla", "sbplx"},
           "NLopt derivative-free local method (LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA, LN_SBPLX)");
  s.real("initial_step", 0.2,
         "initial step (trust-region radius or simplex size), unit coordinates")
      .with_bounds(1e-4, 0.5);
  s.real("xtol", 1e-4, "relative step tolerance at which one local run stops and a restart begins")
      .with_bounds(1e-12, 0.1);
  return s;
}

NloptSearch::NloptSearch(const Parameters& params)
    : initial_step_(params.real("initial_step")), xtol_(params.real("xtol")) {
  const std::string& method = params.string("method");
  if (method == "bobyqa")
    algorithm_ = nlopt::LN_BOBYQA;
  else if (method == "neldermead")
    algorithm_ = nlopt::LN_NELDERMEAD;
  else if (method == "cobyla")
    algorithm_ = nlopt::LN_COBYLA;
  else if (method == "sbplx")
    algorithm_ = nlopt::LN_SBPLX;
  else
    throw ParameterError("method", "unknown NLopt method '" + method + "'");
}

NloptSearch::~NloptSearch() { stop_worker(); }

void NloptSearch::begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) {
  optimizer_support::check_begin("nlopt", space, budget);
  stop_worker();
  space_ = space;
  budget_ = budget;
  told_ = 0;
  next_guess_ = 0;
  rng_.seed(seed);
  in_flight_.reset();
  best_x_.reset();
  any_ok_ = false;
  runs_started_ = 0;
}

std::vector<double> NloptSearch::random_point() {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x(space_.size());
  for (double& xi : x) xi = unit(rng_);
  return x;
}

void NloptSearch::start_run() {
  stop_worker();
  // The first run starts at the best initial guess; later runs (after convergence) at random.
  std::vector<double> x0 = (runs_started_ == 0 && best_x_) ? *best_x_ : random_point();
  const std::size_t remaining = budget_ > told_ ? budget_ - told_ : 0;
  // A run never needs fewer evaluations than BOBYQA's first interpolation set (2d + 1).
  const auto max_evaluations =
      static_cast<int>(std::max<std::size_t>(remaining, 2 * space_.size() + 3));
  {
    std::lock_guard lock(mutex_);
    request_.reset();
    reply_.reset();
    stopping_ = false;
    worker_done_ = false;
  }
  evaluations_in_run_ = 0;
  ++runs_started_;
  worker_ = std::thread(&NloptSearch::worker_main, this, std::move(x0), max_evaluations);
}

void NloptSearch::stop_worker() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void NloptSearch::worker_main(std::vector<double> x0, int max_evaluations) {
  try {
    nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm_), static_cast<unsigned>(x0.size()));
    opt.set_lower_bounds(0.0);
    opt.set_upper_bounds(1.0);
    opt.set_min_objective(&NloptSearch::objective, this);
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_rel(xtol_);
    opt.set_initial_step(initial_step_);
    double value = 0;
    opt.optimize(x0, value);
  } catch (...) {
    // Forced stop (begin/destructor), convergence or roundoff: in every case this run is over.
  }
  {
    std::lock_guard lock(mutex_);
    worker_done_ = true;
  }
  changed_.notify_all();
}

double NloptSearch::objective(unsigned /*n*/, const double* x, double* /*grad*/, void* self) {
  return static_cast<NloptSearch*>(self)->exchange(x);
}

double NloptSearch::exchange(const double* x) {
  std::unique_lock lock(mutex_);
  request_.emplace(x, x + space_.size());
  changed_.notify_all();
  changed_.wait(lock, [&] { return reply_.has_value() || stopping_; });
  if (stopping_) throw nlopt::forced_stop();
  const double value = *reply_;
  reply_.reset();
  return value;
}

std::vector<double> NloptSearch::ask() {
  if (next_guess_ < space_.initial_guesses.size()) return space_.initial_guesses[next_guess_++];
  if (in_flight_) return random_point();  // NLopt is sequential: fill a batch at random
  for (int attempt = 0;; ++attempt) {
    if (!worker_.joinable()) start_run();
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return request_.has_value() || worker_done_; });
    if (request_) {
      in_flight_ = std::move(request_);
      request_.reset();
      ++evaluations_in_run_;
      for (double& v : *in_flight_) v = std::clamp(v, 0.0, 1.0);
      return *in_flight_;
    }
    lock.unlock();
    // The run ended (converged): restart. A run that ended without asking anything means NLopt
    // refused to run at all; say so rather than spin.
    const bool asked_nothing = evaluations_in_run_ == 0;
    worker_.join();
    if (asked_nothing && attempt > 0)
      throw RuntimeFailure("nlopt: the local method stopped without evaluating any point");
  }
}

double NloptSearch::penalty() const {
  if (!any_ok_) return 1e10;
  const double spread = worst_ok_ - best_ok_;
  return worst_ok_ + (spread > 0 ? spread : 1.0);
}

void NloptSearch::tell(std::span<const double> unit_x, const Outcome& outcome) {
  optimizer_support::check_told_point("nlopt", space_, unit_x);
  ++told_;
  const bool ok = outcome.ok && std::isfinite(outcome.cost);
  if (ok) {
    if (!any_ok_ || outcome.cost < best_ok_) {
      best_ok_ = outcome.cost;
      best_x_.emplace(unit_x.begin(), unit_x.end());
    }
    if (!any_ok_ || outcome.cost > worst_ok_) worst_ok_ = outcome.cost;
    any_ok_ = true;
  }
  if (in_flight_ && std::equal(in_flight_->begin(), in_flight_->end(), unit_x.begin())) {
    const double value = ok ? outcome.cost : penalty();
    in_flight_.reset();
    {
      std::lock_guard lock(mutex_);
      reply_ = value;
    }
    changed_.notify_all();
  }
}

}  // namespace simtune::baseline_optimizers
