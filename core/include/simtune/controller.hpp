#pragma once
// Controller: reads an Observation and writes efforts for the channels it owns. A controller set
// assigns controllers to disjoint groups of channels.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"

namespace simtune {

// The linear gains of one channel, in u = kp*e + ki*int(e) + kd*de/dt form.
struct LinearGains {
  double kp = 0;
  double ki = 0;
  double kd = 0;
};

// The narrow handle a calibrating controller gets: fresh plant instances of the study's plant,
// never the one a trial runs on.
class Experiment {
 public:
  virtual ~Experiment() = default;
  [[nodiscard]] virtual std::unique_ptr<Plant> make_plant() = 0;
  [[nodiscard]] virtual std::uint64_t seed() const = 0;
};

// What calibration produced: the parameters to build every later instance with (calibration
// switched off in them), and a report for the summary and journal (Ku, Tu, gains, traces, ...).
struct Calibration {
  Parameters parameters;
  nlohmann::json report = nlohmann::json::object();
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once before use. `channels` are indices into info.channels that this controller owns.
  virtual void bind(const PlantInfo& info, std::span<const std::size_t> channels) = 0;
  // Clears all internal state (integrators, filters) for a new episode.
  virtual void reset() = 0;
  // Writes effort[c] for each owned channel c; must not touch other entries; must not allocate.
  virtual void update(const Observation& obs, std::span<double> effort) = 0;

  // Signals for plots, e.g. "shoulder_pan.kp". Values are written by telemetry() after update().
  [[nodiscard]] virtual std::vector<std::string> telemetry_names() const { return {}; }
  virtual void telemetry(std::span<double> /*out*/) const {}

  // Calibration (e.g. Ziegler-Nichols) runs experiments on fresh plants. Called after bind().
  [[nodiscard]] virtual bool needs_calibration() const { return false; }
  virtual Calibration calibrate(Experiment& /*experiment*/) { return {}; }

  // The equivalent linear gains for an owned channel (by name), if this controller has them. Used
  // to seed other controllers' search ranges (`init_from`).
  [[nodiscard]] virtual std::optional<LinearGains> linear_gains(
      const std::string& /*channel*/) const {
    return std::nullopt;
  }
};

}  // namespace simtune
