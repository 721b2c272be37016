#pragma once
// What the model-based controllers (gravity_compensated_pid, computed_torque, dob_pid) share:
// the parameters of the controller's own robot model (the URDF it is given and the declared
// mismatch from the plant), and the base motion read from the plant's IMU signals. C++20; no
// Simbody.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "robot_model.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"

namespace simtune::robot_model {

// Adds model (path; required unless `model_optional`), payload.link, payload.mass, payload.com,
// payload.size, link_mass_scale, rotor_inertia, friction.viscous, friction.coulomb,
// friction.smoothing_velocity, gravity.
void add_model_parameters(Schema& schema, bool model_optional = false);
// Reads them (the model path may be "" only when optional). Throws ParameterError naming the key.
ModelBelief read_model_belief(const Parameters& params);

// Maps the model's joints onto the plant's channels by name; every model joint must be a plant
// channel and every owned channel a model joint (ParameterError("model", ...) naming both).
struct JointMap {
  std::vector<std::size_t> channel_of_joint;  // [model joint] -> plant channel
  std::vector<std::size_t> joint_of_owned;    // [owned channel k] -> model joint
};
JointMap map_joints(const RobotModel& model, const PlantInfo& info,
                    std::span<const std::size_t> owned, const std::string& who);

// The planar base's motion from the plant's measured IMU signals (imu.accel_x, imu.accel_y: the
// horizontal specific force, which is the base origin's acceleration since gravity is vertical;
// imu.gyro_z; imu.angular_accel_z). bind() refuses a plant without them, naming the signal and the
// plant (through measured_signal_index).
class ImuBaseMotion {
 public:
  void bind(const PlantInfo& info, const std::string& key, const std::string& who);
  [[nodiscard]] BaseMotion read(const Observation& obs) const;

 private:
  std::size_t ax_ = 0, ay_ = 0, gyro_z_ = 0, alpha_z_ = 0;
};

}  // namespace simtune::robot_model
