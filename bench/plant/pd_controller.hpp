#pragma once
// bench_plant's controller: a fixed joint PD on the measured state, no gravity compensation,
// u = kp*e + kd*de/dt, with gains that keep the study's arm out of torque saturation on the
// grab_and_go episode (so that runs are not chaotic and trajectories can be compared).
#include <vector>

#include "simtune/plant.hpp"

namespace simtune::mobile_manipulator {

struct PdController {
  std::vector<double> kp = {1500, 1500, 800, 150, 150, 50};
  std::vector<double> kd = {100, 100, 50, 8, 8, 3};
  void update(const Observation& obs, std::vector<double>& effort) const {
    for (std::size_t j = 0; j < effort.size(); ++j) {
      effort[j] = kp[j] * (obs.q_ref[j] - obs.q[j]) + kd[j] * (obs.qd_ref[j] - obs.qd[j]);
    }
  }
};

}  // namespace simtune::mobile_manipulator
