#pragma once
// The discrete-time PID law shared by the `pid` and `nonlinear_pid` controllers: one channel's
// filtered derivative, integral with limits and anti-windup, feed-forward and output saturation.
// The gains are passed at every tick so that a gain-scheduled law (nonlinear_pid) reuses the same
// state handling; the state itself (integral term, filtered derivative) does not depend on them.
//
// Discretisation (period h, tick k), after Astrom & Hagglund, "Advanced PID Control", ch. 13:
//   e_k      = r_k - y_k
//   x_k      = e_k (derivative on error) or -y_k (on measurement); or the measured rates
//   f_k      = a f_{k-1} + (1 - a) (x_k - x_{k-1}) / h,  a = Tf / (Tf + h)  (backward Euler of
//              Tf f' + f = x'; Tf = 0 is the plain backward difference)
//   P = kp e_k,  D = kd f_k,  I = I_k (the integral *term*, in effort units)
//   v = P + I + D + feed-forward,  u = sat(v)
//   I_{k+1} = I_k + h ki e_k                     (none)
//           = I_k + h ki e_k unless saturated and e_k pushes further (clamping)
//           = I_k + h ki e_k + min(h / Tt, 1) (u - v)  (back-calculation)
//   and I_{k+1} is limited to [-integral_limit, integral_limit].
#include <limits>

namespace simtune::pid_law {

enum class DerivativeOn { kError, kMeasurement };
enum class DerivativeSource { kDifference, kMeasuredRate };
enum class AntiWindup { kNone, kClamping, kBackCalculation };

// Per-channel settings that do not change during an episode.
struct LawSettings {
  double period = 1e-3;    // [s] control period h
  double filter_time = 0;  // [s] Tf of the derivative filter; 0 = no filter
  DerivativeOn derivative_on = DerivativeOn::kError;
  DerivativeSource derivative_source = DerivativeSource::kDifference;
  AntiWindup anti_windup = AntiWindup::kNone;
  double tracking_time = 0;  // [s] Tt for back-calculation (> 0 when used)
  double integral_limit = std::numeric_limits<double>::infinity();  // on the I term [effort]
  double output_limit = std::numeric_limits<double>::infinity();    // symmetric [effort]
  double feed_forward_constant = 0;                                 // [effort] added to the output
  double feed_forward_velocity = 0;  // [effort*s/position] times the reference rate
  double integral_initial = 0;       // [effort] the I term after reset()
  bool derivative_kick_free = true;  // first tick after reset: x_{-1} = x_0 (no spike)
};

// What one channel sees at one tick.
struct ChannelSignals {
  double q = 0;       // measured position
  double qd = 0;      // measured rate
  double q_ref = 0;   // reference
  double qd_ref = 0;  // reference rate
};

// The contributions of one tick (for telemetry) and the output.
struct LawTerms {
  double error = 0;
  double p = 0;
  double i = 0;
  double d = 0;
  double feed_forward = 0;
  double unsaturated = 0;
  double u = 0;
};

class PidLaw {
 public:
  PidLaw() = default;
  explicit PidLaw(const LawSettings& settings) : settings_(settings) { reset(); }

  void reset();
  // Advances one tick with the gains given for this tick. Allocation-free. `feed_forward` [effort]
  // is added to the settings' feed-forward before saturation (a model's torque that changes every
  // tick: gravity_compensated_pid's g(q)), so saturation and anti-windup see the whole output.
  LawTerms step(const ChannelSignals& signals, double kp, double ki, double kd,
                double feed_forward = 0.0);

  [[nodiscard]] const LawSettings& settings() const { return settings_; }
  [[nodiscard]] double integral() const { return integral_; }
  [[nodiscard]] double filtered_derivative() const { return filtered_; }

 private:
  [[nodiscard]] double derivative_input(const ChannelSignals& s) const;

  LawSettings settings_;
  double integral_ = 0;
  double filtered_ = 0;
  double previous_input_ = 0;
  bool first_tick_ = true;
};

}  // namespace simtune::pid_law
