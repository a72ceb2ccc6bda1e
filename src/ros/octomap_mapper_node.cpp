// octomap_mapper: the voxel baseline beside the polyhedral mapper, behind the same interface. It
// takes the same depth frames, poses (TF) and missing-data rule (config/mapper.yaml and
// explore.yaml), inserts every frame into an OctoMap OcTree, and answers the polyhedral mapper's
// ~plan_path, ~measure and ~save_map (a .bt) with Yamauchi's frontier exploration on the tree
// (voxel_planner.h), so that the same exploration loop, robot and simulator run either
// (explore_sim.launch mapper:=octomap). A thin adapter: the work is the core's.
//
// A frame from a new view (away from every keyframe so far), at most one every map_period (of the
// frames' stamps), is a keyframe:
// the planner is rebuilt on the tree as it is then, and frontier_goals (the faces of the goal-sized
// frontier clusters) and octomap_point_cloud_centers (the occupied voxels' centres,
// octomap_server's topic) are published. Every frame received is answered by one ScanStats on
// scan_stats, as the polyhedral mapper's.
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "polyhedral_exploration/MeasureMap.h"
#include "polyhedral_exploration/PlanPath.h"
#include "polyhedral_exploration/SaveMap.h"
#include "polyhedral_exploration/ScanStats.h"
#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/keyframe_rule.h"
#include "polyhedral_exploration/core/octomap_insertion.h"
#include "polyhedral_exploration/core/scan_grid.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/voxel_planner.h"
#include "polyhedral_exploration/ros/frame_input.h"
#include "polyhedral_exploration/ros/octomap_mapper_parameters.h"
#include "polyhedral_exploration/ros/ros_conversions.h"

namespace pe = polyhedral_exploration;

namespace {

// The volume (cubic metres) of the part of the box [lo, hi] inside `bounds` (empty: all of it).
double volumeWithin(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    const Eigen::AlignedBox3d& bounds) {
  if (bounds.isEmpty()) return (hi - lo).prod();
  const Eigen::Vector3d a = lo.cwiseMax(bounds.min()), b = hi.cwiseMin(bounds.max());
  return (b - a).minCoeff() <= 0.0 ? 0.0 : (b - a).prod();
}

class OctomapMapper {
 public:
  OctomapMapper(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
      : params_(pe::readOctomapMapperParameters(private_nh)),
        tree_(pe::makeOcTree(params_.octomap)),
        tf_listener_(tf_buffer_, nh) {
    stats_pub_ = nh.advertise<pe::ScanStats>("scan_stats", 10);
    goals_pub_ = nh.advertise<sensor_msgs::PointCloud2>("frontier_goals", 1, true);
    centres_pub_ = nh.advertise<sensor_msgs::PointCloud2>("octomap_point_cloud_centers", 1, true);
    plan_service_ = private_nh.advertiseService("plan_path", &OctomapMapper::planPath, this);
    measure_service_ = private_nh.advertiseService("measure", &OctomapMapper::measure, this);
    save_service_ = private_nh.advertiseService("save_map", &OctomapMapper::saveMap, this);
    info_sub_ = nh.subscribe("camera_info", 1, &OctomapMapper::cameraInfoCallback, this);
    frame_sub_ = nh.subscribe("depth", 2, &OctomapMapper::depthCallback, this);
    ROS_INFO("octomap_mapper: %.3f m voxels, every %d-th pixel, world frame '%s'",
             params_.octomap.resolution, params_.stride, params_.shared.world_frame.c_str());
  }

 private:
  void cameraInfoCallback(const sensor_msgs::CameraInfoConstPtr& msg) { camera_info_ = msg; }

  void depthCallback(const sensor_msgs::ImageConstPtr& msg) {
    pe::StageClock clock;
    ++frames_;
    pe::ScanStats stats;
    stats.header = msg->header;
    stats.frame = frames_;
    stats.news_fraction = -1.0;
    try {
      pe::checkFrameHeader(msg->header);
      const pe::DepthImage depth = pe::depthImageFromMsg(*msg);
      if (!camera_info_) throw std::invalid_argument("no camera info received yet");
      const pe::PinholeIntrinsics intrinsics =
          pe::intrinsicsFromMsg(*camera_info_, depth.width, depth.height);
      const Eigen::Isometry3d pose = pe::waitForFramePose(tf_buffer_, params_.shared.world_frame,
                                                          msg->header, params_.shared.tf_timeout_s);
      pe::StageClock insert_clock;
      const pe::ScanGrid grid =
          pe::prepareScanGrid(depth, intrinsics, params_.shared.scan.preparation);
      pe::insertScanGrid(&tree_, grid, pose, params_.stride);
      stats.frame_ms = insert_clock.lapMs();
      stats.integrated = true;
      stats.union_status = "ok";
      const double t = msg->header.stamp.toSec();
      if (isKeyframe(t, pose)) {
        pe::StageClock plan_clock;
        keyframe(msg->header);
        last_keyframe_s_ = t;
        keyframe_poses_.push_back(pose);
        stats.keyframe = true;
        stats.plan_ms = plan_clock.lapMs();
        pending_build_ms_ += stats.plan_ms;
      }
    } catch (const std::exception& error) {
      ROS_WARN_THROTTLE(5.0, "octomap_mapper: frame skipped, map unchanged: %s", error.what());
      stats.integrated = false;
      stats.union_status = error.what();
    }
    stats.map_bytes = tree_.memoryUsage();
    stats.total_ms = clock.lapMs();
    stats_pub_.publish(stats);
  }

  // A new view, at most one map_period after the last keyframe: the camera keyframe_distance or
  // keyframe_angle away from every keyframe so far (the polyhedral map's keyframe rule, its
  // parameters). A robot that stands still, or rocks between views it had, sees nothing new; the
  // loop replans on keyframes, and must not replan it out of noticing that it is stuck.
  bool isKeyframe(double t, const Eigen::Isometry3d& pose) const {
    if (keyframe_poses_.empty()) return true;
    if (t - last_keyframe_s_ < params_.map_period - 1e-6) return false;
    return pe::keyframeNear(keyframe_poses_, pose, params_.shared.map.keyframe_distance,
                            params_.shared.map.keyframe_angle)
               .index < 0;
  }

  // The planner on the tree as it is now, and the maps the loop and the evaluation read.
  void keyframe(const std_msgs::Header& frame_header) {
    planner_ = std::make_unique<pe::VoxelPlanner>(tree_, params_.planner);
    std_msgs::Header header;
    header.stamp = frame_header.stamp;
    header.frame_id = params_.shared.world_frame;
    std::vector<Eigen::Vector3f> goals;
    for (const auto& f : planner_->frontiers()) {
      if (f.area_m2 < params_.planner.min_frontier_area) continue;
      for (const auto& p : f.faces) goals.push_back(p.cast<float>());
    }
    goals_pub_.publish(pe::pointsToCloudMsg(goals, header));
    std::vector<Eigen::Vector3f> centres;
    for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
      if (tree_.isNodeOccupied(*it)) centres.emplace_back(it.getX(), it.getY(), it.getZ());
    }
    centres_pub_.publish(pe::pointsToCloudMsg(centres, header));
  }

