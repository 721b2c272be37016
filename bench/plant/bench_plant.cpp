// bench_plant: runs the 25 s grab_and_go episode of simbody.mobile_manipulator with a fixed PD
// controller that stays out of saturation, for each integrator, and reports the median wall and
// CPU time of several runs, the real-time factor, the integrator steps, the evaluations of the
// equations of motion and the largest joint-angle deviation from a reference run
// (Runge-Kutta-Fehlberg 7(8) at accuracy 1e-10). The accuracy of the study's cost J for the
// study's own (saturating, chaotic) controllers is measured by bench/plant/j_accuracy.py.
//
//   bench_plant [--json] [--repeats N] [--integrators rk4:1,rk4:2,dopri5:1e-8,...]
//               [--quantisation RAD] [--no-collision] [--model URDF] [--scenario YAML]
//   bench_plant --mujoco [--substeps N] [--json] [--repeats N] [--quantisation RAD] ...
// --mujoco (built when MuJoCo is found, cmake/SimtuneMujoco.cmake) runs the same episode on the
// Simbody plant and on its MuJoCo peer (bench/plant/mujoco_peer.hpp: the same drives, sensors,
// clearance monitor and RK4, MuJoCo's dynamics), alternating the two engines' runs, and reports
// each one's median and least thread CPU time, their ratio and the largest difference between
// the two trajectories' joint angles.
// --quantisation 0 turns the encoder's rounding off: with it on, runs that differ by less than
// one encoder step can measure different angles, which puts a floor of a few 1e-6 rad under
// every integrator's error.
// An entry is METHOD[:X]: X = steps per control tick for the fixed-step methods (rk4, rk3, rk2,
// euler; default 1), X = accuracy for the error-controlled ones (dopri5, rkf78; default 1e-6).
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
#include "pd_controller.hpp"
#ifdef SIMTUNE_HAVE_MUJOCO
#include "mujoco_peer.hpp"
#endif

namespace mm = simtune::mobile_manipulator;

namespace {

struct Options {
  bool json = false;
  bool mujoco = false;
  int substeps = 1;  // --mujoco: RK4 steps per tick on both engines
  int repeats = 5;
  bool collision = true;
  double quantisation = -1;  // < 0: the plant's default encoder resolution
  std::vector<std::string> integrators = {"rk4:1",       "rk4:2",     "rk3:1",    "rk3:2",
                                          "rk2:1",       "rk2:4",     "euler:10", "dopri5:1e-6",
                                          "dopri5:1e-8", "rkf78:1e-8"};
  std::string model = std::string(SIMTUNE_SOURCE_ROOT) + "/models/robots/mir100_ur5_bh282.urdf";
  std::string scenario = std::string(SIMTUNE_SOURCE_ROOT) + "/models/scenarios/grab_and_go.yaml";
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
  long evaluations = 0;
  double min_clearance = 0;
  double peak_effort_ratio = 0;  // largest |commanded effort| / effort limit
  bool ok = true;
  std::string failure;
  std::vector<std::vector<double>> q;  // true joint angles after every tick
};

struct IntegratorChoice {
  std::string method;
  int substeps = 1;
  double accuracy = 1e-6;
  [[nodiscard]] bool adaptive() const { return mm::simulation_integrator_is_adaptive(method); }
};

IntegratorChoice parse_integrator(const std::string& entry) {
  IntegratorChoice c;
  const auto colon = entry.find(':');
  c.method = entry.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string x = entry.substr(colon + 1);
    if (c.adaptive()) {
      c.accuracy = std::stod(x);
    } else {
      c.substeps = std::stoi(x);
    }
  }
  return c;
}

simtune::Parameters plant_parameters(const Options& o, const IntegratorChoice& c) {
  simtune::Parameters given;
  given.set("model", o.model);
  given.set("scenario", o.scenario);
  given.set("integrator.method", c.method);
  given.set("integrator.accuracy", c.accuracy);
  given.set("integrator.substeps", static_cast<std::int64_t>(c.substeps));
  given.set("collision.rate", o.collision ? 100.0 : 0.0);
  if (o.quantisation >= 0) given.set("sensor.quantisation", o.quantisation);
  return simtune::complete(mm::MobileManipulatorPlant::schema(), given);
}

