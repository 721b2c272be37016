#include "robot_description.hpp"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "simtune/error.hpp"
#include "simtune/input_reader.hpp"

namespace simtune::mobile_manipulator {
namespace {

std::string format_number(double v) { return InputReader::number_text(v); }

std::string read_text(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec) {  // says why: "No such file or directory", "Too many levels of symbolic links", ...
    throw ParameterError("model", "cannot open URDF file '" + path + "': " + ec.message());
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ParameterError("model", "URDF file '" + path + "' is not a regular file");
  }
  std::ifstream in(path);
  if (!in) throw ParameterError("model", "cannot open URDF file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// urdfdom reports through console_bridge and, for some errors (a mass of "nan", an unparsable
// number), logs them and goes on with a default: every error it logs is collected here and
// makes the file invalid. console_bridge's handler is process-wide, hence the lock.
class UrdfdomErrors final : public console_bridge::OutputHandler {
 public:
  UrdfdomErrors() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~UrdfdomErrors() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomErrors(const UrdfdomErrors&) = delete;
  UrdfdomErrors& operator=(const UrdfdomErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages_.push_back(text);
  }
  [[nodiscard]] const std::vector<std::string>& messages() const { return messages_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::vector<std::string> messages_;
};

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

// "path:line" (or "path" when the line is not known).
std::string located(const std::string& path, int line) {
  // Built by appending: ":" + to_string(line) trips GCC 12's false -Wrestrict (GCC bug 105329).
  std::string where = path;
  if (line > 0) {
    where += ':';
    where += std::to_string(line);
  }
  return where;
}

// Where urdfdom's messages point: "path:line: joint 'name'" (or link) for the first name it wrote
// in brackets ("[name]") that is a joint or link of the file, else just the path.
std::string locate_messages(const std::string& path, const std::string& text,
                            const std::vector<std::string>& messages) {
  for (const auto& m : messages) {
    for (std::size_t open = m.find('['); open != std::string::npos; open = m.find('[', open + 1)) {
      const std::size_t close = m.find(']', open);
      if (close == std::string::npos) break;
      const std::string name = m.substr(open + 1, close - open - 1);
      if (const int line = line_of_joint(text, name); line > 0)
        return located(path, line) + ": joint '" + name + "'";
      if (const int line = line_of_link(text, name); line > 0)
        return located(path, line) + ": link '" + name + "'";
    }
  }
  return path;
}

std::string joined(const std::vector<std::string>& messages) {
  std::string out;
  for (const auto& m : messages) out += (out.empty() ? "" : "; ") + m;
  return out;
}

// Upper bounds for a link's mass and principal moments: far above any robot (the MiR100 base is
// 77 kg), far below where Simbody's products of masses and inertias overflow (1e300 did).
constexpr double kMaxMass = 1e6;     // [kg]
constexpr double kMaxInertia = 1e6;  // [kg*m^2]

// Mass properties no rigid body has are refused here, naming the link: Simbody would refuse them
// later with an assertion that blames itself ("Internal bug detected: Mass is zero but inertia is
// nonzero"), or an inertia whose principal moments break the triangle inequality (found by
// tests/fuzz).
void check_inertial(const std::string& path, const std::string& text, const std::string& link,
                    const Inertial& in) {
  const std::string where = located(path, line_of_link(text, link)) + ": link '" + link + "'";
  if (!std::isfinite(in.mass) || in.mass <= 0 || in.mass > kMaxMass) {
    std::ostringstream value;
    value << in.mass;
    throw ParameterError("model", where + " has mass " + value.str() +
                                      " kg; an <inertial> needs a finite mass in (0, 1e6] kg "
                                      "(remove the <inertial> for a massless link)");
  }
  if (!in.com.allFinite() || !in.inertia_about_com.allFinite()) {
    throw ParameterError("model", where + " has a non-finite inertial origin or inertia");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(in.inertia_about_com);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  const double slop = 1e-9 * std::max(moments.cwiseAbs().sum(), 1e-300);
  if (solver.info() != Eigen::Success || !(moments[0] > 0) || moments[2] > kMaxInertia ||
      moments[0] + moments[1] < moments[2] - slop) {
    std::ostringstream found;
    found << moments[0] << ", " << moments[1] << ", " << moments[2];
    throw ParameterError("model", where + " has an inertia with principal moments " + found.str() +
                                      " kg*m^2; a rigid body's are > 0 (positive definite), at "
                                      "most 1e6 and each at most the sum of the other two");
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

void set_box_payload(Link& link, double mass, const Eigen::Vector3d& com,
                     const Eigen::Vector3d& size) {
  const double x2 = size.x() * size.x(), y2 = size.y() * size.y(), z2 = size.z() * size.z();
  link.inertial.mass = mass;
  link.inertial.com = com;
  link.inertial.inertia_about_com =
      Eigen::Vector3d(mass * (y2 + z2) / 12, mass * (x2 + z2) / 12, mass * (x2 + y2) / 12)
          .asDiagonal();
  link.shapes.clear();
  if (size.x() > 0 && size.y() > 0 && size.z() > 0) {
    CollisionShape box;
    box.kind = CollisionShape::Kind::kBox;
    box.size = size;
    box.origin.translation() = com;
    link.shapes.push_back(box);
  }
}

int RobotDescription::find_link(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// urdfdom builds the tree with a map from child to parent, so a link that is the child of two
// joints keeps only one parent and a loop goes unnoticed; it then walks nothing but the root's
// subtree. Both are refused here, before the walk, with the joint's or link's line.
void check_tree(const std::string& path, const std::string& text,
                const urdf::ModelInterface& model) {
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint
  for (const auto& [name, joint] : model.joints_) {
    if (!joint) continue;
    if (joint->child_link_name == joint->parent_link_name) {
      throw ParameterError("model", located(path, line_of_joint(text, name)) + ": joint '" + name +
                                        "' has link '" + joint->child_link_name +
                                        "' as both parent and child (a kinematic loop)");
    }
    const auto [it, fresh] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!fresh) {
      // Name the joint written later in the file: the one that closes the loop.
      const int first = line_of_joint(text, it->second), second = line_of_joint(text, name);
      const std::string& later = second >= first ? name : it->second;
      const std::string& earlier = second >= first ? it->second : name;
      throw ParameterError(
          "model", located(path, std::max(first, second)) + ": joint '" + later + "' makes link '" +
                       joint->child_link_name + "' the child of a second joint (after '" + earlier +
                       "'), a kinematic loop; a URDF is a tree: each link is the child of at "
                       "most one joint");
    }
  }
}

}  // namespace

RobotDescription load_robot_description(const std::string& path) {
  const std::string text = read_text(path);
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> urdfdom_errors;
  {
    UrdfdomErrors capture;
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      urdfdom_errors = capture.messages();
      urdfdom_errors.emplace_back(e.what());
    }
    if (urdfdom_errors.empty()) urdfdom_errors = capture.messages();
  }
  if (!model || !urdfdom_errors.empty()) {
    throw ParameterError(
        "model", locate_messages(path, text, urdfdom_errors) + ": not a valid URDF" +
                     (urdfdom_errors.empty() ? std::string(" (urdfdom could not parse the XML)")
                                             : " (urdfdom: " + joined(urdfdom_errors) + ")"));
  }
  // urdfdom links parents and children by shared_ptr: a kinematic loop (refused by check_tree)
  // leaves a cycle that would never be freed. Cut every tree pointer when this function returns.
  struct CutTreePointers {
    urdf::ModelInterface& model;
    ~CutTreePointers() {
      for (auto& [name, link] : model.links_) {
        if (!link) continue;
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
    }
  } cut{*model};
  check_tree(path, text, *model);
  RobotDescription robot;
  robot.name = model->getName();
  robot.file = path;

  const auto add_link = [&](const urdf::Link& link, int parent_joint) {
    Link out;
    out.name = link.name;
    out.parent_joint = parent_joint;
    if (link.inertial) {
      const auto& in = *link.inertial;
      const Eigen::Isometry3d frame = to_isometry(in.origin);
      Eigen::Matrix3d principal;
      principal << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      out.inertial.mass = in.mass;
      out.inertial.com = frame.translation();
      out.inertial.inertia_about_com = frame.linear() * principal * frame.linear().transpose();
      check_inertial(path, text, link.name, out.inertial);
    }
    for (const auto& collision : link.collision_array) {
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
      // urdfdom reads any number; a shape of negative or non-finite size has no geometry (FCL
      // would measure clearances to it all the same).
      const int used = shape.kind == CollisionShape::Kind::kBox        ? 3
                       : shape.kind == CollisionShape::Kind::kCylinder ? 2
                                                                       : 1;
      for (int k = 0; k < used; ++k)
        if (!(std::isfinite(shape.size[k]) && shape.size[k] > 0))
          throw ParameterError(
              "model",
              located(path, line_of_link(text, link.name)) + ": link '" + link.name +
                  "' has a collision " +
                  (shape.kind == CollisionShape::Kind::kBox        ? "box of size "
                   : shape.kind == CollisionShape::Kind::kCylinder ? "cylinder of "
                                                                   : "sphere of ") +
                  (shape.kind == CollisionShape::Kind::kBox
                       ? format_number(shape.size[0]) + " " + format_number(shape.size[1]) + " " +
                             format_number(shape.size[2])
                       : (shape.kind == CollisionShape::Kind::kCylinder
                              ? "radius " + format_number(shape.size[0]) + " and length " +
                                    format_number(shape.size[1])
                              : "radius " + format_number(shape.size[0]))) +
                  " m; sizes must be finite and > 0");
      out.shapes.push_back(shape);
    }
    robot.links.push_back(std::move(out));
    return static_cast<int>(robot.links.size()) - 1;
  };

  const auto add_joint = [&](const urdf::Joint& joint, int parent_link) {
    Joint j;
    j.name = joint.name;
    if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
      j.type = Joint::Type::kRevolute;
    } else if (joint.type == urdf::Joint::FIXED) {
      j.type = Joint::Type::kFixed;
    } else {
      throw ParameterError("model", located(path, line_of_joint(text, joint.name)) + ": joint '" +
                                        joint.name + "' has type '" + joint_type_name(joint.type) +
                                        "'; supported joint types: revolute, continuous, fixed");
    }
    j.parent_link = parent_link;
    j.origin = to_isometry(joint.parent_to_joint_origin_transform);
    if (j.type == Joint::Type::kRevolute) {
      Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (axis.norm() < 1e-12) {
        throw ParameterError("model", path + ": joint '" + joint.name + "' has a zero axis");
      }
      j.axis = axis.normalized();
      if (joint.limits) {
        j.effort = joint.limits->effort;
        // 0 means "not given" (urdfdom's default); a negative or non-finite limit is a mistake,
        // not a missing one.
        if (!std::isfinite(j.effort) || j.effort < 0)
          throw ParameterError("model", located(path, line_of_joint(text, joint.name)) +
                                            ": joint '" + joint.name + "' has effort limit " +
                                            format_number(j.effort) +
                                            " N m; allowed: a finite number > 0 (or none)");
        j.velocity = joint.limits->velocity > 0 ? joint.limits->velocity : 1e300;
        if (joint.type == urdf::Joint::REVOLUTE) {
          j.lower = joint.limits->lower;
          j.upper = joint.limits->upper;
          if (!(j.lower < j.upper)) {
            throw ParameterError(
                "model", path + ": joint '" + joint.name + "' has lower limit >= upper limit");
          }
        }
      }
    }
    if (j.type == Joint::Type::kRevolute)
      robot.actuated_joints.push_back(static_cast<int>(robot.joints.size()));
    robot.joints.push_back(j);
    return static_cast<int>(robot.joints.size()) - 1;
  };

  // Depth-first from the root, every joint right before its child's subtree (so after the joint
  // of its parent link), with an explicit stack: a long chain cannot overflow the call stack.
  struct Pending {
    const urdf::Joint* joint;
    int parent_link;
  };
  std::vector<Pending> stack;
  const auto push_children = [&](const urdf::Link& link, int link_index) {
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it)
      stack.push_back({it->get(), link_index});
  };
  const auto root = model->getRoot();
  push_children(*root, add_link(*root, -1));
  while (!stack.empty()) {
    const Pending next = stack.back();
    stack.pop_back();
    const int joint_index = add_joint(*next.joint, next.parent_link);
    const auto child = model->getLink(next.joint->child_link_name);
    robot.joints[joint_index].child_link = static_cast<int>(robot.links.size());
    push_children(*child, add_link(*child, joint_index));
  }
  std::set<std::string> reached;
  for (const auto& l : robot.links) reached.insert(l.name);
  for (const auto& [name, link] : model->links_) {
    if (reached.count(name) == 0) {
      throw ParameterError("model", located(path, line_of_link(text, name)) + ": link '" + name +
                                        "' is not connected to the root link '" + root->name +
                                        "' (its joints form a loop apart from the tree)");
    }
  }
  robot.root_link = 0;
  return robot;
}

}  // namespace simtune::mobile_manipulator
