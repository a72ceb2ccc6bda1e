#include "polyhedral_exploration/ros/ros_conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "polyhedral_exploration/core/rigid_pose.h"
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

namespace {

// Width and height of an image or organized cloud: each in [2, kMaxDepthImageSide].
void requireFrameSize(const char* what, uint32_t width, uint32_t height) {
  if (width < 2 || height < 2 || width > static_cast<uint32_t>(kMaxDepthImageSide) ||
      height > static_cast<uint32_t>(kMaxDepthImageSide)) {
    throw std::invalid_argument(std::string("the ") + what + " is " + std::to_string(width) + "x" +
                                std::to_string(height) + "; allowed: 2 to " +
                                std::to_string(kMaxDepthImageSide) +
                                " pixels a side (an organized frame of a depth camera)");
  }
}

// Rows of `step` bytes, each at least width x item_bytes, and data of exactly step x height.
void requireRows(const char* what, const char* step_name, uint32_t step, const char* item_name,
                 uint32_t item_bytes, uint32_t width, uint32_t height, size_t data_bytes) {
  const uint64_t row_bytes = static_cast<uint64_t>(width) * item_bytes;
  if (step < row_bytes) {
    throw std::invalid_argument(std::string("the ") + what + "'s " + step_name + " of " +
                                std::to_string(step) + " bytes is less than width x " + item_name +
                                " = " + std::to_string(row_bytes));
  }
  const uint64_t expected = static_cast<uint64_t>(step) * height;
  if (data_bytes != expected) {
    throw std::invalid_argument(std::string("the ") + what + "'s data holds " +
                                std::to_string(data_bytes) + " bytes; " + step_name +
                                " x height is " + std::to_string(expected));
  }
}

bool hostIsBigEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <class T>
T readValue(const uint8_t* bytes, bool swap) {
  uint8_t copy[sizeof(T)];
  std::memcpy(copy, bytes, sizeof(T));
  if (swap) std::reverse(copy, copy + sizeof(T));
  T value;
  std::memcpy(&value, copy, sizeof(T));
  return value;
}

}  // namespace

OrganizedCloud organizedCloudFromMsg(const sensor_msgs::PointCloud2& msg) {
  if (msg.height <= 1) {
    throw std::invalid_argument("the cloud is not organized (height " + std::to_string(msg.height) +
                                ", width " + std::to_string(msg.width) + ")");
  }
  requireFrameSize("cloud", msg.width, msg.height);
  uint32_t offsets[3];
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    bool found = false;
    for (const auto& field : msg.fields) {
      if (field.name != names[axis]) continue;
      if (found)
        throw std::invalid_argument(std::string("the cloud has two fields '") + names[axis] + "'");
      found = true;
      if (field.datatype != sensor_msgs::PointField::FLOAT32 || field.count != 1) {
        throw std::invalid_argument(std::string("the cloud's field '") + names[axis] +
                                    "' is not one float32");
      }
      if (static_cast<uint64_t>(field.offset) + 4 > msg.point_step) {
        throw std::invalid_argument(std::string("the cloud's field '") + names[axis] +
                                    "' at byte " + std::to_string(field.offset) +
                                    " lies beyond its point_step of " +
                                    std::to_string(msg.point_step) + " bytes");
      }
      offsets[axis] = field.offset;
    }
    if (!found)
      throw std::invalid_argument(std::string("the cloud has no field '") + names[axis] + "'");
  }
  requireRows("cloud", "row_step", msg.row_step, "point_step", msg.point_step, msg.width,
              msg.height, msg.data.size());
  const bool swap = static_cast<bool>(msg.is_bigendian) != hostIsBigEndian();
  OrganizedCloud cloud;
  cloud.width = static_cast<int>(msg.width);
  cloud.height = static_cast<int>(msg.height);
  cloud.points_camera.resize(static_cast<size_t>(msg.width) * msg.height);
  for (uint32_t row = 0; row < msg.height; ++row) {
    const uint8_t* row_data = msg.data.data() + static_cast<uint64_t>(row) * msg.row_step;
    for (uint32_t col = 0; col < msg.width; ++col) {  // padding after each row is skipped
      const uint8_t* point = row_data + static_cast<uint64_t>(col) * msg.point_step;
      Eigen::Vector3f& p = cloud.points_camera[static_cast<size_t>(row) * msg.width + col];
      for (int axis = 0; axis < 3; ++axis) p[axis] = readValue<float>(point + offsets[axis], swap);
    }
  }
  return cloud;
}

