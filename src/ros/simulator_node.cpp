// simulator: a robot with a Kinect in a scene mesh, on simulated time, lockstep with the nodes
// that consume its frames. A thin adapter over the core's simulation (core/sim/): parameters, the
// clock, TF, the depth topics a Kinect driver publishes, the robot's path command and status.
//
// Each tick (1 / frame_rate simulated seconds): the robot's pose goes out as TF and the clock
// advances to the tick, the frame is rendered and published, and the simulator waits until every
// lockstep topic has reported that frame (the mapper's scan_stats; the exploration loop's ready)
// before the robot moves on. A run then gives the same result on a fast or a slow machine.
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <nav_msgs/Path.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/LoopReady.h"
#include "polyhedral_exploration/RobotStatus.h"
#include "polyhedral_exploration/ScanStats.h"
#include "polyhedral_exploration/core/sim/depth_camera.h"
#include "polyhedral_exploration/core/sim/holonomic_robot.h"
#include "polyhedral_exploration/core/sim/ray_caster.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"
#include "polyhedral_exploration/core/value_check.h"

namespace pe = polyhedral_exploration;

namespace {

struct SimulatorParameters {
  std::string scene;
  bool ground_plane = true;
  pe::RobotPose start;
  double frame_rate = 5.0;         // Hz of simulated time
  double lockstep_timeout = 60.0;  // wall seconds to wait for a lockstep topic's report
  std::vector<std::string> lockstep_stats = {"/scan_stats"};  // ScanStats topics
  std::vector<std::string> lockstep_ready;                    // LoopReady topics
  std::string world_frame = "world", base_frame = "base_link", camera_frame = "camera_link";
  std::string depth_frame = "camera_depth_frame", optical_frame = "camera_depth_optical_frame";
  pe::DepthCameraConfig camera;
  pe::RobotConfig robot;
};

template <class T>
void read(const ros::NodeHandle& nh, const std::string& name, T* value) {
  if (nh.hasParam(name) && !nh.getParam(name, *value)) {
    throw std::invalid_argument("parameter ~" + name + " has the wrong type");
  }
}

void readNumber(const ros::NodeHandle& nh, const std::string& name, double* value) {
  if (!nh.hasParam(name)) return;
  int as_int = 0;
  if (nh.getParam(name, *value)) return;
  if (nh.getParam(name, as_int)) {
    *value = as_int;
    return;
  }
  throw std::invalid_argument("parameter ~" + name + " must be a number");
}

// "x y z yaw" (metres, degrees).
pe::RobotPose parseStart(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> values;
  for (std::string word; in >> word;) values.push_back(pe::parseFiniteNumber("~start", word));
  if (values.size() != 4) {
    throw std::invalid_argument("parameter ~start is '" + text + "'; allowed: \"x y z yaw\"");
  }
  pe::RobotPose pose;
  pose.position = Eigen::Vector3d(values[0], values[1], values[2]);
  pose.yaw = values[3] * M_PI / 180.0;
  return pose;
}

SimulatorParameters readParameters(const ros::NodeHandle& nh) {
  SimulatorParameters p;
  read(nh, "scene", &p.scene);
  if (p.scene.empty())
    throw std::invalid_argument("parameter ~scene (a PLY, OBJ or STL) is not set");
  read(nh, "ground_plane", &p.ground_plane);
  std::string start = "0 0 1 0";
  read(nh, "start", &start);
  p.start = parseStart(start);
  readNumber(nh, "frame_rate", &p.frame_rate);
  readNumber(nh, "lockstep_timeout", &p.lockstep_timeout);
  read(nh, "lockstep_stats", &p.lockstep_stats);
  read(nh, "lockstep_ready", &p.lockstep_ready);
  read(nh, "world_frame", &p.world_frame);
  read(nh, "base_frame", &p.base_frame);
  read(nh, "camera_frame", &p.camera_frame);
  read(nh, "depth_frame", &p.depth_frame);
  read(nh, "optical_frame", &p.optical_frame);
  read(nh, "width", &p.camera.width);
  read(nh, "height", &p.camera.height);
  readNumber(nh, "fx", &p.camera.intrinsics.fx);
  readNumber(nh, "fy", &p.camera.intrinsics.fy);
  readNumber(nh, "cx", &p.camera.intrinsics.cx);
  readNumber(nh, "cy", &p.camera.intrinsics.cy);
  readNumber(nh, "min_range", &p.camera.min_range);
  readNumber(nh, "max_range", &p.camera.max_range);
  read(nh, "noise", &p.camera.noise);
  readNumber(nh, "max_incidence_angle", &p.camera.max_incidence_angle);
  int seed = static_cast<int>(p.camera.seed);
  read(nh, "seed", &seed);
  if (seed < 0) throw std::invalid_argument("parameter ~seed must be >= 0");
  p.camera.seed = static_cast<uint32_t>(seed);
  readNumber(nh, "robot_radius", &p.robot.robot_radius);
  readNumber(nh, "max_speed", &p.robot.max_speed);
  readNumber(nh, "max_yaw_rate", &p.robot.max_yaw_rate);
  readNumber(nh, "camera_pitch", &p.robot.camera_pitch);
  pe::requireInRange("frame_rate", p.frame_rate, pe::aboveRange(0.0, 100.0), "Hz");
  pe::requireInRange("lockstep_timeout", p.lockstep_timeout, pe::aboveRange(0.0, 86400.0), "s");
  p.camera.validate();
  p.robot.validate();
  return p;
}

geometry_msgs::TransformStamped transformMsg(const Eigen::Isometry3d& T, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  msg.transform.translation.x = T.translation().x();
  msg.transform.translation.y = T.translation().y();
  msg.transform.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
  msg.transform.rotation.w = q.w();
  return msg;
}

// The Kinect's own frames (as openni_launch's kinect_frames.launch): camera_link -> depth frame
// 2 cm to the right, -> optical frame (z forward, x right, y down).
Eigen::Isometry3d T_camera_depth() {
  Eigen::Isometry3d depth_frame = Eigen::Isometry3d::Identity();
  depth_frame.translation() = Eigen::Vector3d(0.0, -0.02, 0.0);
  return depth_frame;
}

Eigen::Isometry3d T_depth_optical() {
  Eigen::Isometry3d optical = Eigen::Isometry3d::Identity();
  optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // rpy (-pi/2, 0, -pi/2)
  return optical;
}

// Which lockstep topics have reported which stamps, and how many paths the loop has sent and the
// robot has received.
class Lockstep {
 public:
  void report(const std::string& topic, const ros::Time& stamp, uint32_t paths_sent = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    reported_[topic] = stamp;
    paths_sent_ = std::max(paths_sent_, paths_sent);
    changed_.notify_all();
  }
  void pathReceived() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++paths_received_;
    changed_.notify_all();
  }
  // Waits until every topic has reported `stamp` (or later), at most timeout_s wall seconds;
  // returns the topics that did not.
  std::vector<std::string> wait(const std::vector<std::string>& topics, const ros::Time& stamp,
                                double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    auto missing = [&] {
      std::vector<std::string> late;
      for (const auto& topic : topics) {
        const auto it = reported_.find(topic);
        if (it == reported_.end() || it->second < stamp) late.push_back(topic);
      }
      if (late.empty() && paths_received_ < paths_sent_) late.push_back("robot/path");
      return late;
    };
    while (!missing().empty() && ros::ok()) {
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) break;
    }
    return missing();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, ros::Time> reported_;
  uint32_t paths_sent_ = 0, paths_received_ = 0;
};

