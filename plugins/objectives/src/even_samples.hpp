#pragma once
// Points evenly spaced in time over a recorded trace, read from its (possibly non-uniform) time
// vector either at the nearest recorded sample or by linear interpolation between samples.
#include <cstddef>
#include <vector>

namespace simtune::objectives {

enum class SampleReading : unsigned char { kNearest, kLinear };

// A value at the point is x[lower] + weight * (x[lower + 1] - x[lower]); weight is 0 for kNearest.
struct SamplePoint {
  std::size_t lower = 0;
  double weight = 0;
  [[nodiscard]] double read(const std::vector<double>& x) const {
    return weight == 0 ? x[lower] : x[lower] + weight * (x[lower + 1] - x[lower]);
  }
};

// intervals + 1 points at t_k = t_0 + k (t_end - t_0) / intervals, k = 0..intervals, so the first
// and the last recorded samples are always included. Nearest ties go to the earlier sample.
// `time` must be non-empty and non-decreasing; intervals >= 1.
std::vector<SamplePoint> even_sample_points(const std::vector<double>& time, std::size_t intervals,
                                            SampleReading reading);

}  // namespace simtune::objectives
