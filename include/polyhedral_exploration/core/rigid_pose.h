// Rigid poses as the TUM benchmark and the CLI write them: "tx ty tz qx qy qz qw".
#pragma once

#include <string>

#include <Eigen/Geometry>

namespace polyhedral_exploration {

// Metres: the default bound on world coordinates (WorldMapConfig::max_coordinate): a pose or a
// point farther from the origin than this, on any axis, is a broken input, not geometry.
constexpr double kDefaultMaxCoordinateM = 1e4;

// Throws std::invalid_argument naming `what` unless the pose is finite, rigid (an orthonormal
// rotation within 1e-6, determinant +1) and its translation within max_coordinate_m of the origin
// on every axis.
void requirePoseWithin(const std::string& what, const Eigen::Isometry3d& pose,
                       double max_coordinate_m);

// The pose T_world_camera from a translation (metres) and a quaternion (x, y, z, w), which must be
// finite and of unit norm within 1e-3 (it is then normalized). Throws std::invalid_argument.
Eigen::Isometry3d poseFromTranslationQuaternion(double tx, double ty, double tz, double qx,
                                                double qy, double qz, double qw);

// Parses "tx ty tz qx qy qz qw" (seven numbers separated by spaces or commas).
Eigen::Isometry3d parsePose(const std::string& text);

}  // namespace polyhedral_exploration
