#include "polyhedral_exploration/ros/ros_conversions.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <sensor_msgs/point_cloud2_iterator.h>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {
namespace {

geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

visualization_msgs::Marker baseMarker(const std_msgs::Header& header, const std::string& ns,
                                      int type) {
  visualization_msgs::Marker marker;
  marker.header = header;
  marker.ns = ns;
  marker.id = 0;
  marker.type = type;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = marker.scale.y = marker.scale.z = 1.0;
  marker.color.a = 1.0;
  return marker;
}

}  // namespace

OrganizedCloud organizedCloudFromMsg(const sensor_msgs::PointCloud2& msg) {
  if (msg.height <= 1) {
    throw std::invalid_argument("the cloud is not organized (height " + std::to_string(msg.height) +
                                ", width " + std::to_string(msg.width) + ")");
  }
  for (const char* name : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& field : msg.fields) {
      if (field.name != name) continue;
      found = true;
      if (field.datatype != sensor_msgs::PointField::FLOAT32 || field.count != 1) {
        throw std::invalid_argument(std::string("the cloud's field '") + name +
                                    "' is not one float32");
      }
    }
    if (!found) throw std::invalid_argument(std::string("the cloud has no field '") + name + "'");
  }
  if (msg.is_bigendian) throw std::invalid_argument("the cloud is big-endian");
  if (msg.point_step < 12 || msg.row_step < msg.width * msg.point_step ||
      msg.data.size() < static_cast<size_t>(msg.row_step) * msg.height) {
    throw std::invalid_argument("the cloud's data is shorter than its width x height");
  }
  OrganizedCloud cloud;
  cloud.width = static_cast<int>(msg.width);
  cloud.height = static_cast<int>(msg.height);
  cloud.points_camera.reserve(static_cast<size_t>(msg.width) * msg.height);
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  for (; x != x.end(); ++x, ++y, ++z) cloud.points_camera.emplace_back(*x, *y, *z);
  return cloud;
}

