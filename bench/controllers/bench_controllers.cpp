// bench_controllers: what each controller family costs per episode on the study's plant, and the
// J floor of the grab-and-go episode.
//
// 1. Cost: the 25 s grab_and_go episode of simbody.mobile_manipulator (the plant of
//    bench/specs/paper.yaml: 1 kHz ZOH, 1-tick sensor delay, 3 ms torque lag, friction, 0.1 kg*m^2
//    rotor inertia, clearance monitor off) with each family at fixed parameters: the median of
//    --repeats runs of the CPU time of the whole episode (plant and controller) and of the
//    controller's update() alone, and the episode's ratio to the PID's. The PID families use the
//    classic ZN gains of docs/controllers.md (section 6.3) with conditional integration.
// 2. J floor: the study's J (p = 1, q = 0.5, N = 246, all joints) of the exact inverse-dynamics
//    torque that moves the true arm (URDF, 3.5 kg drill, the plant's rotor inertia and friction)
//    along its reference (q_ref, qd_ref, qdd_ref of the scenario) on the base as the scenario moves
//    it, with zero tracking error: what holding and moving the drill costs whatever the
//    controller. Also per joint.
//
//   bench_controllers [--repeats N] [--json] [--scenario YAML] [--payload KG]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "computed_torque.hpp"
#include "dob_pid.hpp"
#include "gravity_compensated_pid.hpp"
#include "mobile_manipulator_plant.hpp"
#include "pid_controller.hpp"
#include "quadratic_cost.hpp"
#include "robot_model.hpp"

namespace mm = simtune::mobile_manipulator;
using simtune::Value;

