// The keyframe rule both mappers use (WorldMap, the OctoMap baseline's node): a view is new when
// its sensor lies at least a distance (metres) or an angle (degrees) away from every keyframe.
#pragma once

#include <vector>

#include <Eigen/Geometry>

namespace polyhedral_exploration {

struct KeyframeNear {
  int index = -1;           // the first keyframe within both bounds; -1: none (a new view)
  double distance_m = 0.0;  // of the sensor from it
  double angle_deg = 0.0;   // of the sensor's rotation from its
};

KeyframeNear keyframeNear(const std::vector<Eigen::Isometry3d>& keyframes,
                          const Eigen::Isometry3d& T_world_sensor, double max_distance_m,
                          double max_angle_deg);

}  // namespace polyhedral_exploration
