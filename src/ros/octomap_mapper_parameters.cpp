#include "polyhedral_exploration/ros/octomap_mapper_parameters.h"

#include <stdexcept>
#include <string>

#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/ros/parameter_reading.h"

namespace polyhedral_exploration {

OctomapMapperParameters readOctomapMapperParameters(const ros::NodeHandle& nh) {
  OctomapMapperParameters p;
  p.shared = readMapperParameters(nh);
  const PlannerConfig& shared = p.shared.planner;
  p.planner.robot_radius = shared.robot_radius;
  p.planner.min_frontier_area = shared.min_frontier_area;
  p.planner.min_goal_distance = shared.min_goal_distance;
  p.planner.blacklist_radius = shared.blacklist_radius;
  p.planner.shortcut = shared.shortcut;
  readNumberParameter(nh, "cluster_radius", &p.planner.cluster_radius);
  readNumberParameter(nh, "reach_distance", &p.planner.reach_distance);
  readNumberParameter(nh, "resolution", &p.octomap.resolution);
  readNumberParameter(nh, "prob_hit", &p.octomap.prob_hit);
  readNumberParameter(nh, "prob_miss", &p.octomap.prob_miss);
  readNumberParameter(nh, "clamping_min", &p.octomap.clamping_min);
  readNumberParameter(nh, "clamping_max", &p.octomap.clamping_max);
  readParameter(nh, "stride", &p.stride);
  readNumberParameter(nh, "map_period", &p.map_period);
  try {
    p.octomap.validate();
    p.planner.validate();
    requireInRange("stride", p.stride, closedRange(1, 64));
    requireInRange("map_period", p.map_period, closedRange(0.0, 3600.0), "s");
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("bad parameter: ") + error.what());
  }
  return p;
}

}  // namespace polyhedral_exploration
