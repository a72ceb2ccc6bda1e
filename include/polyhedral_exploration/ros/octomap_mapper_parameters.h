// The OctoMap baseline mapper's configuration (octomap_mapper node): the polyhedral mapper's
// parameters for what both share (the scan preparation's missing-data rule and range, the
// planner's robot_radius, min_frontier_area, min_goal_distance, blacklist_radius and shortcut,
// world_frame, tf_timeout; same names, same files), and its own.
#pragma once

#include <ros/node_handle.h>

#include "polyhedral_exploration/core/octomap_insertion.h"
#include "polyhedral_exploration/core/voxel_planner.h"
#include "polyhedral_exploration/ros/mapper_parameters.h"

namespace polyhedral_exploration {

struct OctomapMapperParameters {
  MapperParameters shared;     // read by readMapperParameters
  OctomapConfig octomap;       // resolution, prob_hit, prob_miss, clamping_min, clamping_max
  VoxelPlannerConfig planner;  // the shared planner fields, cluster_radius, reach_distance
  int stride = 2;              // every stride-th pixel in rows and columns is inserted
                               // (config/octomap_mapper.yaml says why)
  double map_period = 1.0;     // seconds (of the frames' stamps): at most one keyframe (a new
                               // view; the planner is rebuilt, the maps published) this often
};

// Throws std::invalid_argument naming the parameter for a value of the wrong type or out of range.
OctomapMapperParameters readOctomapMapperParameters(const ros::NodeHandle& private_nh);

}  // namespace polyhedral_exploration
