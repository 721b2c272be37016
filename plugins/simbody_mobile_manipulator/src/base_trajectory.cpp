#include "base_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace simtune::mobile_manipulator {

PulseValue trapezoid_pulse(double level, double ramp, double duration, double u) {
  PulseValue out;
  if (level == 0.0) return out;
  u = std::clamp(u, 0.0, duration);
  if (ramp <= 0.0) {
    out = {0.5 * level * u * u, level * u, level};
    return out;
  }
  const double plateau_end = duration - ramp;
  if (u <= ramp) {  // rising ramp: a = level * u / ramp
    out.acceleration = level * u / ramp;
    out.velocity = level * u * u / (2 * ramp);
    out.displacement = level * u * u * u / (6 * ramp);
  } else if (u <= plateau_end) {
    out.acceleration = level;
    out.velocity = level * (u - 0.5 * ramp);
    out.displacement = level * (0.5 * u * u - 0.5 * ramp * u + ramp * ramp / 6);
  } else {  // falling ramp, r seconds into it
    const double r = u - plateau_end;
    const double v1 = level * (plateau_end - 0.5 * ramp);
    const double p1 =
        level * (0.5 * plateau_end * plateau_end - 0.5 * ramp * plateau_end + ramp * ramp / 6);
    out.acceleration = level * (1 - r / ramp);
    out.velocity = v1 + level * (r - r * r / (2 * ramp));
    out.displacement = p1 + v1 * r + level * (0.5 * r * r - r * r * r / (6 * ramp));
  }
  return out;
}

BaseTrajectory::BaseTrajectory(PlanarPose start, std::vector<BasePiece> pieces)
    : start_(start), pieces_(std::move(pieces)) {}

BaseKinematics BaseTrajectory::at(double t) const {
  BaseKinematics k;
  if (pieces_.empty() || t <= pieces_.front().start) {
    k.pose = pieces_.empty()
                 ? start_
                 : PlanarPose{pieces_.front().x0, pieces_.front().y0, pieces_.front().yaw0};
    if (!pieces_.empty()) {
      const double heading = pieces_.front().yaw0;
      k.vx = pieces_.front().speed0 * std::cos(heading);
      k.vy = pieces_.front().speed0 * std::sin(heading);
    }
    return k;
  }
  // Move the cursor to the piece containing t (pieces are contiguous and sorted).
  while (cursor_ + 1 < pieces_.size() && t >= pieces_[cursor_ + 1].start) ++cursor_;
  while (cursor_ > 0 && t < pieces_[cursor_].start) --cursor_;
  const BasePiece& p = pieces_[cursor_];
  const double u = t - p.start;
  const double inside = std::min(u, p.duration);
  const double beyond = u - inside;  // > 0 only after the last piece: constant speeds

  const PulseValue lin = trapezoid_pulse(p.linear_level, p.ramp, p.duration, inside);
  const PulseValue rot = trapezoid_pulse(p.yaw_level, p.ramp, p.duration, inside);
  const double speed = p.speed0 + lin.velocity;
  const double distance = p.speed0 * inside + lin.displacement + speed * beyond;
  const double yaw_rate = p.yaw_rate0 + rot.velocity;
  const double yaw = p.yaw0 + p.yaw_rate0 * inside + rot.displacement + yaw_rate * beyond;
  const double accel = beyond > 0 ? 0.0 : lin.acceleration;

  // Straight phases keep the heading of the piece's start (turns happen at rest).
  const double c = std::cos(p.yaw0), s = std::sin(p.yaw0);
  k.pose = {p.x0 + distance * c, p.y0 + distance * s, yaw};
  k.vx = speed * c;
  k.vy = speed * s;
  k.ax = accel * c;
  k.ay = accel * s;
  k.yaw_rate = yaw_rate;
  k.yaw_acceleration = beyond > 0 ? 0.0 : rot.acceleration;
  return k;
}

}  // namespace simtune::mobile_manipulator
