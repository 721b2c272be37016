#pragma once
// Clearance monitoring with FCL: the primitive collision shapes of every link, checked pairwise
// (self-collision, except links in the same rigid group or in adjacent groups, where a group is a
// set of links joined by fixed joints) and against the floor plane z = 0 (every group except the
// root's, which stands on it). Records the smallest clearance of the episode and the first
// contact. Does not allocate after construction.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "robot_description.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
}

namespace simtune::mobile_manipulator {

class CollisionMonitor {
 public:
  explicit CollisionMonitor(const RobotDescription& robot);
  ~CollisionMonitor();
  CollisionMonitor(const CollisionMonitor&) = delete;
  CollisionMonitor& operator=(const CollisionMonitor&) = delete;

  void reset();
  // Updates every shape from the links' world poses and returns the current clearance [m]
  // (negative: penetration depth). Records the episode minimum and the first contact at `time`.
  // A non-finite pose (a diverged state) has no clearance: returns NaN and records nothing.
  double check(double time, const std::vector<Eigen::Isometry3d>& link_poses);

  [[nodiscard]] double min_clearance() const { return min_clearance_; }
  [[nodiscard]] bool in_contact() const { return contact_; }
  [[nodiscard]] double first_contact_time() const { return first_contact_time_; }
  // Names of the two bodies of the first contact ("floor" for the floor plane).
  [[nodiscard]] const std::string& first_contact_a() const { return first_a_; }
  [[nodiscard]] const std::string& first_contact_b() const { return first_b_; }
  [[nodiscard]] std::size_t pair_count() const { return pairs_.size(); }
  [[nodiscard]] std::size_t shape_count() const { return shapes_.size(); }
  // The link pairs monitored, as "a:b", for reports.
  [[nodiscard]] std::vector<std::string> pair_names() const;

 private:
  struct Shape {
    int link = -1;
    CollisionShape geometry;
    std::unique_ptr<fcl::CollisionObject<double>> object;
    double bounding_radius = 0;  // about the shape origin [m]
    Eigen::Vector3d world_center = Eigen::Vector3d::Zero();
  };
  struct Pair {
    int a = -1, b = -1;  // shape indices
    double lower_bound = 0;
  };
  double floor_clearance(const Shape& s, const Eigen::Isometry3d& pose) const;

  std::vector<std::string> link_names_;
  std::vector<Shape> shapes_;
  std::vector<Pair> pairs_;
  std::vector<int> floor_shapes_;
  std::vector<Pair*> order_;  // pairs sorted by lower bound at each check (preallocated)
  double min_clearance_ = 1e300;
  bool contact_ = false;
  double first_contact_time_ = -1;
  std::string first_a_, first_b_;
};

}  // namespace simtune::mobile_manipulator