// The Simbody plant or the MuJoCo peer (the same loop for both).
template <typename PlantT>
Run run_episode(PlantT& plant, bool record) {
  const mm::PdController pd;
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
    for (std::size_t j = 0; j < effort.size(); ++j) {
      run.peak_effort_ratio =
          std::max(run.peak_effort_ratio, std::abs(effort[j]) / info.channels[j].effort_limit);
    }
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
  run.evaluations = stats.value("rhs_evaluations", 0L);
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
    } else if (arg == "--mujoco") {
      o.mujoco = true;
    } else if (arg == "--substeps") {
      o.substeps = std::max(1, std::stoi(value()));
    } else if (arg == "--repeats") {
      o.repeats = std::max(1, std::stoi(value()));
    } else if (arg == "--quantisation") {
      o.quantisation = std::stod(value());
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
          "usage: bench_plant [--json] [--repeats N] [--integrators rk4:1,dopri5:1e-8,...] "
          "[--quantisation RAD] [--no-collision] [--model URDF] [--scenario YAML]\n"
          "       bench_plant --mujoco [--substeps N] [--json] [--repeats N] [--quantisation RAD] "
          "[--no-collision] [--model URDF] [--scenario YAML]\n");
      std::exit(arg == "--help" || arg == "-h" ? 0 : 2);
    }
  }
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

