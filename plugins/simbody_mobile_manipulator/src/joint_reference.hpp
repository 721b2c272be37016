#pragma once
// The reference each joint must follow: a start value and a list of moves. A move takes the joint
// from wherever its reference is to a target, over a duration, with a shape: `step` (a set-point
// change), `cubic` (3s^2 - 2s^3) or `minimum_jerk` (10s^3 - 15s^4 + 6s^5, zero velocity and
// acceleration at both ends). Between and after moves the reference holds.
#include <vector>

namespace simtune::mobile_manipulator {

enum class MoveShape { kStep, kCubic, kMinimumJerk };

struct JointMove {
  double start = 0;     // [s]
  double duration = 0;  // [s]; 0 for steps
  double from = 0;      // [rad]
  double to = 0;        // [rad]
  MoveShape shape = MoveShape::kMinimumJerk;
};

// Peak |velocity| of a move relative to |to - from| / duration (1.5 cubic, 1.875 minimum jerk).
double peak_velocity_factor(MoveShape shape);

class JointReference {
 public:
  JointReference() = default;
  JointReference(double initial, std::vector<JointMove> moves);

  // Reference position [rad] and velocity [rad/s] at time t. No allocation; O(1) for nearby times.
  void at(double t, double& position, double& velocity) const;
  // The same with the reference acceleration [rad/s^2] (0 for steps and between moves).
  void at(double t, double& position, double& velocity, double& acceleration) const;
  [[nodiscard]] double initial() const { return initial_; }
  [[nodiscard]] const std::vector<JointMove>& moves() const { return moves_; }

 private:
  double initial_ = 0;
  std::vector<JointMove> moves_;  // sorted by start, not overlapping
  mutable std::size_t cursor_ = 0;
};

}  // namespace simtune::mobile_manipulator
