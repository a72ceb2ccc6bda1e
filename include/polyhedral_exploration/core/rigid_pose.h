// Rigid poses as the TUM benchmark and the CLI write them: "tx ty tz qx qy qz qw".
#pragma once

#include <string>

#include <Eigen/Geometry>

namespace polyhedral_exploration {

// The pose T_world_camera from a translation (metres) and a quaternion (x, y, z, w), which must be
// finite and of unit norm within 1e-3 (it is then normalized). Throws std::invalid_argument.
Eigen::Isometry3d poseFromTranslationQuaternion(double tx, double ty, double tz, double qx,
                                                double qy, double qz, double qw);

// Parses "tx ty tz qx qy qz qw" (seven numbers separated by spaces or commas).
Eigen::Isometry3d parsePose(const std::string& text);

}  // namespace polyhedral_exploration
