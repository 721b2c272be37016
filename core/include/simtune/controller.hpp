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

class Calibratable;
class ExposesLinearGains;

// What every controller does: bind to channels, reset, compute efforts. What only some can do is
// an opt-in capability (Calibratable, ExposesLinearGains below): a controller that has one
// implements that interface too and returns itself from the matching accessor; the core asks for
// the capability and never for a controller family.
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

  // Capabilities: null unless the controller has it. (An accessor rather than dynamic_cast, so
  // that asking works whatever the plugin's visibility and RTTI settings.)
  [[nodiscard]] virtual Calibratable* calibratable() { return nullptr; }
  [[nodiscard]] virtual const ExposesLinearGains* linear_gains_source() const { return nullptr; }
};

// Capability: the controller sets its own parameters by experiments on fresh plants (e.g.
// Ziegler-Nichols). A calibrate stage runs it; the calibrated parameters build every later
// instance. A calibration is a number of independent experiments (e.g. one per owned joint) and a
// conclusion from their results: the core hands the experiments to the run's executor, which may
// run them at once, on threads, in isolated children or on MPI ranks, each on its own instance
// (bound like this one) and Experiment handle, so an experiment must depend only on its index,
// the parameters and its Experiment, and return what the conclusion needs as JSON (which may
// cross a process boundary: doubles cross exactly). The conclusion's report may hold a `table`
// ({"title", "header": [...], "rows": [[...], ...]}) that `simtune run` prints as it stands: the
// core knows no column of it.
class Calibratable {
 public:
  virtual ~Calibratable() = default;
  // Whether this instance, as configured, wants calibration (called after bind()).
  [[nodiscard]] virtual bool needs_calibration() const = 0;
  // How many independent experiments the calibration consists of (called after bind()).
  [[nodiscard]] virtual std::size_t experiment_count() const { return 1; }
  // Runs experiment `index` (< experiment_count()) on plants from `experiment`.
  virtual nlohmann::json run_experiment(std::size_t index, Experiment& experiment) = 0;
  // The calibration from every experiment's result, in index order.
  virtual Calibration conclude(std::span<const nlohmann::json> results) = 0;

  // Every experiment in turn on one handle, then the conclusion: what a calibrate stage computes,
  // without the concurrency (for tests and programs that calibrate one controller).
  Calibration calibrate(Experiment& experiment) {
    std::vector<nlohmann::json> results;
    for (std::size_t i = 0; i < experiment_count(); ++i)
      results.push_back(run_experiment(i, experiment));
    return conclude(results);
  }
};

// Capability: the equivalent linear gains of an owned channel. A tune stage that replaces this
// controller passes them to the candidate's parameters that declare `seeded_by` (ParamSpec).
class ExposesLinearGains {
 public:
  virtual ~ExposesLinearGains() = default;
  [[nodiscard]] virtual std::optional<LinearGains> linear_gains(
      const std::string& channel) const = 0;
};

// The calibration capability of `c`, if it has one and wants to use it.
inline Calibratable* wants_calibration(Controller& c) {
  Calibratable* cal = c.calibratable();
  return cal && cal->needs_calibration() ? cal : nullptr;
}

}  // namespace simtune