namespace {

const std::string kRoot = SIMTUNE_SOURCE_ROOT;
const std::string kUrdf = kRoot + "/models/robots/mir100_ur5_bh282.urdf";

simtune::Parameters parameters(const simtune::Schema& schema,
                               const std::vector<std::pair<std::string, Value>>& given) {
  simtune::Parameters p;
  for (const auto& [name, value] : given) p.set(name, value);
  return simtune::complete(schema, std::move(p));
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Classic ZN gains of the shipped plant (docs/controllers.md, 6.3).
const std::vector<double> kKp = {44847, 36843, 16733, 7242, 15696, 18118};
const std::vector<double> kKi = {1320484, 2462191, 200021, 209424, 1096463, 1615214};
const std::vector<double> kKd = {380.8, 137.8, 350.0, 62.6, 56.2, 50.8};

struct Family {
  std::string name;
  std::function<std::unique_ptr<simtune::Controller>()> make;
};

std::vector<Family> families() {
  using namespace simtune;
  const std::vector<std::pair<std::string, Value>> pid_gains = {
      {"kp", kKp}, {"ki", kKi}, {"kd", kKd}, {"antiwindup.method", std::string("clamping")}};
  auto with = [pid_gains](std::vector<std::pair<std::string, Value>> extra) {
    auto all = pid_gains;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  return {
      {"pid",
       [=] {
         return std::make_unique<pid::PidController>(
             parameters(pid::PidController::schema(), pid_gains));
       }},
      {"gravity_compensated_pid",
       [=] {
         return std::make_unique<gravity_compensated_pid::GravityCompensatedPid>(parameters(
             gravity_compensated_pid::GravityCompensatedPid::schema(), with({{"model", kUrdf}})));
       }},
      {"gravity_compensated_pid + base feed-forward",
       [=] {
         return std::make_unique<gravity_compensated_pid::GravityCompensatedPid>(
             parameters(gravity_compensated_pid::GravityCompensatedPid::schema(),
                        with({{"model", kUrdf}, {"base_feed_forward", true}})));
       }},
      {"computed_torque",
       [=] {
         return std::make_unique<computed_torque::ComputedTorque>(
             parameters(computed_torque::ComputedTorque::schema(), {{"model", kUrdf}}));
       }},
      {"computed_torque + base feed-forward",
       [=] {
         return std::make_unique<computed_torque::ComputedTorque>(
             parameters(computed_torque::ComputedTorque::schema(),
                        {{"model", kUrdf}, {"base_feed_forward", true}}));
       }},
      {"dob_pid (model inertia)",
       [=] {
         return std::make_unique<dob_pid::DobPid>(
             parameters(dob_pid::DobPid::schema(), {{"kp", kKp},
                                                    {"kd", kKd},
                                                    {"model", kUrdf},
                                                    {"bandwidth", std::vector<double>{50.0}}}));
       }},
  };
}

struct Cost {
  double episode = 0, controller = 0;  // CPU seconds
};

Cost run_episode(mm::MobileManipulatorPlant& plant, simtune::Controller& controller) {
  const auto& info = plant.info();
  std::vector<std::size_t> all(info.channels.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  controller.bind(info, all);
  simtune::Observation obs;
  std::vector<double> effort(all.size(), 0.0);
  const auto ticks = static_cast<std::size_t>(std::llround(info.duration / info.control_period));
  const double start = thread_cpu_seconds();
  controller.reset();
  plant.reset(1);
  double in_controller = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    plant.observe(obs);
    const double c0 = thread_cpu_seconds();
    controller.update(obs, effort);
    in_controller += thread_cpu_seconds() - c0;
    for (std::size_t c = 0; c < all.size(); ++c)
      effort[c] =
          std::clamp(effort[c], -info.channels[c].effort_limit, info.channels[c].effort_limit);
    if (!plant.step(effort).ok()) {
      std::fprintf(stderr, "the plant stopped at t = %.3f s\n", obs.time);
      break;
    }
  }
  return {thread_cpu_seconds() - start, in_controller};
}

// The J floor: exact inverse dynamics along the reference, zero error.
nlohmann::json j_floor(const mm::MobileManipulatorPlant& plant, double payload) {
  simtune::robot_model::ModelBelief truth;
  truth.urdf = kUrdf;
  truth.payload_mass = payload;
  truth.rotor_inertia = {0.1};
  truth.viscous = {2, 2, 2, 0.5, 0.5, 0.5};
  truth.coulomb = {3, 3, 3, 1, 1, 1};
  simtune::robot_model::RobotModel model(truth);
  const auto& info = plant.info();
  const std::size_t n = info.channels.size();
  simtune::Trace trace;
  trace.control_period = info.control_period;
  trace.duration = info.duration;
  for (const auto& c : info.channels) {
    trace.channels.push_back(c.name);
    trace.effort_limit.push_back(c.effort_limit);
  }
  trace.q.assign(n, {});
  trace.qd.assign(n, {});
  trace.q_ref.assign(n, {});
  trace.effort.assign(n, {});
  const auto ticks = static_cast<std::size_t>(std::llround(info.duration / info.control_period));
  std::vector<double> q(n), qd(n), qdd(n), tau(n);
  double peak_ratio = 0;
  for (std::size_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * info.control_period;
    for (std::size_t c = 0; c < n; ++c) plant.scenario().joints[c].at(t, q[c], qd[c], qdd[c]);
    const mm::BaseKinematics b = plant.scenario().base.at(t);
    const double cy = std::cos(b.pose.yaw), sy = std::sin(b.pose.yaw);
    const simtune::robot_model::BaseMotion base{cy * b.ax + sy * b.ay, -sy * b.ax + cy * b.ay,
                                                b.yaw_rate, b.yaw_acceleration};
    model.inverse_dynamics(q.data(), qd.data(), qdd.data(), base, tau.data());
    trace.time.push_back(t);
    for (std::size_t c = 0; c < n; ++c) {
      trace.q[c].push_back(q[c]);
      trace.qd[c].push_back(qd[c]);
      trace.q_ref[c].push_back(q[c]);
      trace.effort[c].push_back(tau[c]);
      peak_ratio = std::max(peak_ratio, std::abs(tau[c]) / info.channels[c].effort_limit);
    }
  }
  const simtune::objectives::QuadraticCost cost(
      parameters(simtune::objectives::QuadraticCost::schema(), {}));
  const simtune::Score score = cost.evaluate(trace);
  nlohmann::json out = {{"J_floor", score.cost}, {"peak_torque_ratio", peak_ratio}};
  for (const auto& [name, value] : score.metrics)
    if (name.rfind("cost.", 0) == 0) out[name] = value;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  bool json = false;
  std::string scenario = kRoot + "/models/scenarios/grab_and_go.yaml";
  double payload = 3.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--json") {
      json = true;
    } else if (a == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (a == "--payload" && i + 1 < argc) {
      payload = std::atof(argv[++i]);
    } else {
      std::fprintf(
          stderr,
          "usage: bench_controllers [--repeats N] [--json] [--scenario YAML] [--payload KG]\n");
      return 2;
    }
  }
  mm::MobileManipulatorPlant plant(
      parameters(mm::MobileManipulatorPlant::schema(), {{"model", kUrdf},
                                                        {"scenario", scenario},
                                                        {"payload.mass", payload},
                                                        {"collision.rate", 0.0}}));
  nlohmann::json result = {{"repeats", repeats}, {"families", nlohmann::json::array()}};
  double pid_episode = 0;
  for (const auto& f : families()) {
    std::vector<double> episode, controller;
    for (int r = 0; r < repeats; ++r) {
      auto c = f.make();
      const Cost cost = run_episode(plant, *c);
      episode.push_back(cost.episode);
      controller.push_back(cost.controller);
    }
    const double e = median(episode), c = median(controller);
    if (f.name == "pid") pid_episode = e;
    const double ticks = plant.info().duration / plant.info().control_period;
    result["families"].push_back({{"family", f.name},
                                  {"episode_cpu_s", e},
                                  {"controller_us_per_tick", 1e6 * c / ticks},
                                  {"ratio_to_pid", pid_episode > 0 ? e / pid_episode : 1.0}});
  }
  result["j_floor"] = j_floor(plant, payload);
  if (json) {
    std::printf("%s\n", result.dump(2).c_str());
    return 0;
  }
  std::printf("%-46s %12s %16s %10s\n", "family", "episode CPU", "update() us/tick", "vs pid");
  for (const auto& f : result["families"]) {
    std::printf("%-46s %10.3f s %16.2f %9.2fx\n", f["family"].get<std::string>().c_str(),
                f["episode_cpu_s"].get<double>(), f["controller_us_per_tick"].get<double>(),
                f["ratio_to_pid"].get<double>());
  }
  std::printf("\nJ floor (exact inverse dynamics along the reference, zero error): %.6g\n",
              result["j_floor"]["J_floor"].get<double>());
  for (const auto& [name, value] : result["j_floor"].items())
    if (name.rfind("cost.", 0) == 0)
      std::printf("  %-24s %.6g\n", name.c_str(), value.get<double>());
  std::printf("  peak |torque| / limit: %.3f\n",
              result["j_floor"]["peak_torque_ratio"].get<double>());
  return 0;
}