PinholeIntrinsics intrinsicsFromMsg(const sensor_msgs::CameraInfo& msg, int width, int height) {
  if (static_cast<int>(msg.width) != width || static_cast<int>(msg.height) != height) {
    throw std::invalid_argument("the camera info is for " + std::to_string(msg.width) + "x" +
                                std::to_string(msg.height) + " images, the cloud is " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  PinholeIntrinsics intrinsics;
  intrinsics.fx = msg.K[0];
  intrinsics.fy = msg.K[4];
  intrinsics.cx = msg.K[2];
  intrinsics.cy = msg.K[5];
  intrinsics.validate(width, height);
  return intrinsics;
}

Eigen::Isometry3d isometryFromMsg(const geometry_msgs::Transform& msg) {
  const Eigen::Quaterniond q(msg.rotation.w, msg.rotation.x, msg.rotation.y, msg.rotation.z);
  const Eigen::Vector3d t(msg.translation.x, msg.translation.y, msg.translation.z);
  if (!t.allFinite() || !q.coeffs().allFinite()) {
    throw std::invalid_argument("the transform is not finite");
  }
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    throw std::invalid_argument("the transform's quaternion is not unit length");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

std::string stripLeadingSlash(const std::string& frame_id) {
  return !frame_id.empty() && frame_id[0] == '/' ? frame_id.substr(1) : frame_id;
}

PolyhedralMap mapToMsg(const WorldMap& map, const std_msgs::Header& header) {
  PolyhedralMap msg;
  msg.header = header;
  for (const auto& entry : map.blocks()) {
    const Polyhedron block = toPolyhedron(entry.second);
    const auto offset = static_cast<uint32_t>(msg.vertices.size());
    for (const auto& v : block.vertices) msg.vertices.push_back(toPoint(v));
    for (int f = 0; f < block.faceCount(); ++f) {
      for (int corner : block.faces[f]) msg.triangles.push_back(offset + corner);
      msg.face_types.push_back(static_cast<uint8_t>(block.face_types[f]));
    }
  }
  const MapStats stats = map.stats();
  msg.blocks = static_cast<uint32_t>(stats.blocks);
  msg.volume_m3 = stats.volume_m3;
  msg.obstacle_area_m2 = stats.obstacle_area_m2;
  msg.frontier_area_m2 = stats.frontier_area_m2;
  return msg;
}

visualization_msgs::MarkerArray mapMarkers(const Polyhedron& surface,
                                           const std_msgs::Header& header) {
  visualization_msgs::Marker obstacles =
      baseMarker(header, "obstacles", visualization_msgs::Marker::TRIANGLE_LIST);
  visualization_msgs::Marker frontiers =
      baseMarker(header, "frontiers", visualization_msgs::Marker::TRIANGLE_LIST);
  obstacles.color.r = obstacles.color.g = obstacles.color.b = 1.0;  // white
  frontiers.color.r = 1.0;                                          // red
  frontiers.color.a = 0.8;
  for (int f = 0; f < surface.faceCount(); ++f) {
    visualization_msgs::Marker& marker = isFrontier(surface.face_types[f]) ? frontiers : obstacles;
    // Reversed: the map's faces point out of the free space, but the viewer (the robot, the rviz
    // camera near it) is inside, and rviz lights the side a triangle's winding faces.
    const auto& face = surface.faces[f];
    for (int corner : {face[0], face[2], face[1]})
      marker.points.push_back(toPoint(surface.vertices[corner]));
  }
  visualization_msgs::MarkerArray array;
  for (auto* marker : {&obstacles, &frontiers}) {
    // An empty TRIANGLE_LIST is refused by rviz: delete the marker instead.
    if (marker->points.empty()) marker->action = visualization_msgs::Marker::DELETE;
    array.markers.push_back(*marker);
  }
  return array;
}

visualization_msgs::MarkerArray frontierMarkers(const Polyhedron& surface, double min_area_m2,
                                                const std_msgs::Header& header) {
  visualization_msgs::Marker spheres =
      baseMarker(header, "frontier_centroids", visualization_msgs::Marker::SPHERE_LIST);
  spheres.scale.x = spheres.scale.y = spheres.scale.z = 0.03;
  spheres.color.r = 1.0;
  spheres.color.g = 0.4;
  for (int f = 0; f < surface.faceCount(); ++f) {
    if (!isFrontier(surface.face_types[f])) continue;
    const auto& face = surface.faces[f];
    const Eigen::Vector3d a = surface.vertices[face[0]], b = surface.vertices[face[1]],
                          c = surface.vertices[face[2]];
    if (0.5 * (b - a).cross(c - a).norm() < min_area_m2) continue;
    spheres.points.push_back(toPoint((a + b + c) / 3.0));
  }
  if (spheres.points.empty()) spheres.action = visualization_msgs::Marker::DELETE;
  visualization_msgs::MarkerArray array;
  array.markers.push_back(spheres);
  return array;
}

nav_msgs::Path pathToMsg(const std::vector<Eigen::Vector3d>& path, const std_msgs::Header& header) {
  nav_msgs::Path msg;
  msg.header = header;
  for (const auto& p : path) {
    geometry_msgs::PoseStamped pose;
    pose.header = header;
    pose.pose.position = toPoint(p);
    pose.pose.orientation.w = 1.0;
    msg.poses.push_back(pose);
  }
  return msg;
}

visualization_msgs::Marker pathMarker(const std::vector<Eigen::Vector3d>& path,
                                      const std_msgs::Header& header) {
  visualization_msgs::Marker line =
      baseMarker(header, "path", visualization_msgs::Marker::LINE_STRIP);
  line.scale.x = 0.03;
  line.color.g = 1.0;
  for (const auto& p : path) line.points.push_back(toPoint(p));
  if (line.points.size() < 2) line.action = visualization_msgs::Marker::DELETE;
  return line;
}

}  // namespace polyhedral_exploration
