#include "loader_harness.hpp"

#include <unistd.h>

#include <fstream>
#include <memory>
#include <vector>

#include "base_trajectory.hpp"
#include "bench/bench.hpp"
#include "collision_monitor.hpp"
#include "plugin/registry.hpp"
#include "robot_description.hpp"
#include "scenario.hpp"
#include "simbody_simulation.hpp"
#include "simtune/error.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"

namespace simtune::fuzz {
namespace fs = std::filesystem;
namespace mm = simtune::mobile_manipulator;

namespace {

void write_file(const fs::path& file, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Runs `load`; returns quietly when it rejects the input with one of simtune's input errors.
template <class Load>
bool expect_clean(Load&& load) {
  try {
    load();
    return true;
  } catch (const InputError&) {
  } catch (const ParameterError&) {
  } catch (const RuntimeFailure&) {
  }
  return false;
}

// The test plugins only: specs and suites are validated against their schemas. Built once per
// process (discovery opens shared libraries).
const Registry& test_registry() {
  static const std::unique_ptr<Registry> registry = [] {
    RegistryOptions o;
    o.plugin_paths = {SIMTUNE_FUZZ_TEST_PLUGIN_DIR};
    o.use_environment = false;
    o.use_default_dirs = false;
    auto r = std::make_unique<Registry>(o);
    r->discover();
    return r;
  }();
  return *registry;
}

// The channels the plant would give the shipped UR5 (names, limits, velocity limits).
const std::vector<ChannelInfo>& ur5_channels() {
  static const std::vector<ChannelInfo> channels = [] {
    const mm::RobotDescription robot = mm::load_robot_description(
        std::string(SIMTUNE_SOURCE_ROOT) + "/models/robots/mir100_ur5_bh282.urdf");
    std::vector<ChannelInfo> out;
    for (int j : robot.actuated_joints) {
      const mm::Joint& joint = robot.joints[static_cast<std::size_t>(j)];
      out.push_back({joint.name, joint.effort, joint.lower, joint.upper, joint.velocity});
    }
    return out;
  }();
  return channels;
}

}  // namespace

fs::path scratch_file(const std::string& name) {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("simtune-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir / name;
}

bool check_spec(const std::uint8_t* data, std::size_t size) {
  const Registry& registry = test_registry();
  const fs::path file = scratch_file("spec.yaml");
  write_file(file, data, size);
  // What `simtune check` does: structure, schemas, then the plant and every controller set.
  return expect_clean([&] {
    const ValidatedSpec spec = validate_spec(load_spec(file), registry);
    RunOptions options;
    options.jobs = 1;
    Study study(spec, registry, options);
  });
}

bool check_suite(const std::uint8_t* data, std::size_t size) {
  const Registry& registry = test_registry();
  const fs::path file = scratch_file("suite.yaml");
  write_file(file, data, size);
  return expect_clean([&] { (void)load_suite(file, registry); });
}

bool check_scenario(const std::uint8_t* data, std::size_t size) {
  const auto& channels = ur5_channels();
  const fs::path file = scratch_file("scenario.yaml");
  write_file(file, data, size);
  return expect_clean([&] {
    const mm::Scenario s = mm::load_scenario(file.string(), channels);
    // Evaluate what a plant would read from it, at a few times including the ends.
    for (double t : {0.0, 0.5 * s.duration, s.duration}) {
      (void)s.base.at(t);
      for (const auto& j : s.joints) {
        double q = 0, qd = 0;
        j.at(t, q, qd);
      }
    }
  });
}

bool check_urdf(const std::uint8_t* data, std::size_t size) {
  const fs::path file = scratch_file("robot.urdf");
  write_file(file, data, size);
  return expect_clean([&] {
    mm::RobotDescription robot = mm::load_robot_description(file.string());
    const std::size_t n = robot.actuated_joints.size();
    if (n == 0) return;  // the plant refuses such a model with a ParameterError
    mm::ActuatorModel::Config ac;
    for (int j : robot.actuated_joints) {
      const double effort = robot.joints[static_cast<std::size_t>(j)].effort;
      ac.effort_limit.push_back(effort > 0 ? effort : 1.0);
    }
    ac.lag = 0.003;
    ac.viscous.assign(n, 0.5);
    ac.coulomb.assign(n, 0.5);
    mm::ActuatorModel actuators(ac);
    const std::vector<double> no_effort(n, 0.0);
    actuators.begin_tick(0.0, no_effort.data());
    const mm::BaseTrajectory base(mm::PlanarPose{}, {});
    mm::SimbodySimulation::Settings settings;
    settings.rotor_inertia.assign(n, 0.1);
    mm::SimbodySimulation sim(robot, &base, &actuators, settings);
    sim.reset(std::vector<double>(n, 0.0));
    (void)sim.realize_default_state();
    char message[256];
    (void)sim.advance_to(1e-3, message, sizeof message);
    mm::CollisionMonitor monitor(robot);
    std::vector<Eigen::Isometry3d> poses(robot.links.size(), Eigen::Isometry3d::Identity());
    sim.link_poses(poses);
    (void)monitor.check(sim.time(), poses);
  });
}

}  // namespace simtune::fuzz
