// Conversions between ROS messages and the core's types. Each throws std::invalid_argument with a
// one-line reason for a message the core cannot take.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>
#include <Eigen/Geometry>

#include "polyhedral_exploration/PlanPath.h"
#include "polyhedral_exploration/PolyhedralMap.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/plan_request.h"
#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

// An organized cloud (height > 1) with float32 fields x, y, z; NaN points are missing data. Every
// size and offset is checked against the message's bytes (row padding is allowed).
OrganizedCloud organizedCloudFromMsg(const sensor_msgs::PointCloud2& msg);

// A depth image: 16UC1 or mono16 (millimetres, 0 = missing) or 32FC1 (metres; NaN, 0 or negative
// = missing), either byte order; step and data checked against width and height.
DepthImage depthImageFromMsg(const sensor_msgs::Image& msg);

// Pinhole intrinsics of a CameraInfo (K, which must be a finite pinhole matrix), checked against an
// image of width x height (the frame's; a CameraInfo of another size is refused).
PinholeIntrinsics intrinsicsFromMsg(const sensor_msgs::CameraInfo& msg, int width, int height);

// A TF transform as an isometry; refuses non-finite values and a non-unit quaternion.
Eigen::Isometry3d isometryFromMsg(const geometry_msgs::Transform& msg);

// A point in metres: finite and within max_coordinate of the origin.
Eigen::Vector3d pointFromMsg(const geometry_msgs::Point& msg);
// Bounds as xmin ymin zmin xmax ymax zmax (each minimum below its maximum); no values: an empty
// box (no bounds).
Eigen::AlignedBox3d boundsFromMsg(const std::vector<double>& values);

// The frame id without a leading '/' (TUM bags use "/world", tf2 refuses it).
std::string stripLeadingSlash(const std::string& frame_id);

// Every block of the map (walls included, world frame) as a PolyhedralMap message.
PolyhedralMap mapToMsg(const WorldMap& map, const std_msgs::Header& header);

// Two TRIANGLE_LIST markers of `surface`: obstacles white ("obstacles"), frontiers red
// ("frontiers"), in header.frame_id; wound to face into the free space (lit from inside).
visualization_msgs::MarkerArray mapMarkers(const Polyhedron& surface,
                                           const std_msgs::Header& header);

// A SPHERE_LIST marker at the centroids of the frontier faces of at least `min_area_m2`.
visualization_msgs::MarkerArray frontierMarkers(const Polyhedron& surface, double min_area_m2,
                                                const std_msgs::Header& header);

// The path as nav_msgs/Path (identity orientations) and as a LINE_STRIP marker.
nav_msgs::Path pathToMsg(const std::vector<Eigen::Vector3d>& path, const std_msgs::Header& header);
visualization_msgs::Marker pathMarker(const std::vector<Eigen::Vector3d>& path,
                                      const std_msgs::Header& header);

// Points as an unorganized cloud of float32 x, y, z (little-endian, dense).
sensor_msgs::PointCloud2 pointsToCloudMsg(const std::vector<Eigen::Vector3f>& points,
                                          const std_msgs::Header& header);

// The ~plan_path service's request as the planners take it (bounds checked by boundsFromMsg),
// and a planner's result as its answer (success set; plan_ms left to the caller).
PlanRequest planRequestFromMsg(const PlanPath::Request& msg);
void fillPlanResponse(const PlanResult& result, const std_msgs::Header& header,
                      PlanPath::Response* response);

}  // namespace polyhedral_exploration
