// Nodelet polyhedral_exploration/mapper: depth images (or organized clouds) of a depth camera ->
// scan polyhedra -> the world map -> a path to the nearest reachable frontier. A thin adapter:
// conversions, TF, parameters and publishing; the work is MappingPipeline's and PathPlanner's
// (core, no ROS). Every frame received is answered by one ScanStats: integrated, or why not.
#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <string>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include "polyhedral_exploration/LoadMap.h"
#include "polyhedral_exploration/MapperConfig.h"
#include "polyhedral_exploration/MeasureMap.h"
#include "polyhedral_exploration/PlanPath.h"
#include "polyhedral_exploration/PolyhedralMap.h"
#include "polyhedral_exploration/SaveMap.h"
#include "polyhedral_exploration/ScanStats.h"
#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/map_measures.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/ros/frame_input.h"
#include "polyhedral_exploration/ros/mapper_parameters.h"
#include "polyhedral_exploration/ros/ros_conversions.h"

namespace polyhedral_exploration {

class MapperNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getMTNodeHandle();
    ros::NodeHandle& private_nh = getMTPrivateNodeHandle();
    // The manager process maps frame after frame: its freed frame buffers stay for the next one.
    if (!keepFreedMemoryForReuse()) NODELET_WARN("mallopt refused: frames may page-fault more");
    try {
      params_ = readMapperParameters(private_nh);
      WorldMap map(params_.map);
      if (!params_.load_map.empty()) map = loadMap(params_.load_map, params_.map);
      pipeline_ = std::make_unique<MappingPipeline>(params_.scan, std::move(map));
    } catch (const std::exception& error) {
      NODELET_FATAL("mapper not started: %s", error.what());
      return;
    }
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);

    map_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("map_markers", 1, true);
    frontiers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("frontiers", 1, true);
    path_pub_ = nh.advertise<nav_msgs::Path>("path", 1, true);
    path_marker_pub_ = nh.advertise<visualization_msgs::Marker>("path_marker", 1, true);
    map_pub_ = nh.advertise<PolyhedralMap>("map", 1, true);
    stats_pub_ = nh.advertise<ScanStats>("scan_stats", 10);

    save_service_ = private_nh.advertiseService("save_map", &MapperNodelet::saveMap, this);
    load_service_ = private_nh.advertiseService("load_map", &MapperNodelet::loadMapService, this);
    reset_service_ = private_nh.advertiseService("reset", &MapperNodelet::reset, this);
    plan_service_ = private_nh.advertiseService("plan_path", &MapperNodelet::planPath, this);
    measure_service_ = private_nh.advertiseService("measure", &MapperNodelet::measure, this);

    reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<MapperConfig>>(private_nh);
    reconfigure_server_->setCallback(
        [this](MapperConfig& config, uint32_t) { reconfigure(config); });

    info_sub_ = nh.subscribe("camera_info", 1, &MapperNodelet::cameraInfoCallback, this);
    // Queue of 2: a live camera's frames are dropped while a keyframe is being unioned (play_tum
    // waits for each frame's stats instead).
    if (params_.input == "points") {
      frame_sub_ = nh.subscribe("points", 2, &MapperNodelet::cloudCallback, this);
    } else {
      frame_sub_ = nh.subscribe("depth", 2, &MapperNodelet::depthCallback, this);
    }
    NODELET_INFO("mapper: %s input, world frame '%s', planner %s, %d-face scans",
                 params_.input.c_str(), params_.world_frame.c_str(),
                 params_.use_tetra_planner ? "on" : "off", params_.scan.reduction.target_faces);
    if (!pipeline_->map().empty()) publishMap(std_msgs::Header());
  }

  // The parameters worth changing live (cfg/Mapper.cfg): `visit(field, value)` for each
  // dynamic_reconfigure field and the running value it stands for.
  template <class Config, class Parameters, class Visit>
  static void forEachLiveParameter(Config& config, Parameters& params, Visit visit) {
    visit(config.target_faces, params.scan.reduction.target_faces);
    visit(config.keyframe_distance, params.map.keyframe_distance);
    visit(config.keyframe_angle, params.map.keyframe_angle);
    visit(config.keyframe_news_fraction, params.map.keyframe_news_fraction);
    visit(config.change_tolerance, params.map.change_tolerance);
    visit(config.use_tetra_planner, params.use_tetra_planner);
    visit(config.robot_radius, params.planner.robot_radius);
    visit(config.min_frontier_area, params.planner.min_frontier_area);
    visit(config.min_goal_distance, params.planner.min_goal_distance);
  }

  // dynamic_reconfigure: an invalid set is refused as a whole with a warning, and the running
  // values are kept.
  void reconfigure(MapperConfig& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    MapperParameters next = params_;
    forEachLiveParameter(config, next, [](const auto& field, auto& value) { value = field; });
    try {
      next.planner.validate();
      pipeline_->setScanConfig(next.scan);
      pipeline_->map().setConfig(next.map);
    } catch (const std::exception& error) {
      pipeline_->setScanConfig(params_.scan);
      ROS_WARN("mapper: reconfiguration refused, running values kept: %s", error.what());
      // dynamic_reconfigure publishes `config` after this: the running values, for rqt to show.
      forEachLiveParameter(config, params_, [](auto& field, const auto& value) { field = value; });
      return;
    }
    params_ = next;
    planner_.reset();  // rebuilt with the new settings for the next frame
  }

  void cameraInfoCallback(const sensor_msgs::CameraInfoConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    camera_info_ = msg;
  }

  // A frame the mapper could not take: stats with the reason (one per frame, as for every frame)
  // and one throttled warning.
  void reject(const std_msgs::Header& frame_header, const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_;
    ROS_WARN_THROTTLE(5.0, "mapper: frame skipped, map unchanged: %s", why.c_str());
    ScanStats stats;
    stats.header = frame_header;
    stats.frame = frames_;
    stats.integrated = false;
    stats.union_status = why;
    stats.news_fraction = -1.0;
    fillMapSize(&stats);
    stats_pub_.publish(stats);
  }

  void fillMapSize(ScanStats* stats) const {
    const MapStats size = pipeline_->map().size();
    stats->map_blocks = size.blocks;
    stats->map_faces = size.faces;
    stats->map_vertices = size.vertices;
    stats->map_bytes = size.bytes;
  }

  // What a frame needs besides its depth: the camera info and the ROS settings, copied under the
  // lock so that the conversions and the TF wait run without it.
  struct FrameContext {
    sensor_msgs::CameraInfoConstPtr camera_info;
    std::string world_frame;
    double tf_timeout_s = 0.0;
  };
  FrameContext frameContext() {
    std::lock_guard<std::mutex> lock(mutex_);
    return FrameContext{camera_info_, params_.world_frame, params_.tf_timeout_s};
  }

  void depthCallback(const sensor_msgs::ImageConstPtr& msg) {
    StageClock clock;
    const FrameContext context = frameContext();
    DepthImage depth;
    PinholeIntrinsics intrinsics;
    Eigen::Isometry3d T_world_camera;
    try {
      checkFrameHeader(msg->header);
      depth = depthImageFromMsg(*msg);
      intrinsics = cameraIntrinsics(context, depth.width, depth.height);
      T_world_camera = cameraPose(context, msg->header);
    } catch (const std::exception& error) {
      reject(msg->header, error.what());
      return;
    }
    process(msg->header, depth, intrinsics, T_world_camera, clock);
  }

  void cloudCallback(const sensor_msgs::PointCloud2ConstPtr& msg) {
    StageClock clock;
    const FrameContext context = frameContext();
    DepthImage depth;
    PinholeIntrinsics intrinsics;
    Eigen::Isometry3d T_world_camera;
    try {
      checkFrameHeader(msg->header);
      const OrganizedCloud cloud = organizedCloudFromMsg(*msg);
      intrinsics = cameraIntrinsics(context, cloud.width, cloud.height);
      depth = depthImageFromCloud(cloud, intrinsics);
      T_world_camera = cameraPose(context, msg->header);
    } catch (const std::exception& error) {
      reject(msg->header, error.what());
      return;
    }
    process(msg->header, depth, intrinsics, T_world_camera, clock);
  }

  static PinholeIntrinsics cameraIntrinsics(const FrameContext& context, int width, int height) {
    if (!context.camera_info) throw std::invalid_argument("no camera info received yet");
    return intrinsicsFromMsg(*context.camera_info, width, height);
  }

  // world <- the frame's optical frame at its stamp (frame_input.h); without the mapper's lock.
  Eigen::Isometry3d cameraPose(const FrameContext& context, const std_msgs::Header& header) {
    return waitForFramePose(*tf_buffer_, context.world_frame, header, context.tf_timeout_s);
  }

  void process(const std_msgs::Header& frame_header, const DepthImage& depth,
               const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_world_camera,
               StageClock& clock) {
    std::lock_guard<std::mutex> lock(mutex_);
    const FrameReport report = pipeline_->process(depth, intrinsics, T_world_camera);
    ++frames_;
    if (!report.ok) ROS_WARN_THROTTLE(5.0, "mapper: frame rejected: %s", report.status.c_str());

    std_msgs::Header header;
    header.stamp = frame_header.stamp;
    header.frame_id = params_.world_frame;
    if (report.integration.keyframe) {
      publishMap(header);
      planner_.reset();  // the map changed
    }
    double plan_ms = 0.0;
    if (params_.use_tetra_planner && report.ok && !pipeline_->map().empty()) {
      StageClock plan_clock;
      plan(T_world_camera.translation(), header);
      plan_ms = plan_clock.lapMs();
    }

    ScanStats stats;
    stats.header = frame_header;
    stats.frame = frames_;
    stats.integrated = report.ok;
    stats.keyframe = report.integration.keyframe;
    stats.union_status = report.status;
    stats.retries = report.integration.retries;
    stats.welded_clusters = report.integration.welded_clusters;
    stats.welds_refused = report.integration.welds_refused;
    stats.faces_retyped = report.integration.faces_retyped;
    stats.intersection_vertices = report.integration.intersection_vertices;
    stats.unsimplified_faces = report.integration.unsimplified_faces;
    stats.news_fraction = report.news_fraction;
    stats.scan_ms = report.scan_times.total();
    stats.union_ms = report.integration.unionStageMs();
    stats.simplify_ms = report.integration.simplify_ms;
    stats.validate_ms = report.integration.validate_ms;
    stats.other_ms = report.integration.other_ms;
    stats.frame_ms = report.wall_ms;
    stats.plan_ms = plan_ms;
    stats.scan_faces = report.scan_faces;
    fillMapSize(&stats);
    stats.total_ms = clock.lapMs();
    stats_pub_.publish(stats);
  }

  void plan(const Eigen::Vector3d& start, const std_msgs::Header& header) {
    try {
      if (!planner_) planner_ = std::make_unique<PathPlanner>(pipeline_->map(), params_.planner);
      PlanRequest request;
      request.start = start;
      const PlanResult result = planner_->plan(request);
      if (result.goal_type == "none") {
        ROS_INFO_THROTTLE(10.0, "mapper: no path: %s", result.message.c_str());
      }
      path_pub_.publish(pathToMsg(result.path, header));
      path_marker_pub_.publish(pathMarker(result.path, header));
    } catch (const std::exception& error) {
      planner_.reset();
      ROS_WARN_THROTTLE(5.0, "mapper: planning failed: %s", error.what());
    }
  }

  void publishMap(std_msgs::Header header) {
    header.frame_id = params_.world_frame;
    const Polyhedron surface = pipeline_->map().surface();
    map_pub_.publish(mapToMsg(pipeline_->map(), header));
    map_markers_pub_.publish(mapMarkers(surface, header));
    frontiers_pub_.publish(frontierMarkers(surface, params_.planner.min_frontier_area, header));
  }

  // Runs a map service under the lock: success and `done` as the message, or the error.
  template <class Response, class Action>
  bool answerMapService(Response& response, const std::string& done, Action action) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      action();
      response.success = true;
      response.message = done;
    } catch (const std::exception& error) {
      response.success = false;
      response.message = error.what();
    }
    return true;
  }

  bool saveMap(SaveMap::Request& request, SaveMap::Response& response) {
    return answerMapService(response, "wrote " + request.path, [&] {
      polyhedral_exploration::saveMap(request.path, pipeline_->map());
    });
  }

  bool loadMapService(LoadMap::Request& request, LoadMap::Response& response) {
    return answerMapService(response, "loaded " + request.path, [&] {
      pipeline_->map() = loadMap(request.path, params_.map);
      measure_cache_ = MeasureCache();
      planner_.reset();
      publishMap(std_msgs::Header());
    });
  }

  // ~plan_path: a path on the current map (the exploration loop asks; see srv/PlanPath.srv).
  bool planPath(PlanPath::Request& request, PlanPath::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    StageClock clock;
    try {
      const PlanRequest plan = planRequestFromMsg(request);
      if (pipeline_->map().empty()) throw std::invalid_argument("the map is empty");
      if (!planner_) planner_ = std::make_unique<PathPlanner>(pipeline_->map(), params_.planner);
      const PlanResult result = planner_->plan(plan);
      std_msgs::Header header;
      header.stamp = ros::Time::now();
      header.frame_id = params_.world_frame;
      fillPlanResponse(result, header, &response);
      path_pub_.publish(response.path);
      path_marker_pub_.publish(pathMarker(result.path, header));
    } catch (const std::exception& error) {
      planner_.reset();
      response.success = false;
      response.message = error.what();
    }
    response.plan_ms = clock.lapMs();
    return true;
  }

  // ~measure: the map's free volume and surface areas within the bounds.
  bool measure(MeasureMap::Request& request, MeasureMap::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      const MeasuresWithin within =
          measureWithin(pipeline_->map(), boundsFromMsg(request.bounds), &measure_cache_);
      const MapStats size = pipeline_->map().size();
      response.success = true;
      response.volume_m3 = within.volume_m3;
      response.obstacle_area_m2 = within.obstacle_area_m2;
      response.frontier_area_m2 = within.frontier_area_m2;
      response.map_faces = size.faces;
      response.map_bytes = size.bytes;
      response.keyframes = pipeline_->map().keyframes().size();
    } catch (const std::exception& error) {
      response.success = false;
      response.message = error.what();
    }
    return true;
  }

  bool reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    pipeline_->map() = WorldMap(params_.map);
    measure_cache_ = MeasureCache();
    planner_.reset();
    publishMap(std_msgs::Header());
    response.success = true;
    response.message = "map cleared";
    return true;
  }

  MapperParameters params_;
  std::unique_ptr<MappingPipeline> pipeline_;
  std::unique_ptr<PathPlanner> planner_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber frame_sub_, info_sub_;
  ros::Publisher map_markers_pub_, frontiers_pub_, path_pub_, path_marker_pub_, map_pub_,
      stats_pub_;
  ros::ServiceServer save_service_, load_service_, reset_service_, plan_service_, measure_service_;
  std::unique_ptr<dynamic_reconfigure::Server<MapperConfig>> reconfigure_server_;
  sensor_msgs::CameraInfoConstPtr camera_info_;
  MeasureCache measure_cache_;  // ~measure's per-block results, by block revision
  uint32_t frames_ = 0;
  std::mutex mutex_;  // callbacks run on the manager's thread pool
};

}  // namespace polyhedral_exploration

PLUGINLIB_EXPORT_CLASS(polyhedral_exploration::MapperNodelet, nodelet::Nodelet)