std::vector<pe::Waypoint> waypointsOf(const nav_msgs::Path& path) {
  std::vector<pe::Waypoint> waypoints;
  for (const auto& pose : path.poses) {
    pe::Waypoint w;
    w.position = Eigen::Vector3d(pose.pose.position.x, pose.pose.position.y, pose.pose.position.z);
    const auto& q = pose.pose.orientation;
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    w.has_yaw = norm > 0.5;  // an all-zero orientation: no yaw given, keep the current one
    if (w.has_yaw)
      w.yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    if (!w.position.allFinite() || (w.has_yaw && !std::isfinite(w.yaw))) {
      throw std::invalid_argument("a waypoint of the path is not finite");
    }
    waypoints.push_back(w);
  }
  return waypoints;
}

int run(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  const SimulatorParameters p = readParameters(private_nh);
  pe::SceneMesh scene = pe::readSceneMesh(p.scene);
  const Eigen::AlignedBox3d scene_bounds = scene.bounds();
  if (!scene_bounds.contains(p.start.position)) {
    std::ostringstream message;
    message << "the start (" << p.start.position.transpose()
            << ") lies outside the scene's bounds (" << scene_bounds.min().transpose() << ") to ("
            << scene_bounds.max().transpose() << ")";
    throw std::invalid_argument(message.str());
  }
  if (p.ground_plane) pe::addGroundPlane(&scene);
  const pe::RayCaster caster(scene);
  const pe::SceneClearance clearance(scene);
  pe::HolonomicRobot robot(p.robot, p.start, clearance);
  pe::DepthCamera camera(p.camera);
  ROS_INFO("simulator: %s (%zu triangles%s), start (%.2f %.2f %.2f), %.1f Hz, seed %u",
           p.scene.c_str(), scene.triangles.size(), p.ground_plane ? ", ground plane" : "",
           p.start.position.x(), p.start.position.y(), p.start.position.z(), p.frame_rate,
           p.camera.seed);

  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher image_pub = nh.advertise<sensor_msgs::Image>("camera/depth/image_raw", 2);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/depth/camera_info", 2);
  ros::Publisher status_pub = nh.advertise<pe::RobotStatus>("robot/status", 10, true);
  tf2_ros::TransformBroadcaster tf;
  tf2_ros::StaticTransformBroadcaster static_tf;
  const ros::Time t0(1.0);  // not 0: a stamp of 0 means "the latest" to tf2
  static_tf.sendTransform({transformMsg(robot.T_base_camera(), p.base_frame, p.camera_frame, t0),
                           transformMsg(T_camera_depth(), p.camera_frame, p.depth_frame, t0),
                           transformMsg(T_depth_optical(), p.depth_frame, p.optical_frame, t0)});

  Lockstep lockstep;
  std::mutex path_mutex;
  std::unique_ptr<std::vector<pe::Waypoint>> next_path;
  ros::Subscriber path_sub =
      nh.subscribe<nav_msgs::Path>("robot/path", 50, [&](const nav_msgs::PathConstPtr& msg) {
        try {
          auto waypoints = std::make_unique<std::vector<pe::Waypoint>>(waypointsOf(*msg));
          std::lock_guard<std::mutex> lock(path_mutex);
          next_path = std::move(waypoints);
        } catch (const std::exception& error) {
          ROS_WARN("simulator: path refused: %s", error.what());
        }
        lockstep.pathReceived();
      });
  std::vector<ros::Subscriber> lockstep_subs;
  std::vector<std::string> lockstep_topics;
  for (const auto& topic : p.lockstep_stats) {
    lockstep_topics.push_back(topic);
    lockstep_subs.push_back(nh.subscribe<pe::ScanStats>(
        topic, 10, [&lockstep, topic](const pe::ScanStatsConstPtr& msg) {
          lockstep.report(topic, msg->header.stamp);
        }));
  }
  for (const auto& topic : p.lockstep_ready) {
    lockstep_topics.push_back(topic);
    lockstep_subs.push_back(nh.subscribe<pe::LoopReady>(
        topic, 10, [&lockstep, topic](const pe::LoopReadyConstPtr& msg) {
          lockstep.report(topic, msg->header.stamp, msg->paths_sent);
        }));
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // Until the frames' consumers are there: lockstep with nobody would run away, and a first frame
  // that reaches the mapper before its camera info or its transform is lost, which makes the run
  // depend on the machine. Every lockstep reporter (the mapper, the loop) listens to the robot's
  // TF; tf_probe shares the broadcaster's /tf publication, to count its subscribers.
  ros::Publisher tf_probe = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  const auto connected = [&] {
    if (image_pub.getNumSubscribers() == 0 || info_pub.getNumSubscribers() == 0) return false;
    if (tf_probe.getNumSubscribers() < lockstep_subs.size()) return false;
    for (const auto& sub : lockstep_subs) {
      if (sub.getNumPublishers() == 0) return false;
    }
    return true;
  };
  const ros::WallTime waiting_since = ros::WallTime::now();
  while (ros::ok() && !connected()) {
    if ((ros::WallTime::now() - waiting_since).toSec() > p.lockstep_timeout) {
      throw std::runtime_error("no mapper subscribed to the depth image (and publishing " +
                               (lockstep_topics.empty() ? std::string("") : lockstep_topics[0]) +
                               ") within " + std::to_string(static_cast<int>(p.lockstep_timeout)) +
                               " s");
    }
    ros::WallDuration(0.05).sleep();
  }

  const double dt = 1.0 / p.frame_rate;
  sensor_msgs::CameraInfo info;
  info.width = p.camera.width;
  info.height = p.camera.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  const pe::PinholeIntrinsics& k = p.camera.intrinsics;
  info.K = {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  // The camera info once ahead of the first frame: on their own connections, the first frame's
  // image could otherwise reach the mapper before its info.
  info.header.stamp = t0;
  info.header.frame_id = p.optical_frame;
  info_pub.publish(info);
  ros::WallDuration(0.5).sleep();
  int collisions_reported = 0;
  double render_s = 0.0;  // wall seconds spent rendering
  for (uint64_t frame = 0; ros::ok(); ++frame) {
    const ros::Time stamp = t0 + ros::Duration(frame * dt);
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub.publish(clock);
    tf.sendTransform(transformMsg(robot.T_world_base(), p.world_frame, p.base_frame, stamp));
    const Eigen::Isometry3d T_world_optical =
        robot.T_world_base() * robot.T_base_camera() * T_camera_depth() * T_depth_optical();
    const ros::WallTime render_start = ros::WallTime::now();
    const pe::DepthImage depth = camera.render(caster, T_world_optical);
    render_s += (ros::WallTime::now() - render_start).toSec();
    if (frame % 500 == 499) {
      ROS_INFO("simulator: %llu frames, %.1f ms a render on average",
               static_cast<unsigned long long>(frame + 1), 1000.0 * render_s / (frame + 1));
    }
    sensor_msgs::Image image;
    image.header.stamp = stamp;
    image.header.frame_id = p.optical_frame;
    image.width = depth.width;
    image.height = depth.height;
    image.encoding = "16UC1";
    image.step = 2 * depth.width;
    image.data.resize(image.step * depth.height);
    for (size_t i = 0; i < depth.depth_m.size(); ++i) {  // millimetres, 0 = no data, as a driver
      const float z = depth.depth_m[i];
      const uint16_t mm =
          std::isnan(z) ? 0 : static_cast<uint16_t>(std::min(65535.0f, std::round(1000.0f * z)));
      std::memcpy(image.data.data() + 2 * i, &mm, 2);
    }
    info.header = image.header;
    info_pub.publish(info);
    image_pub.publish(image);
    pe::RobotStatus status;
    status.header.stamp = stamp;
    status.header.frame_id = p.world_frame;
    status.position.x = robot.pose().position.x();
    status.position.y = robot.pose().position.y();
    status.position.z = robot.pose().position.z();
    status.yaw = robot.pose().yaw;
    status.idle = robot.idle();
    status.collisions = robot.collisions();
    status.path_length_m = robot.pathLength();
    status_pub.publish(status);

    const std::vector<std::string> late = lockstep.wait(lockstep_topics, stamp, p.lockstep_timeout);
    if (!ros::ok()) break;
    if (!late.empty()) {
      throw std::runtime_error(late[0] + " did not report frame " + std::to_string(frame) +
                               " (t = " + std::to_string(stamp.toSec()) + " s) within " +
                               std::to_string(static_cast<int>(p.lockstep_timeout)) +
                               " s: is the mapper running?");
    }
    {
      std::lock_guard<std::mutex> lock(path_mutex);
      if (next_path) {
        robot.follow(std::move(*next_path));
        next_path.reset();
      }
    }
    robot.step(dt);
    if (robot.collisions() > collisions_reported) {
      collisions_reported = robot.collisions();
      ROS_WARN("simulator: a step into the scene was refused at (%.2f %.2f %.2f); %d so far",
               robot.pose().position.x(), robot.pose().position.y(), robot.pose().position.z(),
               collisions_reported);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // its log lines as they come, also into a file
  ros::init(argc, argv, "simulator");
  ros::NodeHandle nh, private_nh("~");
  try {
    return run(nh, private_nh);
  } catch (const std::exception& error) {
    ROS_FATAL("simulator: %s", error.what());
    ros::shutdown();
    return 1;
  }
}
