// A depth frame as a mapper node takes it: the checks of its header, and its camera's pose from
// TF. Shared by the polyhedral mapper nodelet and the OctoMap baseline's node.
#pragma once

#include <string>

#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <Eigen/Geometry>

namespace polyhedral_exploration {

// Throws std::invalid_argument for a zero stamp (tf2 would give the latest transform: another
// frame's pose) or an empty frame id.
void checkFrameHeader(const std_msgs::Header& header);

// world_frame <- the header's frame at its stamp, waiting at most timeout_s wall seconds: the
// transform of a bag's or a driver's frame may arrive just after it. (A wait in ROS time would
// never end under a simulator that holds its clock until this frame is reported.) Throws
// std::runtime_error with tf2's reason when it does not come.
Eigen::Isometry3d waitForFramePose(const tf2_ros::Buffer& buffer, const std::string& world_frame,
                                   const std_msgs::Header& header, double timeout_s);

}  // namespace polyhedral_exploration
