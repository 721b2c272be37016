#pragma once
// The Ziegler-Nichols experiments on one joint of a plant: the ultimate-gain search (P-only,
// bracketing then Illinois regula falsi / bisection on ln Kp) and the Astrom-Hagglund relay
// experiment. The other channels are held at their operating points by a stabilising PD.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "simtune/plant.hpp"

namespace simtune::pid {

struct ExperimentConfig {
  std::size_t channel = 0;  // plant channel under test
  double bias = 0;          // [effort] operating-point effort of the joint under test
  double excitation = 0;    // [effort] step added at t = 0 to start the oscillation
  double gain_min = 0, gain_max = 0, gain_start = 0;  // [effort/position]
  double max_duration = 0;                            // [s] per trial
  std::size_t skip_extrema = 4;  // extrema ignored at the start of a trial (transients)
  std::size_t fit_extrema = 12;  // extrema fitted after those
  double noise_band = 0;         // [position] hysteresis of the extremum detector
  double tolerance = 1e-3;       // relative width of the final Kp bracket
  int max_trials = 60;
  double relay_amplitude = 0;   // [effort] d
  double relay_hysteresis = 0;  // [position] epsilon
  bool relay_adapt_bias = true;
  std::vector<double> hold_kp, hold_kd;  // per plant channel
  std::vector<double> hold_bias;         // per plant channel [effort], added to the hold PD
  std::size_t trace_points = 200;
};

struct TrialRecord {
  double kp = 0;
  double growth_per_period = 0;  // +inf: saturated or failed, -inf: no oscillation (overdamped)
  double period = 0;
  std::string outcome;
};

struct Trace {
  std::vector<double> t, q, u;
  [[nodiscard]] nlohmann::json decimated(std::size_t points) const;
};

struct UltimateGainResult {
  double ku = 0, tu = 0;
  std::vector<TrialRecord> trials;
  Trace trace;  // the trial closest to sustained oscillation
};

struct RelayResult {
  double ku = 0, tu = 0;
  double amplitude = 0;        // a, half peak-to-peak of the output
  double relay_amplitude = 0;  // d actually applied
  double bias = 0;             // final relay bias
  int periods = 0;
  // The last periods agreed within 1 % before tuning.max_duration ran out; when false, Ku and
  // Tu come from a limit cycle still changing (reported as a warning).
  bool converged = false;
  Trace trace;
};

class JointExperiment {
 public:
  // `plant` is a fresh instance; every trial starts with plant.reset(seed).
  JointExperiment(Plant& plant, std::uint64_t seed, ExperimentConfig config);

  // Holds every channel with the PD for `settle_time` and returns the mean effort of each channel
  // over the second half (its static load, e.g. gravity). Throws RuntimeFailure.
  std::vector<double> measure_biases(double settle_time);
  UltimateGainResult ultimate_gain();  // throws RuntimeFailure when no Ku exists in the range
  RelayResult relay();                 // throws RuntimeFailure when no limit cycle forms

  [[nodiscard]] const std::string& joint() const { return joint_; }

 private:
  TrialRecord p_only_trial(double kp, Trace* trace);
  void hold_others(const Observation& obs, std::vector<double>& effort, bool include_test) const;
  [[noreturn]] void fail(const std::string& why) const;

  Plant& plant_;
  std::uint64_t seed_;
  ExperimentConfig config_;
  std::string joint_;
  double period_ = 0, limit_ = 0;
  std::vector<double> operating_point_;
  Observation obs_;
  std::vector<double> effort_;
};

}  // namespace simtune::pid
