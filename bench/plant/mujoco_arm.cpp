#include "mujoco_arm.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace simtune::mobile_manipulator {
namespace {

constexpr const char* kBaseJoints[3] = {"simtune_base_x", "simtune_base_y", "simtune_base_yaw"};

std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void write_inertial(std::ostream& out, const Inertial& in) {
  if (!(in.mass > 0)) return;  // a massless link contributes nothing
  const Eigen::Matrix3d& i = in.inertia_about_com;
  out << "<inertial pos=\"" << in.com.x() << ' ' << in.com.y() << ' ' << in.com.z() << "\" mass=\""
      << in.mass << "\" fullinertia=\"" << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' '
      << i(0, 1) << ' ' << i(0, 2) << ' ' << i(1, 2) << "\"/>\n";
}

}  // namespace

std::string mujoco_xml(const RobotDescription& robot, const std::vector<double>& rotor_inertia,
                       double gravity) {
  std::ostringstream out;
  out.precision(17);
  out << "<mujoco model=\"" << escaped(robot.name) << "\">\n"
      << "<compiler angle=\"radian\" fusestatic=\"true\" inertiafromgeom=\"false\"/>\n"
      << "<option timestep=\"0.001\" gravity=\"0 0 " << -gravity << "\" integrator=\"RK4\">\n"
      << "<flag contact=\"disable\" limit=\"disable\" frictionloss=\"disable\"/>\n"
      << "</option>\n<worldbody>\n";
  std::vector<std::vector<int>> children(robot.links.size());
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    children[robot.joints[j].parent_link].push_back(static_cast<int>(j));
  }
  // Depth-first, so that every body is written inside its parent's element.
  auto write_link = [&](auto&& self, int link) -> void {
    write_inertial(out, robot.links[link].inertial);
    for (const int ji : children[link]) {
      const Joint& j = robot.joints[ji];
      const Eigen::Quaterniond r(j.origin.linear());
      const Eigen::Vector3d p = j.origin.translation();
      out << "<body name=\"" << escaped(robot.links[j.child_link].name) << "\" pos=\"" << p.x()
          << ' ' << p.y() << ' ' << p.z() << "\" quat=\"" << r.w() << ' ' << r.x() << ' ' << r.y()
          << ' ' << r.z() << "\">\n";
      if (j.type == Joint::Type::kRevolute) {
        std::size_t channel = 0;
        while (robot.actuated_joints[channel] != ji) ++channel;
        out << "<joint name=\"" << escaped(j.name) << "\" type=\"hinge\" axis=\"" << j.axis.x()
            << ' ' << j.axis.y() << ' ' << j.axis.z() << "\" armature=\""
            << rotor_inertia.at(channel) << "\" limited=\"false\"";
        if (j.lower > -1e299 && j.upper < 1e299) {
          out << " range=\"" << j.lower << ' ' << j.upper << '"';
        }
        out << "/>\n";
      }
      self(self, j.child_link);
      out << "</body>\n";
    }
  };
  out << "<body name=\"" << escaped(robot.links[robot.root_link].name) << "\">\n"
      << "<joint name=\"" << kBaseJoints[0] << "\" type=\"slide\" axis=\"1 0 0\"/>\n"
      << "<joint name=\"" << kBaseJoints[1] << "\" type=\"slide\" axis=\"0 1 0\"/>\n"
      << "<joint name=\"" << kBaseJoints[2] << "\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  write_link(write_link, robot.root_link);
  out << "</body>\n</worldbody>\n</mujoco>\n";
  return out.str();
}

