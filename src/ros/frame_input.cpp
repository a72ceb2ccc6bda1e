#include "polyhedral_exploration/ros/frame_input.h"

#include <stdexcept>

#include <ros/ros.h>

#include "polyhedral_exploration/ros/ros_conversions.h"

namespace polyhedral_exploration {

void checkFrameHeader(const std_msgs::Header& header) {
  if (header.stamp.isZero()) {
    throw std::invalid_argument(
        "the frame's stamp is 0 (tf2 would give the latest transform: another frame's pose)");
  }
  if (stripLeadingSlash(header.frame_id).empty()) {
    throw std::invalid_argument("the frame has no frame id");
  }
}

Eigen::Isometry3d waitForFramePose(const tf2_ros::Buffer& buffer, const std::string& world_frame,
                                   const std_msgs::Header& header, double timeout_s) {
  const std::string frame = stripLeadingSlash(header.frame_id);
  std::string why;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!buffer.canTransform(world_frame, frame, header.stamp, &why)) {
    if (ros::WallTime::now() >= deadline || !ros::ok()) {
      throw std::runtime_error("no transform " + world_frame + " <- " + frame +
                               " at the frame's stamp: " + why);
    }
    why.clear();
    ros::WallDuration(0.002).sleep();
  }
  return isometryFromMsg(buffer.lookupTransform(world_frame, frame, header.stamp).transform);
}

}  // namespace polyhedral_exploration
