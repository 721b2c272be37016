// bench_plant: runs the 25 s grab_and_go episode of simbody.mobile_manipulator with a fixed PD
// controller for each Simbody integrator and reports the median wall time of several runs, the
// real-time factor, the integrator steps and the largest joint-angle deviation from a reference
// run (Runge-Kutta-Merson at accuracy 1e-12).
//
//   bench_plant [--json] [--repeats N] [--accuracy A] [--integrators a,b:step,...] [--no-collision]
//               [--model URDF] [--scenario YAML]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mobile_manipulator_plant.hpp"

namespace mm = simtune::mobile_manipulator;

namespace {

struct Options {
  bool json = false;
  int repeats = 5;
  double accuracy = 1e-6;
  bool collision = true;
  std::vector<std::string> integrators = {
      "rk_merson", "rk3", "rk2", "rk_feldberg", "semi_explicit_euler2", "verlet", "explicit_euler"};
  std::string model = std::string(SIMTUNE_SOURCE_ROOT) + "/models/robots/mir100_ur5_bh282.urdf";
  std::string scenario = std::string(SIMTUNE_SOURCE_ROOT) + "/models/scenarios/grab_and_go.yaml";
};

// A fixed joint PD on the measured state, no gravity compensation: u = kp*e + kd*de/dt.
struct PdController {
  std::vector<double> kp = {1500, 1500, 800, 150, 150, 50};
  std::vector<double> kd = {100, 100, 50, 8, 8, 3};
  void update(const simtune::Observation& obs, std::vector<double>& effort) const {
    for (std::size_t j = 0; j < effort.size(); ++j) {
      effort[j] = kp[j] * (obs.q_ref[j] - obs.q[j]) + kd[j] * (obs.qd_ref[j] - obs.qd[j]);
    }
  }
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Run {
  double wall_s = 0;
  double cpu_s = 0;
  long steps = 0;
  double min_clearance = 0;
  bool ok = true;
  std::string failure;
  std::vector<std::vector<double>> q;  // true joint angles after every tick
};

simtune::Parameters plant_parameters(const Options& o, const std::string& method, double accuracy,
                                     double fixed_step) {
  simtune::Parameters given;
  given.set("model", o.model);
  given.set("scenario", o.scenario);
  given.set("integrator.method", method);
  given.set("integrator.accuracy", accuracy);
  given.set("integrator.fixed_step", fixed_step);
  given.set("collision.rate", o.collision ? 100.0 : 0.0);
  return simtune::complete(mm::MobileManipulatorPlant::schema(), given);
}

Run run_episode(mm::MobileManipulatorPlant& plant, bool record) {
  const PdController pd;
  const auto& info = plant.info();
  const auto ticks = static_cast<std::size_t>(std::llround(info.duration / info.control_period));
  simtune::Observation obs;
  obs.resize(info);
  std::vector<double> effort(info.channels.size(), 0.0);
  Run run;
  if (record) run.q.reserve(ticks);
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  plant.reset(1);
  for (std::size_t k = 0; k < ticks; ++k) {
    plant.observe(obs);
    pd.update(obs, effort);
    const auto status = plant.step(effort);
    if (!status.ok()) {
      run.ok = false;
      run.failure = status.detail;
      break;
    }
    if (record) run.q.push_back(plant.true_positions());
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.cpu_s = thread_cpu_seconds() - cpu_start;
  const auto stats = plant.episode_stats();
  run.steps = stats.value("steps", 0L);
  run.min_clearance = stats.value("min_clearance_m", std::nan(""));
  return run;
}

double max_deviation(const Run& a, const Run& b) {
  double worst = 0;
  const std::size_t n = std::min(a.q.size(), b.q.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < a.q[k].size(); ++j) {
      worst = std::max(worst, std::abs(a.q[k][j] - b.q[k][j]));
    }
  }
  return a.q.size() == b.q.size() ? worst : std::nan("");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_plant: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--json") {
      o.json = true;
    } else if (arg == "--repeats") {
      o.repeats = std::max(1, std::stoi(value()));
    } else if (arg == "--accuracy") {
      o.accuracy = std::stod(value());
    } else if (arg == "--no-collision") {
      o.collision = false;
    } else if (arg == "--model") {
      o.model = value();
    } else if (arg == "--scenario") {
      o.scenario = value();
    } else if (arg == "--integrators") {
      o.integrators.clear();
      std::stringstream list(value());
      for (std::string name; std::getline(list, name, ',');) o.integrators.push_back(name);
    } else {
      std::fprintf(
          stderr,
          "usage: bench_plant [--json] [--repeats N] [--accuracy A] "
          "[--integrators a,b:step,...] [--no-collision] [--model URDF] [--scenario YAML]\n");
      std::exit(arg == "--help" || arg == "-h" ? 0 : 2);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    mm::MobileManipulatorPlant reference_plant(plant_parameters(o, "rk_merson", 1e-12, 0));
    std::fprintf(stderr, "bench_plant: reference run (rk_merson, accuracy 1e-12) ...\n");
    const Run reference = run_episode(reference_plant, true);
    const double duration = reference_plant.info().duration;

    nlohmann::json rows = nlohmann::json::array();
    for (const auto& entry : o.integrators) {
      const auto colon = entry.find(':');
      const std::string method = entry.substr(0, colon);
      const double fixed_step =
          colon == std::string::npos ? 0.0 : std::stod(entry.substr(colon + 1));
      mm::MobileManipulatorPlant plant(plant_parameters(o, method, o.accuracy, fixed_step));
      Run first = run_episode(plant, true);  // the recorded run for the accuracy figure
      std::vector<double> walls, cpus;
      for (int r = 0; first.ok && r < o.repeats; ++r) {
        const Run timed = run_episode(plant, false);
        walls.push_back(timed.wall_s);
        cpus.push_back(timed.cpu_s);
      }
      if (walls.empty()) {
        walls.push_back(first.wall_s);
        cpus.push_back(first.cpu_s);
      }
      std::sort(walls.begin(), walls.end());
      std::sort(cpus.begin(), cpus.end());
      const double median = walls[walls.size() / 2];
      nlohmann::json row = {{"integrator", method},
                            {"fixed_step_s", fixed_step},
                            {"accuracy", fixed_step > 0 ? 0.0 : o.accuracy},
                            {"wall_s", median},
                            {"cpu_s", cpus[cpus.size() / 2]},
                            {"rtf", duration / median},
                            {"steps", first.steps},
                            {"max_error_rad", max_deviation(first, reference)},
                            {"min_clearance_m", first.min_clearance},
                            {"ok", first.ok}};
      if (!first.ok) row["failure"] = first.failure;
      rows.push_back(row);
      std::fprintf(stderr, "bench_plant: %s done\n", entry.c_str());
    }
    if (o.json) {
      std::printf("%s\n", rows.dump(2).c_str());
      return 0;
    }
    std::printf("grab_and_go, %.0f s, 1 kHz ZOH, PD controller, median of %d runs%s\n", duration,
                o.repeats, o.collision ? ", clearance monitor at 100 Hz" : "");
    std::printf("reference: rk_merson at accuracy 1e-12, %.2f s wall, %ld steps%s\n",
                reference.wall_s, reference.steps,
                reference.ok ? "" : (" FAILED: " + reference.failure).c_str());
    std::printf("| %-20s | %8s | %8s | %7s | %8s | %13s |\n", "integrator", "accuracy", "wall [s]",
                "RTF", "steps", "max err [rad]");
    std::printf("|%s|%s|%s|%s|%s|%s|\n", std::string(22, '-').c_str(), std::string(10, '-').c_str(),
                std::string(10, '-').c_str(), std::string(9, '-').c_str(),
                std::string(10, '-').c_str(), std::string(15, '-').c_str());
    for (const auto& row : rows) {
      std::printf(
          "| %-20s | %8.0e | %8.3f | %7.1f | %8ld | %13.2e |%s\n",
          row["integrator"].get<std::string>().c_str(), row["accuracy"].get<double>(),
          row["wall_s"].get<double>(), row["rtf"].get<double>(), row["steps"].get<long>(),
          row["max_error_rad"].get<double>(),
          row["ok"].get<bool>() ? "" : (" FAILED: " + row["failure"].get<std::string>()).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plant: %s\n", e.what());
    return 2;
  }
  return 0;
}
