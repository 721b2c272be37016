#include "scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "simtune/error.hpp"
#include "simtune/input.hpp"

namespace simtune::mobile_manipulator {
namespace {

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Collects every problem of one file; each accessor returns a usable value even after an error so
// that checking continues and all problems are reported together.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void error(const YAML::Node& node, const std::string& key, const std::string& message) {
    SourceMark mark{file_, 0, 0};
    if (node.IsDefined() && node.Mark().line >= 0) {
      mark.line = node.Mark().line + 1;
      mark.column = node.Mark().column + 1;
    }
    problems_.push_back({mark, key, message});
  }

  // Reports keys of `map` that are not in `allowed`.
  void only_keys(const YAML::Node& map, const std::string& path,
                 const std::vector<std::string>& allowed) {
    if (!map.IsDefined() || !map.IsMap()) {
      error(map, path, "expected a map with keys " + join(allowed));
      return;
    }
    for (const auto& kv : map) {
      // A key that is itself a list or a map (`{a: 1}: 2`) has no name (found by tests/fuzz).
      if (!kv.first.IsScalar()) {
        error(kv.first, path, "expected a key name, found " + scalar_text(kv.first));
        continue;
      }
      const auto key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        error(kv.first, path.empty() ? key : path + "." + key,
              "unknown key '" + key + "'; allowed: " + join(allowed));
      }
    }
  }

  double number(const YAML::Node& map, const std::string& key, const std::string& path,
                std::optional<double> fallback, double lo = -1e300, double hi = 1e300) {
    const std::string full = path.empty() ? key : path + "." + key;
    const YAML::Node node =
        map.IsDefined() && map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
    if (!node.IsDefined()) {
      if (!fallback) error(map, full, "required key '" + key + "' is missing (a number)");
      return fallback.value_or(0.0);
    }
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      error(node, full, "expected a number, found '" + scalar_text(node) + "'");
      return fallback.value_or(0.0);
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      error(node, full,
            "value " + format_number(v) + " is outside the allowed range [" + format_number(lo) +
                ", " + format_number(hi) + "]");
    }
    return v;
  }

  std::string text(const YAML::Node& map, const std::string& key, const std::string& path,
                   std::optional<std::string> fallback) {
    const std::string full = path.empty() ? key : path + "." + key;
    const YAML::Node node =
        map.IsDefined() && map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
    if (!node.IsDefined()) {
      if (!fallback) error(map, full, "required key '" + key + "' is missing (a string)");
      return fallback.value_or("");
    }
    if (!node.IsScalar()) {
      error(node, full, "expected a string");
      return fallback.value_or("");
    }
    return node.as<std::string>();
  }

  std::optional<std::array<double, 3>> triple(const YAML::Node& map, const std::string& key,
                                              const std::string& path) {
    const YAML::Node node = map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
    if (!node.IsDefined()) return std::nullopt;
    const std::string full = path + "." + key;
    if (!node.IsSequence() || node.size() != 3) {
      error(node, full, "expected a list of 3 numbers [x, y, z]");
      return std::nullopt;
    }
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        out[i] = node[i].as<double>();
      } catch (const YAML::Exception&) {
        error(node[i], full + "[" + std::to_string(i) + "]",
              "expected a number, found '" + scalar_text(node[i]) + "'");
      }
    }
    return out;
  }

  static std::string scalar_text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a map";
    return "nothing";
  }

  [[nodiscard]] const std::vector<Diagnostic>& problems() const { return problems_; }
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<Diagnostic> problems_;
};