#ifdef SIMTUNE_HAVE_MUJOCO
int compare_with_mujoco(const Options& o) {
  const simtune::Parameters params = plant_parameters(o, {"rk4", o.substeps, 1e-6});
  mm::MobileManipulatorPlant simbody(params);
  mm::MujocoPeerPlant mujoco(simbody, params);
  const Run simbody_first = run_episode(simbody, true);
  const Run mujoco_first = run_episode(mujoco, true);
  if (!simbody_first.ok || !mujoco_first.ok) {
    std::fprintf(stderr, "bench_plant: an episode failed: simbody '%s', mujoco '%s'\n",
                 simbody_first.failure.c_str(), mujoco_first.failure.c_str());
    return 1;
  }
  // Alternated, so that a change of the machine's load hits both engines alike.
  std::vector<double> cpu[2], wall[2];
  for (int r = 0; r < o.repeats; ++r) {
    const Run a = run_episode(simbody, false);
    const Run b = run_episode(mujoco, false);
    cpu[0].push_back(a.cpu_s);
    wall[0].push_back(a.wall_s);
    cpu[1].push_back(b.cpu_s);
    wall[1].push_back(b.wall_s);
  }
  const double deviation = max_deviation(simbody_first, mujoco_first);
  const Run* first[2] = {&simbody_first, &mujoco_first};
  const char* engine[2] = {"simbody", "mujoco"};
  nlohmann::json rows = nlohmann::json::array();
  for (int e = 0; e < 2; ++e) {
    rows.push_back({{"engine", engine[e]},
                    {"integrator", "rk4"},
                    {"substeps", o.substeps},
                    {"cpu_s", median(cpu[e])},
                    {"cpu_min_s", *std::min_element(cpu[e].begin(), cpu[e].end())},
                    {"wall_s", median(wall[e])},
                    {"steps", first[e]->steps},
                    {"rhs_evaluations", first[e]->evaluations},
                    {"min_clearance_m", first[e]->min_clearance}});
  }
  const double ratio = median(cpu[0]) / median(cpu[1]);
  const double ratio_min = rows[0]["cpu_min_s"].get<double>() / rows[1]["cpu_min_s"].get<double>();
  if (o.json) {
    const nlohmann::json out = {{"engines", rows},
                                {"cpu_ratio", ratio},
                                {"cpu_min_ratio", ratio_min},
                                {"max_deviation_rad", deviation},
                                {"repeats", o.repeats},
                                {"mujoco_bodies", mujoco.arm().body_count()}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf(
      "grab_and_go, %.0f s, 1 kHz ZOH, PD controller, rk4 with %d step(s) per tick%s, %d "
      "alternated runs per engine\n",
      simbody.info().duration, o.substeps, o.collision ? ", clearance monitor at 100 Hz" : "",
      o.repeats);
  std::printf("| %-8s | %12s | %12s | %9s | %9s |\n", "engine", "CPU median", "CPU least",
              "wall [s]", "EoM evals");
  std::printf("|----------|--------------|--------------|-----------|-----------|\n");
  for (const auto& row : rows) {
    std::printf("| %-8s | %10.3f s | %10.3f s | %9.3f | %9ld |\n",
                row["engine"].get<std::string>().c_str(), row["cpu_s"].get<double>(),
                row["cpu_min_s"].get<double>(), row["wall_s"].get<double>(),
                row["rhs_evaluations"].get<long>());
  }
  std::printf(
      "Simbody / MuJoCo CPU: %.2f (medians), %.2f (least); largest joint-angle difference "
      "between the two trajectories: %.2e rad\n",
      ratio, ratio_min, deviation);
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    if (o.mujoco) {
#ifdef SIMTUNE_HAVE_MUJOCO
      return compare_with_mujoco(o);
#else
      std::fprintf(stderr,
                   "bench_plant: built without MuJoCo; install libmujoco-dev (scripts/setup.sh "
                   "does) and configure again\n");
      return 2;
#endif
    }
    const IntegratorChoice reference_choice{"rkf78", 1, 1e-10};
    mm::MobileManipulatorPlant reference_plant(plant_parameters(o, reference_choice));
    std::fprintf(stderr, "bench_plant: reference run (rkf78, accuracy 1e-10) ...\n");
    const Run reference = run_episode(reference_plant, true);
    const double duration = reference_plant.info().duration;

    nlohmann::json rows = nlohmann::json::array();
    for (const auto& entry : o.integrators) {
      const IntegratorChoice choice = parse_integrator(entry);
      mm::MobileManipulatorPlant plant(plant_parameters(o, choice));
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
      nlohmann::json row = {{"controller", "pd"},
                            {"integrator", choice.method},
                            {"substeps", choice.adaptive() ? 0 : choice.substeps},
                            {"accuracy", choice.adaptive() ? choice.accuracy : 0.0},
                            {"wall_s", median},
                            {"cpu_s", cpus[cpus.size() / 2]},
                            {"rtf", duration / median},
                            {"steps", first.steps},
                            {"rhs_evaluations", first.evaluations},
                            {"max_error_rad", max_deviation(first, reference)},
                            {"peak_effort_ratio", first.peak_effort_ratio},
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
    std::printf(
        "reference: rkf78 at accuracy 1e-10, %.2f s wall, %ld steps; peak |u|/limit %.2f%s\n",
        reference.wall_s, reference.steps, reference.peak_effort_ratio,
        reference.ok ? "" : (" FAILED: " + reference.failure).c_str());
    std::printf("| %-10s | %8s | %8s | %8s | %7s | %8s | %8s | %13s |\n", "integrator", "setting",
                "wall [s]", "CPU [s]", "RTF", "steps", "EoM evals", "max err [rad]");
    std::printf(
        "|------------|----------|----------|----------|---------|----------|----------|"
        "---------------|\n");
    for (const auto& row : rows) {
      const bool adaptive = row["substeps"].get<int>() == 0;
      char setting[32];
      if (adaptive) {
        std::snprintf(setting, sizeof setting, "%.0e", row["accuracy"].get<double>());
      } else {
        std::snprintf(setting, sizeof setting, "%d/tick", row["substeps"].get<int>());
      }
      std::printf(
          "| %-10s | %8s | %8.3f | %8.3f | %7.1f | %8ld | %8ld | %13.2e |%s\n",
          row["integrator"].get<std::string>().c_str(), setting, row["wall_s"].get<double>(),
          row["cpu_s"].get<double>(), row["rtf"].get<double>(), row["steps"].get<long>(),
          row["rhs_evaluations"].get<long>(), row["max_error_rad"].get<double>(),
          row["ok"].get<bool>() ? "" : (" FAILED: " + row["failure"].get<std::string>()).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plant: %s\n", e.what());
    return 2;
  }
  return 0;
}
