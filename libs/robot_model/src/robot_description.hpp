#pragma once
// A robot read from a URDF file (urdfdom), in a form that is independent of Simbody and FCL: links
// with inertials and simple collision shapes, joints in tree order (every joint after its parent
// link's joint). Only revolute, continuous and fixed joints are accepted.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace simtune::mobile_manipulator {

struct Inertial {
  double mass = 0;                                              // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                // [m] in the link frame
  Eigen::Matrix3d inertia_about_com = Eigen::Matrix3d::Zero();  // [kg*m^2], link-frame axes
};

struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: edge lengths; cylinder: (radius, length,
                                                   // 0) along the shape's z; sphere: (radius, 0, 0)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape frame in the link frame
};

struct Link {
  std::string name;
  Inertial inertial;  // zero mass when the URDF gives none
  std::vector<CollisionShape> shapes;
  int parent_joint = -1;  // index into RobotDescription::joints; -1 for the root
};

struct Joint {
  enum class Type { kRevolute, kFixed };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child joint frame in the parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint (= child link) frame
  double lower = -1e300;                            // [rad]; +-1e300 for continuous joints
  double upper = 1e300;
  double effort = 0;        // [N*m]; 0 when the URDF gives none
  double velocity = 1e300;  // [rad/s]
};

struct RobotDescription {
  std::string name;
  std::string file;
  std::vector<Link> links;
  std::vector<Joint> joints;  // tree order: parents before children
  int root_link = -1;
  std::vector<int> actuated_joints;  // revolute/continuous joints, in tree order (the channels)

  [[nodiscard]] int find_link(const std::string& link_name) const;  // -1 when absent
};

// Makes `link` a solid box payload: mass [kg], CoM [m] in the link frame, box edges [m] centred on
// the CoM (its inertia, and its collision box when every edge is > 0). Shared by the plant and
// the controllers' model (libs/robot_model/src/robot_model.hpp), so both read a payload alike.
void set_box_payload(Link& link, double mass, const Eigen::Vector3d& com,
                     const Eigen::Vector3d& size);

// Reads and checks a URDF. Throws simtune::ParameterError("model", ...) naming the file and, where
// it applies, the joint and its line (unsupported joint types, missing file, malformed XML).
RobotDescription load_robot_description(const std::string& path);

}  // namespace simtune::mobile_manipulator
