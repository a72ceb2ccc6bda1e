// The simulated robot: a holonomic flying sphere that follows a path of positions (and yaws where
// given) at a limited speed and yaw rate, and refuses any step that would bring it nearer to the
// scene than its radius.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace polyhedral_exploration {

// Distances from points to the scene's triangles (an AABB tree, exact predicates).
class SceneClearance {
 public:
  explicit SceneClearance(const SceneMesh& scene);
  ~SceneClearance();
  SceneClearance(const SceneClearance&) = delete;
  SceneClearance& operator=(const SceneClearance&) = delete;
  double distance(const Eigen::Vector3d& point_m) const;  // metres to the nearest triangle

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

struct RobotConfig {
  double robot_radius = 0.2;   // metres: the sphere that must keep clear of the scene
  double max_speed = 0.5;      // metres per second
  double max_yaw_rate = 90.0;  // degrees per second
  double camera_pitch = 0.0;   // degrees, positive down: the camera's tilt on the robot

  void validate() const;  // throws std::invalid_argument naming the field and the allowed range
};

struct RobotPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres, world frame
  double yaw = 0.0;                                    // radians about world z (0: along +x)
};

struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool has_yaw = false;  // false: the robot keeps the yaw it has
  double yaw = 0.0;      // radians
};

// What one step did.
struct RobotStep {
  double moved_m = 0.0;   // distance travelled
  bool collided = false;  // a move was refused: the robot stopped short of the scene
};

class HolonomicRobot {
 public:
  // Throws std::invalid_argument for a bad config or a start nearer the scene than the radius.
  HolonomicRobot(const RobotConfig& config, const RobotPose& start,
                 const SceneClearance& clearance);

  // Replaces the path being followed (an empty path: hold still).
  void follow(std::vector<Waypoint> path);
  // Advances dt seconds: towards the next waypoint at max_speed, turning at max_yaw_rate, in
  // sub-steps of at most a quarter of the radius; a sub-step that would bring the sphere nearer
  // than robot_radius to the scene is refused, the robot stops before it and drops its path.
  RobotStep step(double dt_s);

  const RobotPose& pose() const { return pose_; }
  bool idle() const { return path_.empty(); }
  int collisions() const { return collisions_; }
  double pathLength() const { return path_length_m_; }
  // The camera link on the robot: its pose with the camera's pitch (x forward, z up).
  Eigen::Isometry3d T_world_base() const;
  Eigen::Isometry3d T_base_camera() const;

 private:
  RobotConfig config_;
  const SceneClearance& clearance_;
  RobotPose pose_;
  std::vector<Waypoint> path_;  // the rest of the path, next waypoint first
  size_t next_ = 0;
  int collisions_ = 0;
  double path_length_m_ = 0.0;
};

}  // namespace polyhedral_exploration
