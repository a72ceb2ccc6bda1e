#include "polyhedral_exploration/ros/mapper_parameters.h"

#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/ros/parameter_reading.h"

#include "polyhedral_exploration/tools/map_options.h"
#include "polyhedral_exploration/tools/planner_options.h"
#include "polyhedral_exploration/tools/scan_options.h"

#include <algorithm>
#include <stdexcept>

namespace polyhedral_exploration {
MapperParameters readMapperParameters(const ros::NodeHandle& nh) {
  MapperParameters p;
  // Scan (thesis -c -o -f -m and the rest); the stop rule and frontier distance default as in
  // build_map.
  ScanOptions scan;
  ScanToPolyhedronConfig& c = scan.config;
  readParameter(nh, "crop", &c.preparation.crop);
  readParameter(nh, "connect_origin", &c.connect_origin);
  readParameter(nh, "method", &c.reduction.method);
  readNumberParameter(nh, "min_depth", &c.preparation.min_depth);
  readNumberParameter(nh, "max_depth", &c.preparation.max_depth);
  readParameter(nh, "fill_holes", &c.preparation.fill_holes);
  readParameter(nh, "bound_enclosed_missing", &c.preparation.bound_enclosed_missing);
  scan.bound_missing_within_given =
      readParameter(nh, "bound_missing_within", &c.preparation.bound_missing_within);
  readParameter(nh, "bound_missing_nearest", &c.preparation.bound_missing_nearest);
  scan.crop_dead_border_given =
      readParameter(nh, "crop_dead_border", &c.preparation.crop_dead_border);
  readNumberParameter(nh, "occlusion_angle", &c.typing.occlusion_angle);
  readParameter(nh, "occlusion_min_faces", &c.typing.occlusion_min_faces);
  readNumberParameter(nh, "max_type_change", &c.reduction.max_type_change);
  readNumberParameter(nh, "type_change_cost", &c.reduction.type_change_cost);
  scan.pace_type_budget_given =
      readParameter(nh, "pace_type_budget", &c.reduction.pace_type_budget);
  scan.flip_edges_given = readParameter(nh, "flip_edges", &c.flipping.flip_edges);
  scan.far_frontier_weight_given =
      readNumberParameter(nh, "far_frontier_weight", &c.reduction.far_frontier_weight);
  readNumberParameter(nh, "value_band", &c.reduction.value_band);
  readNumberParameter(nh, "flat_block_tolerance", &c.reduction.flat_block_tolerance);
  scan.frontier_distance_given =
      readNumberParameter(nh, "frontier_distance", &c.preparation.frontier_distance);
  scan.limit_given = readNumberParameter(nh, "limit", &c.reduction.limit);
  scan.target_faces_given = readParameter(nh, "target_faces", &c.reduction.target_faces);
  scan.finishForMap();
  p.scan = scan.config;

  // Map and planner (thesis -t): the fields the command-line tools have switches for, by the
  // same names.
  auto underscored = [](std::string name) {
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  };
  for (const auto& field : mapNumberFields(&p.map))
    readNumberParameter(nh, underscored(field.first), field.second);
  readParameter(nh, "union_retries", &p.map.union_retries);
  for (const auto& field : plannerNumberFields(&p.planner))
    readNumberParameter(nh, underscored(field.first), field.second);
  readParameter(nh, "shortcut", &p.planner.shortcut);
  readParameter(nh, "use_tetra_planner", &p.use_tetra_planner);

  // ROS side.
  readParameter(nh, "input", &p.input);
  if (p.input != "depth" && p.input != "points") {
    throw std::invalid_argument("parameter ~input is '" + p.input + "'; allowed: depth or points");
  }
  readParameter(nh, "world_frame", &p.world_frame);
  readNumberParameter(nh, "tf_timeout", &p.tf_timeout_s);
  readParameter(nh, "load_map", &p.load_map);
  if (!p.world_frame.empty() && p.world_frame[0] == '/') p.world_frame.erase(0, 1);
  if (p.world_frame.empty()) throw std::invalid_argument("parameter ~world_frame is empty");
  try {
    requireInRange("tf_timeout", p.tf_timeout_s, closedRange(0.0, 60.0), "s");
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("bad parameter: ") + error.what());
  }

  try {
    p.scan.validate();
    p.map.validate();
    p.planner.validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("bad parameter: ") + error.what());
  }
  return p;
}

}  // namespace polyhedral_exploration
