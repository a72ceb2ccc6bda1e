#include "polyhedral_exploration/core/keyframe_rule.h"

#include <cmath>

namespace polyhedral_exploration {

KeyframeNear keyframeNear(const std::vector<Eigen::Isometry3d>& keyframes,
                          const Eigen::Isometry3d& T_world_sensor, double max_distance_m,
                          double max_angle_deg) {
  KeyframeNear near;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const double distance = (keyframes[k].translation() - T_world_sensor.translation()).norm();
    const double angle_deg =
        Eigen::AngleAxisd(keyframes[k].linear().transpose() * T_world_sensor.linear()).angle() *
        180.0 / M_PI;
    if (distance < max_distance_m && angle_deg < max_angle_deg) {
      near.index = static_cast<int>(k);
      near.distance_m = distance;
      near.angle_deg = angle_deg;
      return near;
    }
  }
  return near;
}

}  // namespace polyhedral_exploration
