#include "pid_law.hpp"

#include <algorithm>
#include <cmath>

namespace simtune::pid_law {

void PidLaw::reset() {
  integral_ = settings_.integral_initial;
  filtered_ = 0;
  previous_input_ = 0;
  first_tick_ = true;
}

double PidLaw::derivative_input(const ChannelSignals& s) const {
  // For a rate source the "input" is already the derivative; for differences it is the signal
  // that gets differenced.
  if (settings_.derivative_source == DerivativeSource::kMeasuredRate)
    return settings_.derivative_on == DerivativeOn::kError ? s.qd_ref - s.qd : -s.qd;
  return settings_.derivative_on == DerivativeOn::kError ? s.q_ref - s.q : -s.q;
}

LawTerms PidLaw::step(const ChannelSignals& signals, double kp, double ki, double kd,
                      double feed_forward) {
  const double h = settings_.period;
  LawTerms t;
  t.error = signals.q_ref - signals.q;

  const double x = derivative_input(signals);
  double raw_rate = 0;
  if (settings_.derivative_source == DerivativeSource::kMeasuredRate) {
    raw_rate = x;
  } else {
    if (first_tick_ && settings_.derivative_kick_free) previous_input_ = x;
    raw_rate = (x - previous_input_) / h;
    previous_input_ = x;
  }
  const double a = settings_.filter_time / (settings_.filter_time + h);
  // With Tf = 0 and a kick-free first tick the filter starts from the raw rate; with a filter it
  // starts from 0 (the filter's state after reset), which is the continuous-time behaviour.
  filtered_ = a * filtered_ + (1.0 - a) * raw_rate;
  first_tick_ = false;

  t.p = kp * t.error;
  t.i = integral_;
  t.d = kd * filtered_;
  t.feed_forward = settings_.feed_forward_constant +
                   settings_.feed_forward_velocity * signals.qd_ref + feed_forward;
  t.unsaturated = t.p + t.i + t.d + t.feed_forward;
  const double limit = settings_.output_limit;
  t.u = std::clamp(t.unsaturated, -limit, limit);

  if (ki == 0.0) {
    // No integral action: keep the term where it is (back-calculation would otherwise wind an
    // integrator that has no gain into the output).
  } else {
    double increment = h * ki * t.error;
    switch (settings_.anti_windup) {
      case AntiWindup::kNone:
        break;
      case AntiWindup::kClamping: {
        const bool high = t.unsaturated > limit && increment > 0;
        const bool low = t.unsaturated < -limit && increment < 0;
        if (high || low) increment = 0;
        break;
      }
      case AntiWindup::kBackCalculation:
        increment += std::min(h / settings_.tracking_time, 1.0) * (t.u - t.unsaturated);
        break;
    }
    integral_ =
        std::clamp(integral_ + increment, -settings_.integral_limit, settings_.integral_limit);
  }
  return t;
}

}  // namespace simtune::pid_law
