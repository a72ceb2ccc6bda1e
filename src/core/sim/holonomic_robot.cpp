#include "polyhedral_exploration/core/sim/holonomic_robot.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <stdexcept>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

struct SceneClearance::Tree {
  Triangles triangles;
  AabbTree tree;
};

SceneClearance::SceneClearance(const SceneMesh& scene) : tree_(std::make_unique<Tree>()) {
  auto point = [&scene](uint32_t v) {
    const Eigen::Vector3f& p = scene.vertices[v];
    return K::Point_3(p.x(), p.y(), p.z());
  };
  tree_->triangles.reserve(scene.triangles.size());
  for (const auto& t : scene.triangles) {
    tree_->triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
  }
  tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->tree.accelerate_distance_queries();
}

SceneClearance::~SceneClearance() = default;

double SceneClearance::distance(const Eigen::Vector3d& p) const {
  return std::sqrt(tree_->tree.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
}

void RobotConfig::validate() const {
  requireInRange("robot_radius", robot_radius, aboveRange(0.0, 5.0), "m");
  requireInRange("max_speed", max_speed, aboveRange(0.0, 100.0), "m/s");
  requireInRange("max_yaw_rate", max_yaw_rate, aboveRange(0.0, 3600.0), "deg/s");
  requireInRange("camera_pitch", camera_pitch, closedRange(-90.0, 90.0), "deg");
}

HolonomicRobot::HolonomicRobot(const RobotConfig& config, const RobotPose& start,
                               const SceneClearance& clearance)
    : config_(config), clearance_(clearance), pose_(start) {
  config_.validate();
  if (!start.position.allFinite() || !std::isfinite(start.yaw)) {
    throw std::invalid_argument("the robot's start is not finite");
  }
  const double free = clearance_.distance(start.position);
  if (free < config_.robot_radius) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "the robot's start (%g, %g, %g) lies %.3f m from the scene, less than "
                  "robot_radius %g m",
                  start.position.x(), start.position.y(), start.position.z(), free,
                  config_.robot_radius);
    throw std::invalid_argument(text);
  }
  pose_.yaw = wrapAngle(start.yaw);
}

void HolonomicRobot::follow(std::vector<Waypoint> path) {
  path_ = std::move(path);
  next_ = 0;
}

RobotStep HolonomicRobot::step(double dt_s) {
  RobotStep report;
  const double yaw_rate = config_.max_yaw_rate * M_PI / 180.0;
  const double sub_step = config_.robot_radius / 4.0;
  double left = dt_s;
  while (left > 0.0 && next_ < path_.size()) {
    const Waypoint& target = path_[next_];
    const Eigen::Vector3d offset = target.position - pose_.position;
    const double distance = offset.norm();
    const double turn = target.has_yaw ? wrapAngle(target.yaw - pose_.yaw) : 0.0;
    // Translation and turn end together, each within its limit (a nanosecond short is there).
    const double needed = std::max(distance / config_.max_speed, std::abs(turn) / yaw_rate);
    const double fraction = needed > left + 1e-9 ? left / needed : 1.0;
    const Eigen::Vector3d goal = pose_.position + fraction * offset;
    // Sub-steps along the move, each checked for clearance.
    const int steps = std::max(1, static_cast<int>(std::ceil(fraction * distance / sub_step)));
    Eigen::Vector3d reached = pose_.position;
    bool blocked = false;
    for (int s = 1; s <= steps; ++s) {
      const Eigen::Vector3d candidate =
          pose_.position + (goal - pose_.position) * (s / double(steps));
      if (clearance_.distance(candidate) < config_.robot_radius) {
        blocked = true;
        break;
      }
      reached = candidate;
    }
    report.moved_m += (reached - pose_.position).norm();
    path_length_m_ += (reached - pose_.position).norm();
    pose_.position = reached;
    pose_.yaw = wrapAngle(pose_.yaw + fraction * turn);
    if (blocked) {
      ++collisions_;
      report.collided = true;
      path_.clear();
      next_ = 0;
      return report;
    }
    if (fraction >= 1.0) {
      pose_.position = target.position;
      if (target.has_yaw) pose_.yaw = wrapAngle(target.yaw);
      ++next_;
      left -= std::min(needed, left);
    } else {
      left = 0.0;
    }
  }
  if (next_ >= path_.size()) {
    path_.clear();
    next_ = 0;
  }
  return report;
}

Eigen::Isometry3d HolonomicRobot::T_world_base() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pose_.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = pose_.position;
  return T;
}

Eigen::Isometry3d HolonomicRobot::T_base_camera() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Pitch down is a positive rotation about the link's y axis (x forward, y left, z up).
  T.linear() = Eigen::AngleAxisd(config_.camera_pitch * M_PI / 180.0, Eigen::Vector3d::UnitY())
                   .toRotationMatrix();
  return T;
}

}  // namespace polyhedral_exploration
