#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "simtune/error.hpp"
#include "simtune/input_reader.hpp"

namespace simtune::mobile_manipulator {
namespace {

// The core's diagnosing reader (simtune/input_reader.hpp): every problem of the file is collected
// with its line, column and key path and thrown together at the end.
using Node = simtune::InputNode;

std::string join(const std::vector<std::string>& words) { return InputReader::joined(words); }
std::string format_number(double v) { return InputReader::number_text(v); }

NumberRange within(double lower, double upper, std::string unit = "") {
  return NumberRange{lower, upper, std::move(unit)};
}

MotionLimits read_limits(InputReader& r, const Node& node) {
  MotionLimits l;
  if (node.missing()) return l;
  if (!r.expect_map(node, "the motion limits")) return l;
  r.only_keys(node, {"base_speed", "base_acceleration", "base_jerk", "yaw_rate", "yaw_acceleration",
                     "yaw_jerk"});
  l.base_speed =
      r.number(node, "base_speed", kOptional, within(0, 100, "m/s")).value_or(l.base_speed);
  l.base_acceleration = r.number(node, "base_acceleration", kOptional, within(0, 50, "m/s^2"))
                            .value_or(l.base_acceleration);
  l.base_jerk =
      r.number(node, "base_jerk", kOptional, within(0, 1e5, "m/s^3")).value_or(l.base_jerk);
  l.yaw_rate = r.number(node, "yaw_rate", kOptional, within(0, 20, "rad/s")).value_or(l.yaw_rate);
  l.yaw_acceleration = r.number(node, "yaw_acceleration", kOptional, within(0, 100, "rad/s^2"))
                           .value_or(l.yaw_acceleration);
  l.yaw_jerk =
      r.number(node, "yaw_jerk", kOptional, within(0, 1e5, "rad/s^3")).value_or(l.yaw_jerk);
  return l;
}

void add_piece(std::vector<BasePiece>& pieces, BasePiece piece) {
  // Fill the piece's start state from the end of the previous one.
  if (!pieces.empty()) {
    const BasePiece& p = pieces.back();
    const PulseValue lin = trapezoid_pulse(p.linear_level, p.ramp, p.duration, p.duration);
    const PulseValue rot = trapezoid_pulse(p.yaw_level, p.ramp, p.duration, p.duration);
    const double distance = p.speed0 * p.duration + lin.displacement;
    piece.speed0 = p.speed0 + lin.velocity;
    piece.distance0 = p.distance0 + distance;
    piece.yaw_rate0 = p.yaw_rate0 + rot.velocity;
    piece.yaw0 = p.yaw0 + p.yaw_rate0 * p.duration + rot.displacement;
    piece.x0 = p.x0 + distance * std::cos(p.yaw0);
    piece.y0 = p.y0 + distance * std::sin(p.yaw0);
    // Snap round-off: a speed within 1e-12 of zero is zero (stops and turns end at rest).
    if (std::abs(piece.speed0) < 1e-12) piece.speed0 = 0;
    if (std::abs(piece.yaw_rate0) < 1e-12) piece.yaw_rate0 = 0;
  }
  pieces.push_back(piece);
}

BaseTrajectory read_base(InputReader& r, const Node& node, const MotionLimits& limits,
                         double duration, std::vector<PlantEvent>& events) {
  PlanarPose start;
  if (node.missing()) return BaseTrajectory(start, std::vector<BasePiece>{});
  if (!r.expect_map(node, "the base's motion"))
    return BaseTrajectory(start, std::vector<BasePiece>{});
  r.only_keys(node, {"start", "ramp", "segments"});
  if (const Node s = node["start"]; !s.missing() && r.expect_map(s, "the base's start pose")) {
    r.only_keys(s, {"x", "y", "yaw"});
    start.x = r.number(s, "x", kOptional).value_or(0.0);
    start.y = r.number(s, "y", kOptional).value_or(0.0);
    start.yaw = r.number(s, "yaw", kOptional).value_or(0.0);
  }
  const double ramp = r.number(node, "ramp", kOptional, within(0.0, 1.0, "s")).value_or(0.01);
  std::vector<BasePiece> pieces;
  BasePiece first;
  first.x0 = start.x;
  first.y0 = start.y;
  first.yaw0 = start.yaw;
  double t = 0;
  auto state_speed = [&]() {
    if (pieces.empty()) return 0.0;
    const BasePiece& p = pieces.back();
    return p.speed0 + trapezoid_pulse(p.linear_level, p.ramp, p.duration, p.duration).velocity;
  };
  auto push = [&](BasePiece piece) {
    if (pieces.empty()) {
      piece.x0 = first.x0;
      piece.y0 = first.y0;
      piece.yaw0 = first.yaw0;
    }
    add_piece(pieces, piece);
  };

  const Node segments = node["segments"];
  const std::vector<std::string> types = {"hold", "accelerate", "cruise", "stop", "turn"};
  for (const Node& seg : r.list(segments, "a list of segments")) {
    if (!r.expect_map(seg, "a segment {type, duration, ...}")) continue;
    r.only_keys(seg, {"type", "duration", "acceleration", "angle", "event"});
    const std::optional<std::string> kind = r.choice(seg, "type", kRequired, types, "segment type");
    const std::optional<double> given = r.number(seg, "duration", kRequired, within(0.0, 1e6, "s"));
    if (!given) {
      // Missing or refused (its error says so): the segments' total is unknown from here on, and
      // no later message may quote a time computed from a stand-in value.
      t = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const double length = *given;
    if (!kind) {
      t += length;
      continue;
    }
    const std::string& type = *kind;
    if (length < 2 * ramp) {
      r.error(seg["duration"], "duration " + format_number(length) +
                                   " s is shorter than two ramps (2 x " + format_number(ramp) +
                                   " s)");
      t += length;
      continue;
    }
    const bool wants_acceleration = type == "accelerate";
    const bool wants_angle = type == "turn";
    if (!wants_acceleration && !seg["acceleration"].missing()) {
      r.error(seg["acceleration"],
              "'acceleration' belongs to segments of type accelerate, not " + type);
    }
    if (!wants_angle && !seg["angle"].missing()) {
      r.error(seg["angle"], "'angle' belongs to segments of type turn, not " + type);
    }
    const double speed = state_speed();
    const bool at_rest = std::abs(speed) < 1e-9;
    std::string label = r.text(seg, "event", kOptional).value_or("");

    BasePiece piece;
    piece.start = t;
    piece.duration = length;
    piece.ramp = ramp;
    if (type == "hold" || type == "turn") {
      if (!at_rest) {
        r.error(seg["type"], "a " + type + " segment needs the base at rest, but it moves at " +
                                 format_number(speed) + " m/s; put a stop segment before it");
      }
    }
    if (type == "accelerate") {
      piece.linear_level = r.number(seg, "acceleration", kRequired).value_or(0.0);
      if (label.empty() && at_rest) label = "base_start";
    } else if (type == "stop") {
      piece.linear_level = -speed / (length - ramp);  // reaches exactly zero at the end
      if (label.empty()) label = "base_stop";
    } else if (type == "turn" && label.empty()) {
      label = "turn_start";
    }
    if (type == "accelerate" || type == "stop") {
      const double a = std::abs(piece.linear_level);
      const double end_speed = speed + piece.linear_level * (length - ramp);
      if (a > limits.base_acceleration) {
        r.error(seg[type == "stop" ? "duration" : "acceleration"],
                "base acceleration " + format_number(a) +
                    " m/s^2 exceeds limits.base_acceleration " +
                    format_number(limits.base_acceleration) + " m/s^2");
      }
      if (ramp > 0 && a / ramp > limits.base_jerk) {
        r.error(seg["type"], seg.path(),
                "base jerk " + format_number(a / ramp) +
                    " m/s^3 (acceleration / base.ramp) "
                    "exceeds limits.base_jerk " +
                    format_number(limits.base_jerk) + " m/s^3");
      }
      if (std::abs(end_speed) > limits.base_speed + 1e-12) {
        r.error(seg["duration"], "base speed reaches " + format_number(end_speed) +
                                     " m/s, beyond limits.base_speed " +
                                     format_number(limits.base_speed) + " m/s");
      }
    }
    if (!label.empty()) events.push_back({t, label});

    if (type == "turn") {
      const double angle =
          r.number(seg, "angle", kRequired, within(-2 * M_PI, 2 * M_PI, "rad")).value_or(0.0);
      const double half = 0.5 * length;
      if (half < 2 * ramp) {
        r.error(seg["duration"],
                "a turn needs at least four ramps (" + format_number(4 * ramp) + " s)");
        t += length;
        continue;
      }
      // Two trapezoids (speed up, slow down): angle = alpha * (half - ramp) * half.
      const double alpha = angle / ((half - ramp) * half);
      const double peak_rate = std::abs(alpha) * (half - ramp);
      if (std::abs(alpha) > limits.yaw_acceleration) {
        r.error(seg["duration"], "yaw acceleration " + format_number(std::abs(alpha)) +
                                     " rad/s^2 exceeds limits.yaw_acceleration " +
                                     format_number(limits.yaw_acceleration) +
                                     " rad/s^2; make the turn longer");
      }
      if (peak_rate > limits.yaw_rate) {
        r.error(seg["duration"],
                "yaw rate reaches " + format_number(peak_rate) + " rad/s, beyond limits.yaw_rate " +
                    format_number(limits.yaw_rate) + " rad/s; make the turn longer");
      }
      if (ramp > 0 && std::abs(alpha) / ramp > limits.yaw_jerk) {
        r.error(seg["type"], seg.path(),
                "yaw jerk " + format_number(std::abs(alpha) / ramp) +
                    " rad/s^3 exceeds limits.yaw_jerk " + format_number(limits.yaw_jerk));
      }
      BasePiece speed_up = piece, slow_down = piece;
      speed_up.duration = half;
      speed_up.yaw_level = alpha;
      slow_down.start = t + half;
      slow_down.duration = half;
      slow_down.yaw_level = -alpha;
      push(speed_up);
      push(slow_down);
      events.push_back({t + length, "turn_end"});
    } else {
      push(piece);
      if (type == "stop") events.push_back({t + length, "base_stopped"});
    }
    t += length;
  }
  if (t > duration + 1e-9) {
    r.error(segments, "the segments last " + format_number(t) +
                          " s, longer than the scenario's duration " + format_number(duration) +
                          " s");
  }
  return BaseTrajectory(start, std::move(pieces));
}

std::vector<JointReference> read_joints(InputReader& r, const Node& node,
                                        const std::vector<ChannelInfo>& channels, double duration,
                                        std::vector<double>& initial,
                                        std::vector<PlantEvent>& events) {
  const std::size_t n = channels.size();
  initial.assign(n, 0.0);
  std::vector<std::vector<JointMove>> moves(n);
  std::vector<std::string> names;
  for (const auto& c : channels) names.push_back(c.name);
  auto channel_index = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < n; ++i) {
      if (names[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  auto check_position = [&](const Node& at, int c, double v) {
    if (v < channels[c].position_min || v > channels[c].position_max) {
      r.error(at, "position " + format_number(v) + " rad is outside the joint's limits [" +
                      format_number(channels[c].position_min) + ", " +
                      format_number(channels[c].position_max) + "] rad");
    }
  };

  if (node.missing() || !r.expect_map(node, "the joints' references {initial, moves}")) {
    std::vector<JointReference> out;
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(0.0, std::vector<JointMove>{});
    return out;
  }
  r.only_keys(node, {"initial", "moves"});
  if (const Node init = node["initial"];
      !init.missing() && r.expect_map(init, "the joints' initial positions [rad]")) {
    r.only_keys(init, names);
    for (std::size_t i = 0; i < n; ++i) {
      if (const auto v = r.number(init, names[i], kOptional)) {
        initial[i] = *v;
        check_position(init[names[i]], static_cast<int>(i), initial[i]);
      }
    }
  }
  std::vector<double> current = initial;
  std::vector<double> busy_until(n, -1e300);
  double last_time = -1e300;
  const std::vector<std::string> shapes = {"step", "cubic", "minimum_jerk"};
  for (const Node& m : r.list(node["moves"], "a list of moves")) {
    if (!r.expect_map(m, "a move {time, duration, shape, target, event}")) continue;
    r.only_keys(m, {"time", "duration", "shape", "target", "event"});
    const double time = r.number(m, "time", kRequired, within(0.0, 1e6, "s")).value_or(0.0);
    if (time < last_time) {
      r.error(m["time"], "times must not decrease: " + format_number(time) + " s comes after " +
                             format_number(last_time) + " s");
    }
    last_time = std::max(last_time, time);
    const std::string shape_name =
        r.choice(m, "shape", kOptional, shapes, "shape").value_or("minimum_jerk");
    const MoveShape shape = shape_name == "step"    ? MoveShape::kStep
                            : shape_name == "cubic" ? MoveShape::kCubic
                                                    : MoveShape::kMinimumJerk;
    const std::optional<double> given = r.number(m, "duration", kOptional, within(0.0, 1e6, "s"));
    // A duration given but refused (out of range, not a number) has its own error; the checks
    // below would quote a stand-in value.
    const bool refused = !given && !m["duration"].missing();
    const double length = given.value_or(shape == MoveShape::kStep ? 0.0 : -1.0);
    if (!refused && shape != MoveShape::kStep && !(length > 0)) {
      const Node at = m["duration"].missing() ? m : m["duration"];
      r.error(at, m["duration"].path(), "a " + shape_name + " move needs a duration > 0 s");
    }
    if (!refused && shape == MoveShape::kStep && length != 0) {
      r.error(m["duration"],
              "a step move has no duration (found " + format_number(length) + " s); omit it");
    }
    if (!refused && time + length > duration + 1e-9) {
      r.error(m["time"], "the move ends at " + format_number(time + length) +
                             " s, after the scenario's end (duration " + format_number(duration) +
                             " s); no episode would reach it");
    }
    const std::string label = r.text(m, "event", kOptional).value_or("");
    if (!label.empty()) events.push_back({time, label});
    const Node target = m["target"];
    if (!target.is_map() || target.size() == 0) {
      r.error(target.missing() ? m : target, target.path(),
              "expected a map of joint names to target positions [rad]; joints: " + join(names));
      continue;
    }
    for (const Node::Entry& e : target.entries()) {
      if (e.key.empty()) {
        r.error(e.key_node, "expected a joint name, found " + e.key_node.shown());
        continue;
      }
      const int c = channel_index(e.key);
      if (c < 0) {
        r.error(e.key_node, "unknown joint '" + e.key + "'; joints: " + join(names));
        continue;
      }
      const double to = r.number_at(e.value).value_or(0.0);
      check_position(e.value, c, to);
      if (time < busy_until[c] - 1e-12) {
        r.error(m["time"], m["time"].path(),
                "joint '" + e.key + "' is still moving until " + format_number(busy_until[c]) +
                    " s; moves of one joint must not overlap");
      }
      const double effective = shape == MoveShape::kStep ? 0.0 : std::max(length, 1e-300);
      if (shape != MoveShape::kStep && length > 0) {
        const double peak = peak_velocity_factor(shape) * std::abs(to - current[c]) / effective;
        if (peak > channels[c].velocity_limit) {
          r.error(e.value, "the move needs a peak speed of " + format_number(peak) +
                               " rad/s, beyond the joint's velocity limit " +
                               format_number(channels[c].velocity_limit) +
                               " rad/s; make it longer");
        }
      }
      moves[c].push_back({time, effective, current[c], to, shape});
      current[c] = to;
      busy_until[c] = time + effective;
    }
  }
  std::vector<JointReference> out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(initial[i], std::move(moves[i]));
  return out;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<ChannelInfo>& channels) {
  // The core's input reading: a regular file under the size limit, read once; duplicate keys
  // and deep nesting are errors with their lines.
  InputReader r("scenario");
  const Node root = r.load(path);
  Scenario s;
  s.file = path;
  if (!r.expect_map(root, "a scenario {scenario_version, name, duration, ...}"))
    r.throw_if_problems();
  r.only_keys(root, {"scenario_version", "name", "description", "duration", "limits", "payload",
                     "base", "joints", "events"});
  if (const auto version = r.number(root, "scenario_version", kRequired);
      version && *version != 1.0) {
    r.error(root["scenario_version"],
            "unsupported scenario_version " + format_number(*version) + "; allowed: 1");
  }
  s.name = r.text(root, "name", kRequired).value_or("");
  s.description = r.text(root, "description", kOptional).value_or("");
  // NaN when missing or refused: its own error says why, and every check against the duration
  // (segments, moves, events) is skipped rather than made against a stand-in 0 s.
  s.duration = r.number(root, "duration", kRequired, within(1e-3, 1e6, "s"))
                   .value_or(std::numeric_limits<double>::quiet_NaN());
  s.limits = read_limits(r, root["limits"]);
  if (const Node p = root["payload"];
      !p.missing() && r.expect_map(p, "the payload {mass, com, size}")) {
    r.only_keys(p, {"mass", "com", "size"});
    s.payload.mass = r.number(p, "mass", kOptional, within(0.0, 50.0, "kg"));
    auto triple = [&](const char* key) -> std::optional<std::array<double, 3>> {
      if (p[key].missing()) return std::nullopt;
      const auto v = r.numbers(p[key], 3);
      if (!v) return std::nullopt;
      return std::array<double, 3>{(*v)[0], (*v)[1], (*v)[2]};
    };
    s.payload.com = triple("com");
    s.payload.size = triple("size");
  }
  s.base = read_base(r, root["base"], s.limits, s.duration, s.events);
  s.joints = read_joints(r, root["joints"], channels, s.duration, s.initial_pose, s.events);
  for (const Node& ev : r.list(root["events"], "a list of {time, label}")) {
    if (!r.expect_map(ev, "an event {time, label}")) continue;
    r.only_keys(ev, {"time", "label"});
    const double end = std::isfinite(s.duration) ? s.duration : 1e6;
    const double time = r.number(ev, "time", kRequired, within(0.0, end, "s")).value_or(0.0);
    s.events.push_back({time, r.text(ev, "label", kRequired).value_or("")});
  }
  r.throw_if_problems();
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const PlantEvent& a, const PlantEvent& b) { return a.time < b.time; });
  return s;
}

}  // namespace simtune::mobile_manipulator
