// The mapper nodelet's configuration: the core's config structs plus the ROS-side settings, read
// from the private node handle in one place. Parameter names are the core fields' names (and the
// command-line tools' long switches with '-' as '_').
#pragma once

#include <string>

#include <ros/node_handle.h>

#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

struct MapperParameters {
  ScanToPolyhedronConfig scan;
  WorldMapConfig map;
  PlannerConfig planner;
  // "depth": sensor_msgs/Image on `depth` (16UC1 mm or 32FC1 m, as a driver publishes it);
  // "points": an organized sensor_msgs/PointCloud2 on `points` (depth_image_proc's, a stereo
  // camera's).
  std::string input = "depth";
  std::string world_frame = "world";  // frame of the map, the path and the markers
  bool use_tetra_planner = true;      // thesis -t: plan to the nearest frontier after every frame
  double tf_timeout_s = 1.0;          // how long a cloud may wait for its transform, seconds
  std::string load_map;               // a saved map to start from ("" = empty map)
};

// Defaults as build_map's (ScanOptions::finishForMap: 1294 target faces, 4 m frontier distance).
// Throws std::invalid_argument naming the parameter for a value of the wrong type or out of range.
MapperParameters readMapperParameters(const ros::NodeHandle& private_nh);

}  // namespace polyhedral_exploration
