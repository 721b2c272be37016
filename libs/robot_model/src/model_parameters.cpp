#include "model_parameters.hpp"

#include "simtune/error.hpp"
#include "simtune/signals.hpp"

namespace simtune::robot_model {

void add_model_parameters(Schema& s, bool model_optional) {
  s.path("model", model_optional ? std::optional<std::string>(std::string()) : std::nullopt,
         std::string("the URDF the controller's model is built from: its belief, which may differ "
                     "from the plant's") +
             (model_optional ? "; empty = no model" : ""));
  s.string("payload.link", std::string("payload"),
           "link of the model's URDF that holds the believed payload; empty = the URDF as written");
  s.real("payload.mass", 3.5, "the payload mass the controller believes")
      .with_unit("kg")
      .with_bounds(0.0, 50.0);
  s.real_list("payload.com", std::vector<double>{0.0, 0.0, 0.12},
              "believed payload centre of mass in the payload link frame (3 values)")
      .with_unit("m")
      .with_bounds(-2.0, 2.0);
  s.real_list("payload.size", std::vector<double>{0.08, 0.22, 0.25},
              "believed payload box edges (solid box inertia; 3 values)")
      .with_unit("m")
      .with_bounds(0.0, 2.0);
  s.real("link_mass_scale", 1.0,
         "multiplies the mass and inertia of every model link except the payload (mismatch)")
      .with_bounds(0.01, 100.0);
  s.real_list("rotor_inertia", std::vector<double>{0.1},
              "believed reflected rotor inertia per joint (one value = all joints)")
      .with_unit("kg*m^2")
      .with_bounds(0.0, 100.0);
  s.real_list("friction.viscous", std::vector<double>{0.0},
              "modelled viscous friction per joint (one value = all); 0 = left out")
      .with_unit("N*m*s/rad")
      .with_bounds(0.0, 1e4);
  s.real_list("friction.coulomb", std::vector<double>{0.0},
              "modelled Coulomb friction per joint (one value = all); 0 = left out")
      .with_unit("N*m")
      .with_bounds(0.0, 1e4);
  s.real("friction.smoothing_velocity", 0.01,
         "modelled Coulomb friction is coulomb * tanh(qd / this)")
      .with_unit("rad/s")
      .with_bounds(1e-6, 10.0);
  s.real("gravity", 9.80665, "the gravitational acceleration the model assumes, along -z")
      .with_unit("m/s^2")
      .with_bounds(0.0, 100.0);
}

ModelBelief read_model_belief(const Parameters& p) {
  ModelBelief b;
  b.urdf = p.string("model");
  b.payload_link = p.string("payload.link");
  b.payload_mass = p.real("payload.mass");
  auto triple = [&](const char* key, std::array<double, 3>& out) {
    const auto& v = p.reals(key);
    if (v.size() != 3)
      throw ParameterError(key, std::string(key) + ": expected 3 numbers [x, y, z], found " +
                                    std::to_string(v.size()));
    std::copy(v.begin(), v.end(), out.begin());
  };
  triple("payload.com", b.payload_com);
  triple("payload.size", b.payload_size);
  b.link_mass_scale = p.real("link_mass_scale");
  b.rotor_inertia = p.reals("rotor_inertia");
  b.viscous = p.reals("friction.viscous");
  b.coulomb = p.reals("friction.coulomb");
  b.smoothing_velocity = p.real("friction.smoothing_velocity");
  b.gravity = p.real("gravity");
  return b;
}

JointMap map_joints(const RobotModel& model, const PlantInfo& info,
                    std::span<const std::size_t> owned, const std::string& who) {
  JointMap map;
  const auto& joints = model.joint_names();
  for (const auto& joint : joints) {
    std::size_t c = 0;
    while (c < info.channels.size() && info.channels[c].name != joint) ++c;
    if (c == info.channels.size()) {
      std::string channels;
      for (const auto& ch : info.channels) channels += (channels.empty() ? "" : ", ") + ch.name;
      throw ParameterError("model", who + ": the model's joint '" + joint +
                                        "' is not a channel of plant '" + info.name +
                                        "' (channels: " + channels + ")");
    }
    map.channel_of_joint.push_back(c);
  }
  for (std::size_t c : owned) {
    std::size_t j = 0;
    while (j < joints.size() && map.channel_of_joint[j] != c) ++j;
    if (j == joints.size())
      throw ParameterError("model", who + ": channel '" + info.channels[c].name + "' of plant '" +
                                        info.name + "' is not a joint of the model");
    map.joint_of_owned.push_back(j);
  }
  return map;
}

void ImuBaseMotion::bind(const PlantInfo& info, const std::string& key, const std::string& who) {
  ax_ = measured_signal_index(info, "imu.accel_x", key, who);
  ay_ = measured_signal_index(info, "imu.accel_y", key, who);
  gyro_z_ = measured_signal_index(info, "imu.gyro_z", key, who);
  alpha_z_ = measured_signal_index(info, "imu.angular_accel_z", key, who);
}

BaseMotion ImuBaseMotion::read(const Observation& obs) const {
  return {obs.extras[ax_], obs.extras[ay_], obs.extras[gyro_z_], obs.extras[alpha_z_]};
}

}  // namespace simtune::robot_model
