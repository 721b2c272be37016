#pragma once
// Plant: a simulated system with named actuated channels (joints) that owns its scenario (the
// disturbances and the reference schedule its channels must follow).
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace simtune {

struct ChannelInfo {
  std::string name;              // e.g. "shoulder_pan"
  double effort_limit = 0;       // symmetric saturation [N*m or process units]; > 0
  double position_min = -1e300;  // [rad]; divergence is declared well outside these
  double position_max = 1e300;
  double velocity_limit = 1e300;  // [rad/s]
  // What an experiment on this channel must stay above to measure the loop rather than the
  // sensor or the friction (0 = none): the quantum of the measured position, the standard
  // deviation of its noise, and the effort that static (Coulomb) friction takes to overcome.
  double position_resolution = 0;  // [position]
  double position_noise = 0;       // [position]
  double breakaway_effort = 0;     // [effort]
};

// A time-stamped event of the scenario (e.g. "base_stop" at 9.0 s); metrics such as the peak error
// after base events use them.
struct PlantEvent {
  double time = 0;
  std::string label;
};

struct PlantInfo {
  std::string name;  // plugin name
  std::vector<ChannelInfo> channels;
  double control_period = 1e-3;  // [s]; step() advances exactly this much
  double duration = 0;           // [s] of the scenario
  // Measured plant-specific signals, which controllers see (Observation::extras), e.g.
  // "imu.gyro_z".
  std::vector<std::string> extra_names;
  // Ground truth (the true joint angles, the drive torques, the base's world-frame state, ...):
  // written by observe_truth() for the trace, objectives, metrics and the report, never shown to
  // a controller. A name is in one list or the other, not both.
  std::vector<std::string> truth_names;
  std::vector<PlantEvent> events;
};

// What a controller sees at one tick. The plant fills a preallocated Observation in observe(): no
// allocation happens after the first call.
struct Observation {
  double time = 0;
  std::vector<double> q;        // measured positions (after delay, quantisation, noise)
  std::vector<double> qd;       // measured velocities (same sensor path)
  std::vector<double> q_ref;    // reference positions
  std::vector<double> qd_ref;   // reference velocities (0 for set-points)
  std::vector<double> qdd_ref;  // reference accelerations (0 where the plant has no profile)
  std::vector<double> extras;   // values for PlantInfo::extra_names (measured signals only)
  void resize(const PlantInfo& info) {
    const auto n = info.channels.size();
    q.assign(n, 0.0);
    qd.assign(n, 0.0);
    q_ref.assign(n, 0.0);
    qd_ref.assign(n, 0.0);
    qdd_ref.assign(n, 0.0);
    extras.assign(info.extra_names.size(), 0.0);
  }
};

enum class StepCode : std::uint8_t {
  kOk = 0,
  kNonFinite,   // a state or effort became NaN/inf
  kJointLimit,  // a joint went far outside its position limits
  kCollision,   // the collision monitor saw contact and the plant is set to stop on it
  kIntegrator,  // the integrator failed (step size underflow, too many steps)
  kPlantError,  // anything else the plant detected
};

// Result of one step. `detail` points at a string literal or plant-owned text (no allocation).
struct StepStatus {
  StepCode code = StepCode::kOk;
  const char* detail = "";
  [[nodiscard]] bool ok() const { return code == StepCode::kOk; }
};

class Plant {
 public:
  virtual ~Plant() = default;
  [[nodiscard]] virtual const PlantInfo& info() const = 0;
  // Restores the initial state of the scenario; `seed` drives every random element (noise).
  virtual void reset(std::uint64_t seed) = 0;
  // What a controller may see at this tick: measured signals and the reference.
  virtual void observe(Observation& out) const = 0;
  // The ground truth at the same tick, one value per PlantInfo::truth_names (`out` has that
  // size). For traces and objectives only: the episode loop never hands it to a controller. No
  // allocation.
  virtual void observe_truth(std::span<double> /*out*/) const {}
  // Advances one control period with `effort` (one value per channel) held constant (ZOH).
  virtual StepStatus step(std::span<const double> effort) = 0;
  // After an episode: integrator steps, wall time, clearance, first contact, ... (may allocate).
  [[nodiscard]] virtual nlohmann::json episode_stats() const { return nlohmann::json::object(); }
  // Makes the numerics `factor` times finer (e.g. that many more integrator steps per control
  // period, or a tolerance that much tighter) without changing the modelled physics, so that a
  // caller can measure how much a result depends on them. Returns false, changing nothing, when
  // the plant has no such setting. Called before reset().
  virtual bool refine_numerics(int /*factor*/) { return false; }
};

}  // namespace simtune
