// TUM RGB-D benchmark folders: depth frames associated with ground-truth poses.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace polyhedral_exploration {

struct TumFrame {
  double stamp = 0.0;      // depth timestamp, Unix seconds
  std::string depth_path;  // absolute or relative to the working directory
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // optical frame
  double pose_offset_s = 0.0;  // |depth stamp - ground-truth stamp|
};

struct TumSequence {
  std::vector<TumFrame> frames;  // depth frames with a pose, in time order
  int frames_without_pose = 0;   // depth frames with no ground truth within the tolerance
};

struct TumPose {
  double stamp = 0.0;                                                // seconds, positive
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // optical frame
};

// The poses of a TUM trajectory file ('timestamp tx ty tz qx qy qz qw' lines, '#' comments), in
// file order: groundtruth.txt, or the trajectory.txt an exploration writes. Throws
// std::runtime_error naming the file, the line and the reason; also for a file without a pose.
std::vector<TumPose> readTumTrajectory(const std::string& path);

// Reads depth.txt and groundtruth.txt of `folder` and gives every depth frame the ground-truth
// pose nearest in time, if within max_offset_s (0.02 s, as the benchmark's associate.py). Every
// timestamp must be a finite positive number, every pose finite with a unit quaternion, every
// depth path relative and inside the folder (no ".."). Throws std::runtime_error naming the file,
// the line and the reason.
TumSequence readTumSequence(const std::string& folder, double max_offset_s = 0.02);

}  // namespace polyhedral_exploration