MujocoArm::MujocoArm(const RobotDescription& robot, const std::vector<double>& rotor_inertia,
                     double gravity)
    : xml_(mujoco_xml(robot, rotor_inertia, gravity)) {
  const char* file = "simtune_arm.xml";
  const auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml_.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot make the model file in its virtual file system");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], xml_.data(), xml_.size());
  char error[1000] = "";
  model_ = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model_ == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + error);
  data_ = mj_makeData(model_);

  auto joint = [&](const std::string& name) {
    const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw std::runtime_error("MuJoCo: joint '" + name + "' is not in the model");
    return id;
  };
  for (int b = 0; b < 3; ++b) {
    base_qpos_[b] = model_->jnt_qposadr[joint(kBaseJoints[b])];
    base_dof_[b] = model_->jnt_dofadr[joint(kBaseJoints[b])];
  }
  for (const int ji : robot.actuated_joints) {
    arm_qpos_.push_back(model_->jnt_qposadr[joint(robot.joints[ji].name)]);
    arm_dof_.push_back(model_->jnt_dofadr[joint(robot.joints[ji].name)]);
  }
  // Links fused by the compiler ride on the nearest ancestor reached through a movable joint.
  link_body_.assign(robot.links.size(), -1);
  link_in_body_.assign(robot.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const int pj = robot.links[l].parent_joint;
    if (pj >= 0 && robot.joints[pj].type == Joint::Type::kFixed) {
      const int parent = robot.joints[pj].parent_link;
      link_body_[l] = link_body_[parent];
      link_in_body_[l] = link_in_body_[parent] * robot.joints[pj].origin;
    } else {
      link_body_[l] = mj_name2id(model_, mjOBJ_BODY, robot.links[l].name.c_str());
      if (link_body_[l] < 0) {
        throw std::runtime_error("MuJoCo: body '" + robot.links[l].name + "' is not in the model");
      }
    }
  }
  const auto nv = static_cast<std::size_t>(model_->nv);
  const auto n = static_cast<Eigen::Index>(arm_dof_.size());
  bias_.assign(nv, 0.0);
  full_mass_.assign(nv * nv, 0.0);
  drive_matrix_.resize(n, n);
  drive_rhs_.resize(n);
  cholesky_.compute(Eigen::MatrixXd::Identity(n, n));  // sizes its storage once
}

MujocoArm::~MujocoArm() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int MujocoArm::body_count() const { return model_->nbody; }

void MujocoArm::load(const double* q, const double* qd, const BaseKinematics& base) {
  mjtNum* qpos = data_->qpos;
  qpos[base_qpos_[0]] = base.pose.x;
  qpos[base_qpos_[1]] = base.pose.y;
  qpos[base_qpos_[2]] = base.pose.yaw;
  for (std::size_t c = 0; c < arm_qpos_.size(); ++c) qpos[arm_qpos_[c]] = q[c];
  if (qd == nullptr) return;
  mjtNum* qvel = data_->qvel;
  qvel[base_dof_[0]] = base.vx;
  qvel[base_dof_[1]] = base.vy;
  qvel[base_dof_[2]] = base.yaw_rate;
  for (std::size_t c = 0; c < arm_dof_.size(); ++c) qvel[arm_dof_[c]] = qd[c];
}

bool MujocoArm::accelerations(const double* q, const double* qd, const BaseKinematics& base,
                              const double* joint_force, double* qdd) {
  load(q, qd, base);
  // Only the stages these equations need (mj_fwdPosition and mj_fwdVelocity would add the
  // factorisation of the whole M, collision, constraint and passive-force stages).
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  mj_crb(model_, data_);  // M with the armature on the arm's diagonal
  mj_comVel(model_, data_);
  // Inverse dynamics with the arm's accelerations zero and the base's prescribed:
  // M [q''_b; 0] + C - g, the bias of the arm's equations.
  mjtNum* qacc = data_->qacc;
  for (int i = 0; i < model_->nv; ++i) qacc[i] = 0;
  qacc[base_dof_[0]] = base.ax;
  qacc[base_dof_[1]] = base.ay;
  qacc[base_dof_[2]] = base.yaw_acceleration;
  mj_rne(model_, data_, 1, bias_.data());
  mj_fullM(model_, full_mass_.data(), data_->qM);
  const std::size_t n = arm_dof_.size();
  const auto nv = static_cast<std::size_t>(model_->nv);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ei = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < n; ++j) {
      drive_matrix_(ei, static_cast<Eigen::Index>(j)) =
          full_mass_[static_cast<std::size_t>(arm_dof_[i]) * nv +
                     static_cast<std::size_t>(arm_dof_[j])];
    }
    drive_rhs_(ei) = joint_force[i] - bias_[static_cast<std::size_t>(arm_dof_[i])];
  }
  cholesky_.compute(drive_matrix_);
  if (cholesky_.info() != Eigen::Success) return false;
  cholesky_.solveInPlace(drive_rhs_);
  for (std::size_t i = 0; i < n; ++i) qdd[i] = drive_rhs_(static_cast<Eigen::Index>(i));
  return true;
}

void MujocoArm::link_poses(const double* q, const BaseKinematics& base,
                           std::vector<Eigen::Isometry3d>& poses) {
  load(q, nullptr, base);
  mj_kinematics(model_, data_);
  for (std::size_t l = 0; l < poses.size(); ++l) {
    const int b = link_body_[l];
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) body.linear()(r, c) = data_->xmat[9 * b + 3 * r + c];
      body.translation()(r) = data_->xpos[3 * b + r];
    }
    poses[l] = body * link_in_body_[l];
  }
}

}  // namespace simtune::mobile_manipulator