MotionLimits read_limits(Reader& r, const YAML::Node& node) {
  MotionLimits l;
  if (!node.IsDefined()) return l;
  r.only_keys(
      node, "limits",
      {"base_speed", "base_acceleration", "base_jerk", "yaw_rate", "yaw_acceleration", "yaw_jerk"});
  l.base_speed = r.number(node, "base_speed", "limits", l.base_speed, 0, 100);
  l.base_acceleration = r.number(node, "base_acceleration", "limits", l.base_acceleration, 0, 50);
  l.base_jerk = r.number(node, "base_jerk", "limits", l.base_jerk, 0, 1e5);
  l.yaw_rate = r.number(node, "yaw_rate", "limits", l.yaw_rate, 0, 20);
  l.yaw_acceleration = r.number(node, "yaw_acceleration", "limits", l.yaw_acceleration, 0, 100);
  l.yaw_jerk = r.number(node, "yaw_jerk", "limits", l.yaw_jerk, 0, 1e5);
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

BaseTrajectory read_base(Reader& r, const YAML::Node& node, const MotionLimits& limits,
                         double duration, std::vector<PlantEvent>& events) {
  PlanarPose start;
  if (!node.IsDefined()) return BaseTrajectory(start, std::vector<BasePiece>{});
  r.only_keys(node, "base", {"start", "ramp", "segments"});
  // Indexing a scalar or a list throws YAML::BadSubscript (found by tests/fuzz); only_keys has
  // reported it.
  if (!node.IsMap()) return BaseTrajectory(start, std::vector<BasePiece>{});
  if (const YAML::Node s = node["start"]; s.IsDefined()) {
    r.only_keys(s, "base.start", {"x", "y", "yaw"});
    start.x = r.number(s, "x", "base.start", 0.0);
    start.y = r.number(s, "y", "base.start", 0.0);
    start.yaw = r.number(s, "yaw", "base.start", 0.0);
  }
  const double ramp = r.number(node, "ramp", "base", 0.01, 0.0, 1.0);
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

  const YAML::Node segments = node["segments"];
  if (!segments.IsDefined()) return BaseTrajectory(start, std::vector<BasePiece>{});
  if (!segments.IsSequence()) {
    r.error(segments, "base.segments", "expected a list of segments");
    return BaseTrajectory(start, std::vector<BasePiece>{});
  }
  const std::vector<std::string> types = {"hold", "accelerate", "cruise", "stop", "turn"};
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const YAML::Node seg = segments[i];
    const std::string path = "base.segments[" + std::to_string(i) + "]";
    r.only_keys(seg, path, {"type", "duration", "acceleration", "angle", "event"});
    if (!seg.IsMap()) continue;
    const std::string type = r.text(seg, "type", path, std::nullopt);
    const double length = r.number(seg, "duration", path, std::nullopt, 0.0, 1e6);
    if (std::find(types.begin(), types.end(), type) == types.end()) {
      r.error(seg["type"], path + ".type",
              "unknown segment type '" + type + "'; allowed: " + join(types));
      t += length;
      continue;
    }
    if (length < 2 * ramp) {
      r.error(seg["duration"], path + ".duration",
              "duration " + format_number(length) + " s is shorter than two ramps (2 x " +
                  format_number(ramp) + " s)");
      t += length;
      continue;
    }
    const bool wants_acceleration = type == "accelerate";
    const bool wants_angle = type == "turn";
    if (!wants_acceleration && seg["acceleration"].IsDefined()) {
      r.error(seg["acceleration"], path + ".acceleration",
              "'acceleration' belongs to segments of type accelerate, not " + type);
    }
    if (!wants_angle && seg["angle"].IsDefined()) {
      r.error(seg["angle"], path + ".angle",
              "'angle' belongs to segments of type turn, not " + type);
    }
    const double speed = state_speed();
    const bool at_rest = std::abs(speed) < 1e-9;
    std::string label = r.text(seg, "event", path, std::string());

    BasePiece piece;
    piece.start = t;
    piece.duration = length;
    piece.ramp = ramp;
    if (type == "hold" || type == "turn") {
      if (!at_rest) {
        r.error(seg["type"], path + ".type",
                "a " + type + " segment needs the base at rest, but it moves at " +
                    format_number(speed) + " m/s; put a stop segment before it");
      }
    }
    if (type == "accelerate") {
      piece.linear_level = r.number(seg, "acceleration", path, std::nullopt);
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
                path + (type == "stop" ? ".duration" : ".acceleration"),
                "base acceleration " + format_number(a) +
                    " m/s^2 exceeds limits.base_acceleration " +
                    format_number(limits.base_acceleration) + " m/s^2");
      }
      if (ramp > 0 && a / ramp > limits.base_jerk) {
        r.error(seg["type"], path,
                "base jerk " + format_number(a / ramp) +
                    " m/s^3 (acceleration / base.ramp) "
                    "exceeds limits.base_jerk " +
                    format_number(limits.base_jerk) + " m/s^3");
      }
      if (std::abs(end_speed) > limits.base_speed + 1e-12) {
        r.error(seg["duration"], path + ".duration",
                "base speed reaches " + format_number(end_speed) +
                    " m/s, beyond limits.base_speed " + format_number(limits.base_speed) + " m/s");
      }
    }
    if (!label.empty()) events.push_back({t, label});

    if (type == "turn") {
      const double angle = r.number(seg, "angle", path, std::nullopt, -2 * M_PI, 2 * M_PI);
      const double half = 0.5 * length;
      if (half < 2 * ramp) {
        r.error(seg["duration"], path + ".duration",
                "a turn needs at least four ramps (" + format_number(4 * ramp) + " s)");
        t += length;
        continue;
      }
      // Two trapezoids (speed up, slow down): angle = alpha * (half - ramp) * half.
      const double alpha = angle / ((half - ramp) * half);
      const double peak_rate = std::abs(alpha) * (half - ramp);
      if (std::abs(alpha) > limits.yaw_acceleration) {
        r.error(seg["duration"], path + ".duration",
                "yaw acceleration " + format_number(std::abs(alpha)) +
                    " rad/s^2 exceeds limits.yaw_acceleration " +
                    format_number(limits.yaw_acceleration) + " rad/s^2; make the turn longer");
      }
      if (peak_rate > limits.yaw_rate) {
        r.error(seg["duration"], path + ".duration",
                "yaw rate reaches " + format_number(peak_rate) + " rad/s, beyond limits.yaw_rate " +
                    format_number(limits.yaw_rate) + " rad/s; make the turn longer");
      }
      if (ramp > 0 && std::abs(alpha) / ramp > limits.yaw_jerk) {
        r.error(seg["type"], path,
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
    r.error(segments, "base.segments",
            "the segments last " + format_number(t) + " s, longer than the scenario's duration " +
                format_number(duration) + " s");
  }
  return BaseTrajectory(start, std::move(pieces));
}

std::vector<JointReference> read_joints(Reader& r, const YAML::Node& node,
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
  auto check_position = [&](const YAML::Node& at, const std::string& key, int c, double v) {
    if (v < channels[c].position_min || v > channels[c].position_max) {
      r.error(at, key,
              "position " + format_number(v) + " rad is outside the joint's limits [" +
                  format_number(channels[c].position_min) + ", " +
                  format_number(channels[c].position_max) + "] rad");
    }
  };

  if (node.IsDefined() && !node.IsMap())
    r.error(node, "joints", "expected a map with keys initial, moves");
  if (!node.IsDefined() || !node.IsMap()) {
    std::vector<JointReference> out;
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(0.0, std::vector<JointMove>{});
    return out;
  }
  r.only_keys(node, "joints", {"initial", "moves"});
  if (const YAML::Node init = node["initial"]; init.IsDefined()) {
    r.only_keys(init, "joints.initial", names);
    for (std::size_t i = 0; i < n; ++i) {
      initial[i] = r.number(init, names[i], "joints.initial", 0.0);
      if (init.IsMap() && init[names[i]].IsDefined()) {
        check_position(init[names[i]], "joints.initial." + names[i], static_cast<int>(i),
                       initial[i]);
      }
    }
  }
  std::vector<double> current = initial;
  std::vector<double> busy_until(n, -1e300);
  const YAML::Node list = node["moves"];
  double last_time = -1e300;
  if (list.IsDefined() && !list.IsSequence()) r.error(list, "joints.moves", "expected a list");
  const std::vector<std::string> shapes = {"step", "cubic", "minimum_jerk"};
  for (std::size_t k = 0; list.IsDefined() && list.IsSequence() && k < list.size(); ++k) {
    const YAML::Node m = list[k];
    const std::string path = "joints.moves[" + std::to_string(k) + "]";
    r.only_keys(m, path, {"time", "duration", "shape", "target", "event"});
    if (!m.IsMap()) continue;
    const double time = r.number(m, "time", path, std::nullopt, 0.0, 1e6);
    if (time < last_time) {
      r.error(m["time"], path + ".time",
              "times must not decrease: " + format_number(time) + " s comes after " +
                  format_number(last_time) + " s");
    }
    last_time = std::max(last_time, time);
    const std::string shape_name = r.text(m, "shape", path, std::string("minimum_jerk"));
    MoveShape shape = MoveShape::kMinimumJerk;
    if (shape_name == "step") {
      shape = MoveShape::kStep;
    } else if (shape_name == "cubic") {
      shape = MoveShape::kCubic;
    } else if (shape_name != "minimum_jerk") {
      r.error(m["shape"], path + ".shape",
              "unknown shape '" + shape_name + "'; allowed: " + join(shapes));
    }
    const double length =
        r.number(m, "duration", path, shape == MoveShape::kStep ? 0.0 : -1.0, 0.0, 1e6);
    if (shape != MoveShape::kStep && !(length > 0)) {
      r.error(m["duration"].IsDefined() ? m["duration"] : m, path + ".duration",
              "a " + shape_name + " move needs a duration > 0 s");
    }
    if (shape == MoveShape::kStep && length != 0) {
      r.error(m["duration"], path + ".duration",
              "a step move has no duration (found " + format_number(length) + " s); omit it");
    }
    if (time + length > duration + 1e-9) {
      r.error(m["time"], path + ".time",
              "the move ends at " + format_number(time + length) +
                  " s, after the scenario's end (duration " + format_number(duration) +
                  " s); no episode would reach it");
    }
    const std::string label = r.text(m, "event", path, std::string());
    if (!label.empty()) events.push_back({time, label});
    const YAML::Node target = m["target"];
    if (!target.IsDefined() || !target.IsMap() || target.size() == 0) {
      r.error(target.IsDefined() ? target : m, path + ".target",
              "expected a map of joint names to target positions [rad]; joints: " + join(names));
      continue;
    }
    for (const auto& kv : target) {
      if (!kv.first.IsScalar()) {
        r.error(kv.first, path + ".target",
                "expected a joint name, found " + Reader::scalar_text(kv.first));
        continue;
      }
      const auto name = kv.first.as<std::string>();
      const std::string key = path + ".target." + name;
      const int c = channel_index(name);
      if (c < 0) {
        r.error(kv.first, key, "unknown joint '" + name + "'; joints: " + join(names));
        continue;
      }
      const double to = r.number(target, name, path + ".target", 0.0);
      check_position(kv.second, key, c, to);
      if (time < busy_until[c] - 1e-12) {
        r.error(m["time"], path + ".time",
                "joint '" + name + "' is still moving until " + format_number(busy_until[c]) +
                    " s; moves of one joint must not overlap");
      }
      const double effective = shape == MoveShape::kStep ? 0.0 : std::max(length, 1e-300);
      if (shape != MoveShape::kStep) {
        const double peak = peak_velocity_factor(shape) * std::abs(to - current[c]) / effective;
        if (peak > channels[c].velocity_limit) {
          r.error(kv.second, key,
                  "the move needs a peak speed of " + format_number(peak) +
                      " rad/s, beyond the joint's velocity limit " +
                      format_number(channels[c].velocity_limit) + " rad/s; make it longer");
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
  const std::string text = read_yaml_input(path, "scenario");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        {{{path, e.mark.line + 1, e.mark.column + 1}, "scenario", "malformed YAML: " + e.msg}});
  }
  Reader r(path);
  Scenario s;
  s.file = path;
  r.only_keys(root, "",
              {"scenario_version", "name", "description", "duration", "limits", "payload", "base",
               "joints", "events"});
  if (!root.IsMap()) throw InputError(r.problems());
  const double version = r.number(root, "scenario_version", "", std::nullopt);
  if (root["scenario_version"].IsDefined() && version != 1.0) {
    r.error(root["scenario_version"], "scenario_version",
            "unsupported scenario_version " + format_number(version) + "; allowed: 1");
  }
  s.name = r.text(root, "name", "", std::nullopt);
  s.description = r.text(root, "description", "", std::string());
  s.duration = r.number(root, "duration", "", std::nullopt, 1e-3, 1e6);
  s.limits = read_limits(r, root["limits"]);
  if (const YAML::Node p = root["payload"]; p.IsDefined()) {
    r.only_keys(p, "payload", {"mass", "com", "size"});
    if (p.IsMap() && p["mass"].IsDefined())
      s.payload.mass = r.number(p, "mass", "payload", 0.0, 0.0, 50.0);
    s.payload.com = r.triple(p, "com", "payload");
    s.payload.size = r.triple(p, "size", "payload");
  }
  s.base = read_base(r, root["base"], s.limits, s.duration, s.events);
  s.joints = read_joints(r, root["joints"], channels, s.duration, s.initial_pose, s.events);
  if (const YAML::Node ev = root["events"]; ev.IsDefined()) {
    if (!ev.IsSequence()) r.error(ev, "events", "expected a list of {time, label}");
    for (std::size_t i = 0; ev.IsSequence() && i < ev.size(); ++i) {
      const std::string path = "events[" + std::to_string(i) + "]";
      r.only_keys(ev[i], path, {"time", "label"});
      const double time = r.number(ev[i], "time", path, std::nullopt, 0.0, s.duration);
      s.events.push_back({time, r.text(ev[i], "label", path, std::nullopt)});
    }
  }
  if (!r.problems().empty()) throw InputError(r.problems());
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const PlantEvent& a, const PlantEvent& b) { return a.time < b.time; });
  return s;
}

}  // namespace simtune::mobile_manipulator