  bool planPath(pe::PlanPath::Request& request, pe::PlanPath::Response& response) {
    pe::StageClock clock;
    try {
      const pe::PlanRequest plan = pe::planRequestFromMsg(request);
      if (!planner_) throw std::invalid_argument("the map is empty");
      const pe::PlanResult result = planner_->plan(plan);
      std_msgs::Header header;
      header.stamp = ros::Time::now();
      header.frame_id = params_.shared.world_frame;
      pe::fillPlanResponse(result, header, &response);
    } catch (const std::exception& error) {
      response.success = false;
      response.message = error.what();
    }
    // The planner's build at the last keyframe counts in the first plan after it, as the
    // polyhedral mapper's plan_ms holds its planner's build when the map changed.
    response.plan_ms = clock.lapMs() + pending_build_ms_;
    pending_build_ms_ = 0.0;
    return true;
  }

  bool measure(pe::MeasureMap::Request& request, pe::MeasureMap::Response& response) {
    try {
      const Eigen::AlignedBox3d bounds = pe::boundsFromMsg(request.bounds);
      double free_m3 = 0.0, occupied_m3 = 0.0;
      const double res = tree_.getResolution();
      const auto add = [&](const auto& it) {
        const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
        const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * it.getSize());
        (tree_.isNodeOccupied(*it) ? occupied_m3 : free_m3) +=
            volumeWithin(c - half, c + half, bounds);
      };
      if (bounds.isEmpty()) {
        for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) add(it);
      } else {
        const octomap::point3d lo(bounds.min().x(), bounds.min().y(), bounds.min().z());
        const octomap::point3d hi(bounds.max().x(), bounds.max().y(), bounds.max().z());
        for (auto it = tree_.begin_leafs_bbx(lo, hi), end = tree_.end_leafs_bbx(); it != end; ++it)
          add(it);
      }
      double frontier_m2 = 0.0;
      if (planner_) {
        for (const auto& f : planner_->frontiers()) {
          for (const auto& p : f.faces) {
            if (bounds.isEmpty() || bounds.contains(p)) frontier_m2 += res * res;
          }
        }
      }
      response.success = true;
      response.volume_m3 = free_m3;
      response.obstacle_area_m2 = occupied_m3 / res;  // a voxel's face per occupied voxel
      response.frontier_area_m2 = frontier_m2;
      response.map_bytes = tree_.memoryUsage();
      response.keyframes = static_cast<uint32_t>(keyframe_poses_.size());
    } catch (const std::exception& error) {
      response.success = false;
      response.message = error.what();
    }
    return true;
  }

  bool saveMap(pe::SaveMap::Request& request, pe::SaveMap::Response& response) {
    try {
      std::ostringstream bytes;
      if (!tree_.writeBinaryConst(bytes)) throw std::runtime_error("the tree could not be written");
      pe::writeFileAtomically(request.path, bytes.str());
      response.success = true;
      response.message = "wrote " + request.path;
    } catch (const std::exception& error) {
      response.success = false;
      response.message = error.what();
    }
    return true;
  }

  pe::OctomapMapperParameters params_;
  octomap::OcTree tree_;
  std::unique_ptr<pe::VoxelPlanner> planner_;  // on the tree of the last keyframe
  tf2_ros::Buffer tf_buffer_{ros::Duration(30.0)};
  tf2_ros::TransformListener tf_listener_;
  sensor_msgs::CameraInfoConstPtr camera_info_;
  uint32_t frames_ = 0;
  double last_keyframe_s_ = 0.0;
  std::vector<Eigen::Isometry3d> keyframe_poses_;  // the camera's, world frame
  double pending_build_ms_ = 0.0;
  ros::Publisher stats_pub_, goals_pub_, centres_pub_;
  ros::ServiceServer plan_service_, measure_service_, save_service_;
  ros::Subscriber info_sub_, frame_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "octomap_mapper");
  ros::NodeHandle nh, private_nh("~");
  std::unique_ptr<OctomapMapper> mapper;
  try {
    mapper = std::make_unique<OctomapMapper>(nh, private_nh);
  } catch (const std::exception& error) {
    ROS_FATAL("octomap_mapper not started: %s", error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
