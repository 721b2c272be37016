#pragma once
// The study's arm on MuJoCo (2.2, Debian's libmujoco-dev), as a peer of the Simbody plant for
// bench_plant: the same RobotDescription (the URDF after the plant has set the payload and any
// mass scale) written as MJCF, the same equations of motion as SimbodySimulation
//   (M_aa(q) + diag(I_r)) q''_a = tau(t) - friction(q'_a) - bias_a(t, q, q'),
// with bias_a = M_ab q''_b + C(q, q') - g(q) for the base's prescribed motion, evaluated with
// MuJoCo's own algorithms: forward kinematics, the composite-rigid-body mass matrix with the
// rotor inertia as MuJoCo's joint `armature`, and recursive Newton-Euler for the bias with the
// base's acceleration as the known part of q''. The base is a body with two slide joints and a
// hinge (x, y, yaw: Simbody's Planar mobilizer), its coordinates set from the trajectory at every
// evaluation, so MuJoCo never integrates it; links on fixed joints are fused into their parent by
// MuJoCo's compiler (`fusestatic`), as the plant merges them; no contacts, no joint limits (the
// plant has no end stops either).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "base_trajectory.hpp"
#include "robot_description.hpp"

struct mjModel_;
struct mjData_;

namespace simtune::mobile_manipulator {

// The MJCF of a robot for MujocoArm: its root link on the planar base joints, one hinge per
// revolute joint with `armature` = rotor_inertia (one value per actuated joint), inertials as the
// description holds them (the URDF's values, printed to 17 significant digits).
std::string mujoco_xml(const RobotDescription& robot, const std::vector<double>& rotor_inertia,
                       double gravity);

class MujocoArm {
 public:
  // Throws std::runtime_error with MuJoCo's message if the model does not compile.
  MujocoArm(const RobotDescription& robot, const std::vector<double>& rotor_inertia,
            double gravity);
  ~MujocoArm();
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  // q''_a at (q_a, q'_a) with the base at `base` and the joint forces tau - friction.
  // Returns false if M_aa + diag(I_r) is not positive definite. No allocation.
  bool accelerations(const double* q, const double* qd, const BaseKinematics& base,
                     const double* joint_force, double* qdd);
  // World pose of every link of the description at (q_a, base pose). Size preset. No allocation.
  void link_poses(const double* q, const BaseKinematics& base,
                  std::vector<Eigen::Isometry3d>& poses);

  [[nodiscard]] std::size_t channel_count() const { return arm_qpos_.size(); }
  [[nodiscard]] int body_count() const;  // MuJoCo's bodies, world included, after fusing
  [[nodiscard]] const std::string& xml() const { return xml_; }

 private:
  void load(const double* q, const double* qd, const BaseKinematics& base);

  std::string xml_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int base_qpos_[3] = {};  // x, y, yaw
  int base_dof_[3] = {};
  std::vector<int> arm_qpos_, arm_dof_;  // per channel
  std::vector<int> link_body_;           // MuJoCo body carrying each link
  std::vector<Eigen::Isometry3d> link_in_body_;
  std::vector<double> bias_, full_mass_;  // M [q''_b; 0] + C - g (nv), M (nv * nv)
  Eigen::MatrixXd drive_matrix_;
  Eigen::VectorXd drive_rhs_;
  Eigen::LLT<Eigen::MatrixXd> cholesky_;
};

}  // namespace simtune::mobile_manipulator
