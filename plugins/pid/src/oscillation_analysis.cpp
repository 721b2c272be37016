#include "oscillation_analysis.hpp"

#include <algorithm>
#include <cmath>

namespace simtune::pid {

ExtremumDetector::ExtremumDetector(double band, std::size_t capacity) : band_(band) {
  extrema_.reserve(capacity);
}

void ExtremumDetector::reset() {
  extrema_.clear();
  started_ = false;
  direction_ = 0;
  crossing_ = std::numeric_limits<double>::quiet_NaN();
}

void ExtremumDetector::confirm() {
  Extremum e;
  e.maximum = direction_ > 0;
  e.time = cand_time_;
  e.value = cand_value_;
  if (cand_has_next_ && dt_ > 0) {
    // Vertex of the parabola through (-dt, prev), (0, cand), (dt, next).
    const double curvature = cand_prev_ - 2 * cand_value_ + cand_next_;
    if (curvature != 0) {
      const double offset = 0.5 * (cand_prev_ - cand_next_) / curvature;
      if (std::abs(offset) <= 1.0) {
        e.time = cand_time_ + offset * dt_;
        e.value = cand_value_ - 0.25 * (cand_prev_ - cand_next_) * offset;
      }
    }
  }
  e.crossing = crossing_;
  crossing_ = std::numeric_limits<double>::quiet_NaN();
  if (extrema_.size() < extrema_.capacity()) extrema_.push_back(e);
  if (extrema_.size() >= 2) {
    level_ = 0.5 * (extrema_[extrema_.size() - 1].value + extrema_[extrema_.size() - 2].value);
  }
}

void ExtremumDetector::add(double time, double value) {
  if (!started_) {
    started_ = true;
    start_value_ = value;
    last_time_ = time;
    last_value_ = value;
    return;
  }
  dt_ = time - last_time_;
  if (direction_ == 0) {
    // The first clear movement away from the start decides what to look for.
    if (std::abs(value - start_value_) > band_ && value != start_value_) {
      direction_ = value > start_value_ ? 1 : -1;
      cand_time_ = time;
      cand_value_ = value;
      cand_prev_ = last_value_;
      cand_has_next_ = false;
    }
  } else {
    if (extrema_.size() >= 2 && std::isnan(crossing_)) {
      const bool crossed = direction_ > 0 ? last_value_ < level_ && value >= level_
                                          : last_value_ > level_ && value <= level_;
      if (crossed) crossing_ = last_time_ + dt_ * (level_ - last_value_) / (value - last_value_);
    }
    const bool further = direction_ > 0 ? value > cand_value_ : value < cand_value_;
    if (further) {
      cand_prev_ = last_value_;
      cand_time_ = time;
      cand_value_ = value;
      cand_has_next_ = false;
    } else {
      if (!cand_has_next_ && last_time_ == cand_time_) {
        cand_next_ = value;
        cand_has_next_ = true;
      }
      const double back = direction_ > 0 ? cand_value_ - value : value - cand_value_;
      if (back > band_ && (band_ > 0 || back > 0)) {
        confirm();
        direction_ = -direction_;
        cand_prev_ = last_value_;
        cand_time_ = time;
        cand_value_ = value;
        cand_has_next_ = false;
      }
    }
  }
  last_time_ = time;
  last_value_ = value;
}

OscillationEstimate analyse_extrema(const std::vector<Extremum>& extrema, std::size_t skip,
                                    double floor) {
  OscillationEstimate out;
  auto swing = [&](std::size_t k) {
    return 0.5 * std::abs(extrema[k].value - extrema[k - 1].value);
  };
  for (std::size_t k = 1; k < extrema.size(); ++k)
    out.swing_max = std::max(out.swing_max, swing(k));
  // Too few extrema for a fit is no oscillation, whatever their size; enough of them, all below
  // the floor, is an oscillation too small to measure.
  if (extrema.size() < skip + 4) return out;
  if (floor > 0 && out.swing_max < floor) {
    out.below_floor = true;
    return out;
  }
  // Half-swing k spans extrema k-1 and k; the fit takes k in [first, last).
  std::size_t first = skip + 1, last = extrema.size();
  if (floor > 0) {
    while (first < last && swing(first) < floor) ++first;
    std::size_t end = first;
    while (end < last && swing(end) >= floor) ++end;
    last = end;
  }
  if (last < first + 3) {
    // Swings above the floor there were, but too few of them in a row to fit: the oscillation
    // decayed into the floor.
    out.decayed_into_floor = floor > 0 && out.swing_max >= floor;
    return out;
  }
  double sk = 0, sa = 0, skk = 0, ska = 0, st = 0, skt = 0;
  std::size_t n = 0;
  bool constant = true;
  // Times from the level crossings when every fitted half-swing has one, else from the extrema.
  bool crossings = true;
  for (std::size_t k = first; k < last; ++k)
    crossings = crossings && std::isfinite(extrema[k].crossing);
  const double first_swing = swing(first);
  out.swing_min = first_swing;
  for (std::size_t k = first; k < last; ++k) {
    const double s = swing(k);
    if (!(s > 0)) return out;
    constant = constant && s == first_swing;
    out.swing_min = std::min(out.swing_min, s);
    const double x = static_cast<double>(k);
    const double la = std::log(s);
    sk += x;
    sa += la;
    skk += x * x;
    ska += x * la;
    const double t = crossings ? extrema[k].crossing : extrema[k].time;
    st += t;
    skt += x * t;
    ++n;
  }
  const double nn = static_cast<double>(n);
  const double denominator = nn * skk - sk * sk;
  if (denominator <= 0) return out;
  const double growth_per_half = (nn * ska - sk * sa) / denominator;
  const double half_period = (nn * skt - sk * st) / denominator;
  out.oscillating = half_period > 0;
  out.growth_per_period = 2 * growth_per_half;
  out.period = 2 * half_period;
  out.amplitude = swing(last - 1);
  out.used = n;
  out.constant_swings = constant;
  return out;
}

}  // namespace simtune::pid
