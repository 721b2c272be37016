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

// A number as the experiments' messages print it (6 significant digits).
std::string short_number(double v);

struct ExperimentConfig {
  std::size_t channel = 0;  // plant channel under test
  double bias = 0;          // [effort] operating-point effort of the joint under test
  // The P-only trials start with a set-point step of excitation / Kp (an effort step of
  // `excitation` at t = 0), raised where that is needed to measure the loop rather than the
  // sensor or the friction: to at least kStepPerFloor x `floor` and to an initial effort of at
  // least `min_kick`, and doubled (up to `max_raises` times) while a trial's swings stay below the
  // floor. It never asks more than half the effort left above the bias.
  double excitation = 0;  // [effort]
  double floor = 0;       // [position] smallest swing (half peak-to-peak) a trial may classify
  double min_kick = 0;    // [effort] smallest initial effort of the step (a multiple of breakaway)
  // [effort] a trial at Kp also classifies no swing smaller than friction_floor / Kp: one whose
  // P effort would not overcome the breakaway friction (the joint sticks or creeps there)
  double friction_floor = 0;
  int max_raises = 4;
  std::string floor_source;  // how `floor` was set, for messages ("10 quanta of 5.99e-06")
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
  double step = 0;           // [position] the set-point step this trial started with
  double swing_min = 0;      // [position] smallest swing its growth and period were fitted on
  double swing_max = 0;      // [position] largest swing seen (0: no extrema)
  double floor = 0;          // [position] the measurement floor that applied to this trial
  bool below_floor = false;  // every swing stayed below the measurement floor: not classified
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

// Tu as the period of a sustained oscillation: the periods of the growing trials near `ku` (of
// the same mode as `fallback`, the bracket's period) extrapolated to zero growth; `fallback` when
// fewer than two are there or the extrapolation lands more than 10 % away from it.
double sustained_period(const std::vector<TrialRecord>& trials, double ku, double fallback);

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
  TrialRecord p_only_trial(double kp, double step, Trace* trace);
  TrialRecord raised_trial(double kp, Trace* trace);
  RelayResult relay_with(double relay_amplitude);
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
  std::vector<TrialRecord> below_floor_;  // the attempts of the last raised_trial() below it
};

}  // namespace simtune::pid
