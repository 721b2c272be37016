#include "robot_description.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "simtune/error.hpp"

namespace simtune::mobile_manipulator {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError("model", "cannot open URDF file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// urdfdom does not report positions, so find the line of `<joint name="...">` in the text.
int line_of_joint(const std::string& text, const std::string& joint_name) {
  for (const char quote : {'"', '\''}) {
    const std::string needle = std::string("name=") + quote + joint_name + quote;
    std::size_t pos = 0;
    while ((pos = text.find(needle, pos)) != std::string::npos) {
      const std::size_t tag = text.rfind('<', pos);
      if (tag != std::string::npos && text.compare(tag, 6, "<joint") == 0) {
        return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
      }
      pos += needle.size();
    }
  }
  return 0;
}

// The line of `<link name="...">` in the text (0 when not found).
int line_of_link(const std::string& text, const std::string& link_name) {
  for (const char quote : {'"', '\''}) {
    const std::string needle = std::string("name=") + quote + link_name + quote;
    std::size_t pos = 0;
    while ((pos = text.find(needle, pos)) != std::string::npos) {
      const std::size_t tag = text.rfind('<', pos);
      if (tag != std::string::npos && text.compare(tag, 5, "<link") == 0) {
        return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
      }
      pos += needle.size();
    }
  }
  return 0;
}

// Mass properties no rigid body has are refused here, naming the link: Simbody would refuse them
// later with an assertion that blames itself ("Internal bug detected: Mass is zero but inertia is
// nonzero"), or an inertia whose principal moments break the triangle inequality (found by
// tests/fuzz).
void check_inertial(const std::string& path, const std::string& text, const std::string& link,
                    const Inertial& in) {
  const int line = line_of_link(text, link);
  // Built by appending: ":" + to_string(line) trips GCC 12's false -Wrestrict (GCC bug 105329).
  std::string where = path;
  if (line > 0) {
    where += ':';
    where += std::to_string(line);
  }
  where += ": link '" + link + "'";
  if (!std::isfinite(in.mass) || in.mass < 0) {
    throw ParameterError("model", where + " has mass " + std::to_string(in.mass) +
                                      "; a mass is a finite number >= 0 kg");
  }
  if (!in.com.allFinite() || !in.inertia_about_com.allFinite()) {
    throw ParameterError("model", where + " has a non-finite inertial origin or inertia");
  }
  if (in.mass == 0) {
    if (!in.inertia_about_com.isZero(0)) {
      throw ParameterError("model", where +
                                        " has an inertia but no mass; give <mass value> > 0 "
                                        "or remove the <inertia>");
    }
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(in.inertia_about_com);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  const double slop = 1e-9 * std::max(moments.cwiseAbs().sum(), 1e-300);
  if (solver.info() != Eigen::Success || moments[0] < -slop ||
      moments[0] + moments[1] < moments[2] - slop) {
    throw ParameterError(
        "model", where + " has an inertia with principal moments " + std::to_string(moments[0]) +
                     ", " + std::to_string(moments[1]) + ", " + std::to_string(moments[2]) +
                     " kg*m^2; a rigid body's are >= 0 and each at most the "
                     "sum of the other two");
  }
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  x.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return x;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

}  // namespace

int RobotDescription::find_link(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

RobotDescription load_robot_description(const std::string& path) {
  const std::string text = read_text(path);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) {
    throw ParameterError("model", "'" + path +
                                      "' is not a valid URDF (urdfdom could not parse it; check "
                                      "the XML, link/joint names and the single root link)");
  }
  RobotDescription robot;
  robot.name = model->getName();
  robot.file = path;

  // Depth-first from the root so that every joint comes after the joint of its parent link.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit =
      [&](const urdf::LinkConstSharedPtr& link, int parent_joint) {
        Link out;
        out.name = link->name;
        out.parent_joint = parent_joint;
        if (link->inertial) {
          const auto& in = *link->inertial;
          const Eigen::Isometry3d frame = to_isometry(in.origin);
          Eigen::Matrix3d principal;
          principal << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          out.inertial.mass = in.mass;
          out.inertial.com = frame.translation();
          out.inertial.inertia_about_com = frame.linear() * principal * frame.linear().transpose();
          check_inertial(path, text, link->name, out.inertial);
        }
        for (const auto& collision : link->collision_array) {
          if (!collision || !collision->geometry) continue;
          CollisionShape shape;
          shape.origin = to_isometry(collision->origin);
          switch (collision->geometry->type) {
            case urdf::Geometry::BOX: {
              const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
              shape.kind = CollisionShape::Kind::kBox;
              shape.size = {box.dim.x, box.dim.y, box.dim.z};
              break;
            }
            case urdf::Geometry::CYLINDER: {
              const auto& cyl = static_cast<const urdf::Cylinder&>(*collision->geometry);
              shape.kind = CollisionShape::Kind::kCylinder;
              shape.size = {cyl.radius, cyl.length, 0};
              break;
            }
            case urdf::Geometry::SPHERE: {
              const auto& sphere = static_cast<const urdf::Sphere&>(*collision->geometry);
              shape.kind = CollisionShape::Kind::kSphere;
              shape.size = {sphere.radius, 0, 0};
              break;
            }
            default:
              // Meshes are not monitored: the clearance monitor works with primitive shapes only.
              continue;
          }
          out.shapes.push_back(shape);
        }
        const int link_index = static_cast<int>(robot.links.size());
        robot.links.push_back(std::move(out));

        for (const auto& joint : link->child_joints) {
          Joint j;
          j.name = joint->name;
          if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
            j.type = Joint::Type::kRevolute;
          } else if (joint->type == urdf::Joint::FIXED) {
            j.type = Joint::Type::kFixed;
          } else {
            const int line = line_of_joint(text, joint->name);
            throw ParameterError("model",
                                 path + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                                     ": joint '" + joint->name + "' has type '" +
                                     joint_type_name(joint->type) +
                                     "'; supported joint types: revolute, continuous, fixed");
          }
          j.parent_link = link_index;
          j.origin = to_isometry(joint->parent_to_joint_origin_transform);
          if (j.type == Joint::Type::kRevolute) {
            Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
            if (axis.norm() < 1e-12) {
              throw ParameterError("model", path + ": joint '" + joint->name + "' has a zero axis");
            }
            j.axis = axis.normalized();
            if (joint->limits) {
              j.effort = joint->limits->effort;
              j.velocity = joint->limits->velocity > 0 ? joint->limits->velocity : 1e300;
              if (joint->type == urdf::Joint::REVOLUTE) {
                j.lower = joint->limits->lower;
                j.upper = joint->limits->upper;
                if (!(j.lower < j.upper)) {
                  throw ParameterError("model", path + ": joint '" + joint->name +
                                                    "' has lower limit >= upper limit");
                }
              }
            }
          }
          const int joint_index = static_cast<int>(robot.joints.size());
          if (j.type == Joint::Type::kRevolute) robot.actuated_joints.push_back(joint_index);
          robot.joints.push_back(j);
          const auto child = model->getLink(joint->child_link_name);
          robot.joints[joint_index].child_link = static_cast<int>(robot.links.size());
          visit(child, joint_index);
        }
      };
  visit(model->getRoot(), -1);
  robot.root_link = 0;
  return robot;
}

}  // namespace simtune::mobile_manipulator
