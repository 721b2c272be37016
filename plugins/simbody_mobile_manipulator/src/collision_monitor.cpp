#include "collision_monitor.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace simtune::mobile_manipulator {
namespace {

// Each link's rigid group: the nearest ancestor-or-self link reached through a movable joint.
std::vector<int> rigid_groups(const RobotDescription& robot) {
  std::vector<int> group(robot.links.size(), -1);
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    int link = static_cast<int>(l);
    while (robot.links[link].parent_joint >= 0 &&
           robot.joints[robot.links[link].parent_joint].type == Joint::Type::kFixed) {
      link = robot.joints[robot.links[link].parent_joint].parent_link;
    }
    group[l] = link;
  }
  return group;
}

std::shared_ptr<fcl::CollisionGeometry<double>> make_geometry(const CollisionShape& s) {
  switch (s.kind) {
    case CollisionShape::Kind::kBox:
      return std::make_shared<fcl::Box<double>>(s.size.x(), s.size.y(), s.size.z());
    case CollisionShape::Kind::kCylinder:
      return std::make_shared<fcl::Cylinder<double>>(s.size.x(), s.size.y());
    case CollisionShape::Kind::kSphere:
      return std::make_shared<fcl::Sphere<double>>(s.size.x());
  }
  return nullptr;
}

double bounding_radius(const CollisionShape& s) {
  switch (s.kind) {
    case CollisionShape::Kind::kBox:
      return 0.5 * s.size.norm();
    case CollisionShape::Kind::kCylinder:
      return std::hypot(s.size.x(), 0.5 * s.size.y());
    case CollisionShape::Kind::kSphere:
      return s.size.x();
  }
  return 0;
}

}  // namespace

CollisionMonitor::CollisionMonitor(const RobotDescription& robot) {
  for (const auto& l : robot.links) link_names_.push_back(l.name);
  const std::vector<int> group = rigid_groups(robot);
  auto parent_group = [&](int g) {
    const int pj = robot.links[g].parent_joint;
    return pj < 0 ? -1 : group[robot.joints[pj].parent_link];
  };
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    for (const auto& geometry : robot.links[l].shapes) {
      Shape s;
      s.link = static_cast<int>(l);
      s.geometry = geometry;
      s.object = std::make_unique<fcl::CollisionObject<double>>(make_geometry(geometry));
      s.bounding_radius = bounding_radius(geometry);
      shapes_.push_back(std::move(s));
    }
  }
  for (std::size_t a = 0; a < shapes_.size(); ++a) {
    const int ga = group[shapes_[a].link];
    if (ga != group[robot.root_link]) floor_shapes_.push_back(static_cast<int>(a));
    for (std::size_t b = a + 1; b < shapes_.size(); ++b) {
      const int gb = group[shapes_[b].link];
      if (ga == gb || parent_group(ga) == gb || parent_group(gb) == ga) continue;
      pairs_.push_back({static_cast<int>(a), static_cast<int>(b), 0});
    }
  }
  order_.reserve(pairs_.size());
  for (auto& p : pairs_) order_.push_back(&p);
  first_a_.reserve(64);
  first_b_.reserve(64);
}

CollisionMonitor::~CollisionMonitor() = default;

std::vector<std::string> CollisionMonitor::pair_names() const {
  std::vector<std::string> out;
  for (const auto& p : pairs_) {
    out.push_back(link_names_[shapes_[p.a].link] + ":" + link_names_[shapes_[p.b].link]);
  }
  for (int s : floor_shapes_) out.push_back(link_names_[shapes_[s].link] + ":floor");
  return out;
}

void CollisionMonitor::reset() {
  min_clearance_ = 1e300;
  contact_ = false;
  first_contact_time_ = -1;
  first_a_.clear();
  first_b_.clear();
}

