#pragma once
// The prescribed planar motion of the mobile base: a unicycle that alternates straight-line phases
// (accelerate, cruise, stop) at a constant heading with turns on the spot. Every segment's
// acceleration is a trapezoid: it ramps linearly from zero to the segment's level in `ramp`
// seconds, holds, and ramps back to zero before the segment ends. Acceleration is therefore
// continuous (jerk-limited) and zero at every segment boundary, so integrator stages never straddle
// an acceleration step (each stage would pick one side of it), and position, velocity and
// acceleration have closed forms at any time.
#include <vector>

namespace simtune::mobile_manipulator {

struct PlanarPose {
  double x = 0, y = 0, yaw = 0;  // [m], [m], [rad]
};

// One constant-level piece of the profile. A turn is two pieces (speed up, slow down).
struct BasePiece {
  double start = 0;         // [s]
  double duration = 0;      // [s]; >= 2 * ramp
  double ramp = 0;          // [s]
  double linear_level = 0;  // [m/s^2] along the heading
  double yaw_level = 0;     // [rad/s^2]
  // State at the piece's start.
  double distance0 = 0, speed0 = 0;  // along the heading [m], [m/s]
  double yaw0 = 0, yaw_rate0 = 0;    // [rad], [rad/s]
  double x0 = 0, y0 = 0;             // [m]
};

struct BaseKinematics {
  PlanarPose pose;
  double vx = 0, vy = 0, yaw_rate = 0;          // world frame [m/s], [rad/s]
  double ax = 0, ay = 0, yaw_acceleration = 0;  // world frame [m/s^2], [rad/s^2]
};

class BaseTrajectory {
 public:
  BaseTrajectory() = default;
  BaseTrajectory(PlanarPose start, std::vector<BasePiece> pieces);

  // Kinematics at time t (t < 0 gives the start; after the last piece the base keeps its final
  // speed). Does not allocate; remembers the last piece found, so nearby times are O(1).
  [[nodiscard]] BaseKinematics at(double t) const;

  [[nodiscard]] const std::vector<BasePiece>& pieces() const { return pieces_; }
  [[nodiscard]] const PlanarPose& start() const { return start_; }

 private:
  PlanarPose start_;
  std::vector<BasePiece> pieces_;
  mutable std::size_t cursor_ = 0;
};

// Displacement, velocity change and acceleration of a trapezoidal acceleration pulse of `level`,
// `ramp` seconds of linear rise and fall and total `duration`, `u` seconds after its start
// (0 <= u <= duration). The caller adds v0 * u.
struct PulseValue {
  double displacement = 0, velocity = 0, acceleration = 0;
};
PulseValue trapezoid_pulse(double level, double ramp, double duration, double u);

}  // namespace simtune::mobile_manipulator
