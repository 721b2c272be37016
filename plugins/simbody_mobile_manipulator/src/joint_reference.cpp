#include "joint_reference.hpp"

namespace simtune::mobile_manipulator {

double peak_velocity_factor(MoveShape shape) {
  switch (shape) {
    case MoveShape::kCubic:
      return 1.5;
    case MoveShape::kMinimumJerk:
      return 1.875;
    case MoveShape::kStep:
      return 0.0;
  }
  return 0.0;
}

JointReference::JointReference(double initial, std::vector<JointMove> moves)
    : initial_(initial), moves_(std::move(moves)) {}

void JointReference::at(double t, double& position, double& velocity) const {
  double acceleration = 0;
  at(t, position, velocity, acceleration);
}

void JointReference::at(double t, double& position, double& velocity, double& acceleration) const {
  velocity = 0;
  acceleration = 0;
  if (moves_.empty() || t < moves_.front().start) {
    position = initial_;
    return;
  }
  while (cursor_ + 1 < moves_.size() && t >= moves_[cursor_ + 1].start) ++cursor_;
  while (cursor_ > 0 && t < moves_[cursor_].start) --cursor_;
  const JointMove& m = moves_[cursor_];
  const double u = t - m.start;
  if (m.shape == MoveShape::kStep || u >= m.duration) {
    position = m.to;
    return;
  }
  const double s = u / m.duration;
  const double delta = m.to - m.from;
  double shape = 0, slope = 0, curvature = 0;  // shape(s), d shape / ds, d^2 shape / ds^2
  if (m.shape == MoveShape::kCubic) {
    shape = s * s * (3 - 2 * s);
    slope = 6 * s * (1 - s);
    curvature = 6 - 12 * s;
  } else {
    shape = s * s * s * (10 + s * (-15 + 6 * s));
    slope = 30 * s * s * (1 + s * (-2 + s));
    curvature = 60 * s * (1 + s * (-3 + 2 * s));
  }
  position = m.from + delta * shape;
  velocity = delta * slope / m.duration;
  acceleration = delta * curvature / (m.duration * m.duration);
}

}  // namespace simtune::mobile_manipulator
