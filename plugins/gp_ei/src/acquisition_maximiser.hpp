#pragma once
// Multi-start maximisation of an Acquisition over the unit cube: score many candidates (uniform
// random points plus Gaussian perturbations of the best observed points), then polish the best
// distinct ones with bounded L-BFGS (NLopt LD_LBFGS) on the analytic gradient.
#include <cstddef>
#include <random>
#include <vector>

#include "acquisition.hpp"

namespace simtune::gp_ei {

struct MaximiserOptions {
  std::size_t candidates = 1000;  // points scored before local search
  std::size_t local_starts = 5;   // best distinct candidates polished by L-BFGS
  double local_fraction = 0.3;    // share of candidates drawn around the anchors
  int local_evaluations = 60;     // L-BFGS evaluations per start
};

struct MaximiserResult {
  std::vector<double> x;
  double value;
};

// `anchors`: points to search around (e.g. the best observations). `exclude`: points the result
// must differ from (pending batch members); a result closer than 1e-6 (max-norm) to one of them is
// replaced by the best candidate that is not.
MaximiserResult maximise_acquisition(const Acquisition& acquisition,
                                     const std::vector<std::vector<double>>& anchors,
                                     const std::vector<std::vector<double>>& exclude,
                                     const MaximiserOptions& options, std::mt19937_64& rng);

}  // namespace simtune::gp_ei
