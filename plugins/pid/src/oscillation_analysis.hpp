#pragma once
// Finds the extrema of a sampled oscillation and measures its growth and period.
#include <cstddef>
#include <limits>
#include <vector>

namespace simtune::pid {

struct Extremum {
  double time = 0;  // [s], refined by a parabola through the three samples around it
  double value = 0;
  bool maximum = false;
  // [s] when the signal, on its way to this extremum, crossed the midpoint of the two extrema
  // before it (interpolated between samples); NaN when it did not or there were none. Crossings
  // sit where the signal is steepest, so they time a period far more precisely than the flat
  // extrema do (a third of a sample at 1 kHz moves a 35 ms period by 1 %).
  double crossing = std::numeric_limits<double>::quiet_NaN();
};

// Online detector with a hysteresis band: an extremum is confirmed once the signal has moved back
// by more than `band` (0 = any reversal). Allocation-free after construction (reserve()).
class ExtremumDetector {
 public:
  explicit ExtremumDetector(double band = 0, std::size_t capacity = 256);
  void reset();
  void add(double time, double value);
  [[nodiscard]] const std::vector<Extremum>& extrema() const { return extrema_; }

 private:
  void confirm();
  double band_;
  std::vector<Extremum> extrema_;
  bool started_ = false;
  int direction_ = 0;  // +1 seeking a maximum, -1 seeking a minimum, 0 not yet known
  double start_value_ = 0;
  double last_time_ = 0, last_value_ = 0;
  double dt_ = 0;
  // The candidate extremum and its neighbours.
  double cand_time_ = 0, cand_value_ = 0, cand_prev_ = 0, cand_next_ = 0;
  bool cand_has_next_ = false;
  double level_ = 0;  // midpoint of the last two extrema (valid from the second one on)
  double crossing_ = std::numeric_limits<double>::quiet_NaN();
};

struct OscillationEstimate {
  bool oscillating = false;      // enough extrema to measure
  double growth_per_period = 0;  // ln(amplitude ratio over one period); 0 = sustained
  double period = 0;             // [s]
  double amplitude = 0;          // half peak-to-peak of the last swing
  std::size_t used = 0;          // number of half-swings in the fit
  bool constant_swings = false;  // every fitted swing exactly equal (a quantised limit cycle)
  // With a measurement floor (> 0): only swings at or above it are fitted, from the first one
  // after the skipped extrema to the last before one falls below the floor.
  double swing_min = 0;             // smallest fitted swing (half peak-to-peak)
  double swing_max = 0;             // largest swing of the whole record
  bool below_floor = false;         // enough extrema for a fit, every swing below the floor
  bool decayed_into_floor = false;  // the swings fell below the floor before 3 could be fitted
};

// Least-squares fit over the extrema after the first `skip`: ln|v_k - v_{k-1}| against k gives
// the growth per half period, the extremum times against k give half the period. For x(t) =
// c + a e^{s t} sin(w t + p) both fits are exact: extrema are pi/w apart and the half-swings grow
// by e^{s pi / w}.
// A swing is half the difference of two successive extrema.
OscillationEstimate analyse_extrema(const std::vector<Extremum>& extrema, std::size_t skip,
                                    double floor = 0);

}  // namespace simtune::pid