DepthImage depthImageFromMsg(const sensor_msgs::Image& msg) {
  const std::string& encoding = msg.encoding;
  const bool millimetres = encoding == "16UC1" || encoding == "mono16";
  const bool metres = encoding == "32FC1";
  if (!millimetres && !metres) {
    throw std::invalid_argument("the depth image's encoding is '" + encoding.substr(0, 32) +
                                "'; allowed: 16UC1 or mono16 (millimetres, 0 = missing) or 32FC1 "
                                "(metres, NaN or 0 = missing)");
  }
  requireFrameSize("depth image", msg.width, msg.height);
  requireRows("depth image", "step", msg.step, millimetres ? "2" : "4", millimetres ? 2 : 4,
              msg.width, msg.height, msg.data.size());
  const bool swap = static_cast<bool>(msg.is_bigendian) != hostIsBigEndian();
  DepthImage image;
  image.width = static_cast<int>(msg.width);
  image.height = static_cast<int>(msg.height);
  image.depth_m.resize(static_cast<size_t>(msg.width) * msg.height);
  const float missing = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t row = 0; row < msg.height; ++row) {
    const uint8_t* row_data = msg.data.data() + static_cast<uint64_t>(row) * msg.step;
    float* out = image.depth_m.data() + static_cast<size_t>(row) * msg.width;
    for (uint32_t col = 0; col < msg.width; ++col) {
      float depth_m;
      if (millimetres) {
        const uint16_t mm = readValue<uint16_t>(row_data + 2 * col, swap);
        depth_m = mm == 0 ? missing : 0.001f * mm;  // as depth_image_proc's DepthTraits
      } else {
        depth_m = readValue<float>(row_data + 4 * col, swap);
        if (!(depth_m > 0.0f)) depth_m = missing;  // NaN, 0, negative: no measurement
      }
      out[col] = depth_m;
    }
  }
  return image;
}

PinholeIntrinsics intrinsicsFromMsg(const sensor_msgs::CameraInfo& msg, int width, int height) {
  if (static_cast<int>(msg.width) != width || static_cast<int>(msg.height) != height) {
    throw std::invalid_argument("the camera info is for " + std::to_string(msg.width) + "x" +
                                std::to_string(msg.height) + " images, the cloud is " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  for (double k : msg.K) {
    if (!std::isfinite(k)) throw std::invalid_argument("the camera info's K is not finite");
  }
  if (msg.K[3] != 0.0 || msg.K[6] != 0.0 || msg.K[7] != 0.0 || msg.K[8] != 1.0) {
    throw std::invalid_argument(
        "the camera info's K is not a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1]");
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

Eigen::Vector3d pointFromMsg(const geometry_msgs::Point& msg) {
  const Eigen::Vector3d p(msg.x, msg.y, msg.z);
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kDefaultMaxCoordinateM) {
    throw std::invalid_argument("the point (" + std::to_string(msg.x) + ", " +
                                std::to_string(msg.y) + ", " + std::to_string(msg.z) +
                                ") is not finite or lies beyond max_coordinate");
  }
  return p;
}

Eigen::AlignedBox3d boundsFromMsg(const std::vector<double>& values) {
  Eigen::AlignedBox3d box;
  if (values.empty()) return box;
  if (values.size() != 6) {
    throw std::invalid_argument("bounds need 6 numbers (xmin ymin zmin xmax ymax zmax), got " +
                                std::to_string(values.size()));
  }
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("the bounds are not finite");
  }
  const Eigen::Vector3d lo(values[0], values[1], values[2]), hi(values[3], values[4], values[5]);
  if (!(lo.array() < hi.array()).all()) {
    throw std::invalid_argument("the bounds are empty: every minimum must lie below its maximum");
  }
  return Eigen::AlignedBox3d(lo, hi);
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

sensor_msgs::PointCloud2 pointsToCloudMsg(const std::vector<Eigen::Vector3f>& points,
                                          const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  msg.height = 1;
  msg.width = static_cast<uint32_t>(points.size());
  const char* names[3] = {"x", "y", "z"};
  for (uint32_t k = 0; k < 3; ++k) {
    sensor_msgs::PointField field;
    field.name = names[k];
    field.offset = 4 * k;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    msg.fields.push_back(field);
  }
  msg.is_bigendian = false;
  msg.point_step = 12;
  msg.row_step = 12 * msg.width;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
  for (size_t i = 0; i < points.size(); ++i) {
    std::memcpy(&msg.data[12 * i], points[i].data(), 12);
  }
  return msg;
}

PlanRequest planRequestFromMsg(const PlanPath::Request& msg) {
  PlanRequest request;
  request.start = pointFromMsg(msg.start);
  request.has_goal = msg.to_goal;
  if (msg.to_goal) request.goal = pointFromMsg(msg.goal);
  request.bounds = boundsFromMsg(msg.bounds);
  for (const auto& p : msg.blacklist) request.blacklist.push_back(pointFromMsg(p));
  request.frontier_clearance = msg.frontier_clearance;
  return request;
}

void fillPlanResponse(const PlanResult& result, const std_msgs::Header& header,
                      PlanPath::Response* response) {
  response->success = true;
  response->goal_type = result.goal_type;
  response->message = result.message;
  response->path = pathToMsg(result.path, header);
  response->length_m = result.length_m;
  response->frontier_centroid.x = result.frontier_centroid.x();
  response->frontier_centroid.y = result.frontier_centroid.y();
  response->frontier_centroid.z = result.frontier_centroid.z();
  response->frontier_normal.x = result.frontier_normal.x();
  response->frontier_normal.y = result.frontier_normal.y();
  response->frontier_normal.z = result.frontier_normal.z();
  response->frontier_area_m2 = result.frontier_area_m2;
  response->frontiers_in_bounds = result.frontiers_in_bounds;
  response->frontiers_blacklisted = result.frontiers_blacklisted;
  response->frontiers_unreached = result.frontiers_unreached;
}

}  // namespace polyhedral_exploration