double CollisionMonitor::floor_clearance(const Shape& s, const Eigen::Isometry3d& pose) const {
  // Lowest point of the shape above z = 0, exactly, from its world pose.
  const Eigen::Vector3d c = pose.translation();
  const Eigen::Matrix3d& r = pose.linear();
  switch (s.geometry.kind) {
    case CollisionShape::Kind::kBox: {
      double reach = 0;
      for (int i = 0; i < 3; ++i) reach += std::abs(r(2, i)) * 0.5 * s.geometry.size[i];
      return c.z() - reach;
    }
    case CollisionShape::Kind::kCylinder: {
      const double az = std::abs(r(2, 2));
      const double radial = std::sqrt(std::max(0.0, 1.0 - az * az));
      return c.z() - az * 0.5 * s.geometry.size.y() - radial * s.geometry.size.x();
    }
    case CollisionShape::Kind::kSphere:
      return c.z() - s.geometry.size.x();
  }
  return 1e300;
}

double CollisionMonitor::check(double time, const std::vector<Eigen::Isometry3d>& link_poses) {
  // FCL's GJK asserts (aborts the process) on a simplex built from NaN support points, which a
  // diverged state gives (found by the URDF fuzzer: a CoM 4e8 m off its link). Such poses have no
  // clearance; nothing is recorded and FCL is not called.
  for (const auto& s : shapes_) {
    if (!link_poses[s.link].matrix().allFinite()) return std::numeric_limits<double>::quiet_NaN();
  }
  double clearance = 1e300;
  int closest_a = -1, closest_b = -1;  // shape indices; b = -1 means the floor
  for (auto& s : shapes_) {
    const Eigen::Isometry3d pose = link_poses[s.link] * s.geometry.origin;
    s.object->setTransform(pose);
    s.object->computeAABB();
    s.world_center = pose.translation();
  }
  for (int index : floor_shapes_) {
    const Shape& s = shapes_[index];
    const double d = floor_clearance(s, link_poses[s.link] * s.geometry.origin);
    if (d < clearance) {
      clearance = d;
      closest_a = index;
      closest_b = -1;
    }
  }
  // Exact distances only where the bounding spheres could beat the best distance found so far.
  for (auto& p : pairs_) {
    p.lower_bound = (shapes_[p.a].world_center - shapes_[p.b].world_center).norm() -
                    shapes_[p.a].bounding_radius - shapes_[p.b].bounding_radius;
  }
  std::sort(order_.begin(), order_.end(),
            [](const Pair* x, const Pair* y) { return x->lower_bound < y->lower_bound; });
  fcl::DistanceRequest<double> request;
  request.enable_signed_distance = true;
  request.enable_nearest_points = false;
  fcl::DistanceResult<double> result;
  for (const Pair* p : order_) {
    if (p->lower_bound >= clearance) break;
    result.clear();
    try {
      fcl::distance(shapes_[p->a].object.get(), shapes_[p->b].object.get(), request, result);
    } catch (const std::exception&) {
      // FCL 0.7's signed distance throws std::logic_error ("Cannot compute face normal for a
      // degenerate (zero-area) triangle") in its penetration step, which it enters only for shapes
      // its GJK found overlapping (found by the URDF fuzzer: two overlapping, nearly coaxial
      // cylinders). The pair is in contact; its depth is unknown and recorded as 0. Nothing is
      // allocated on the path without a throw.
      result.min_distance = 0;
    }
    if (result.min_distance < clearance) {
      clearance = result.min_distance;
      closest_a = p->a;
      closest_b = p->b;
    }
  }
  min_clearance_ = std::min(min_clearance_, clearance);
  if (clearance <= 0 && !contact_) {
    contact_ = true;
    first_contact_time_ = time;
    // assign() into reserved strings: names are short, so this does not allocate.
    first_a_.assign(link_names_[shapes_[closest_a].link]);
    first_b_.assign(closest_b < 0 ? std::string_view("floor")
                                  : std::string_view(link_names_[shapes_[closest_b].link]));
  }
  return clearance;
}

}  // namespace simtune::mobile_manipulator
