#include "even_samples.hpp"

#include <algorithm>

namespace simtune::objectives {

std::vector<SamplePoint> even_sample_points(const std::vector<double>& time, std::size_t intervals,
                                            SampleReading reading) {
  std::vector<SamplePoint> points(intervals + 1);
  const std::size_t n = time.size();
  const double t0 = time.front();
  const double span = time.back() - t0;
  for (std::size_t k = 0; k <= intervals; ++k) {
    // k == intervals lands exactly on the last sample, whatever the rounding of the division.
    const double t = k == intervals
                         ? time.back()
                         : t0 + span * static_cast<double>(k) / static_cast<double>(intervals);
    const auto above = static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t) -
                                                time.begin());  // first time >= t
    SamplePoint& p = points[k];
    if (above == 0) {
      p.lower = 0;
    } else if (above >= n) {
      p.lower = n - 1;
    } else if (reading == SampleReading::kNearest) {
      p.lower = (t - time[above - 1] <= time[above] - t) ? above - 1 : above;
    } else if (time[above] == t) {
      p.lower = above;
    } else {
      p.lower = above - 1;
      p.weight = (t - time[above - 1]) / (time[above] - time[above - 1]);
    }
  }
  return points;
}

}  // namespace simtune::objectives
