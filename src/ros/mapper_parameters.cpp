#include "polyhedral_exploration/ros/mapper_parameters.h"

#include "polyhedral_exploration/tools/map_options.h"
#include "polyhedral_exploration/tools/planner_options.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace polyhedral_exploration {
namespace {

// Reads `name` into `value` if it is set; a set value of the wrong type is an error (not the
// default silently).
template <class T>
void read(const ros::NodeHandle& nh, const std::string& name, T* value) {
  if (!nh.hasParam(name)) return;
  if (!nh.getParam(name, *value)) {
    throw std::invalid_argument("parameter ~" + name + " has the wrong type");
  }
}

void readDouble(const ros::NodeHandle& nh, const std::string& name, double* value) {
  if (!nh.hasParam(name)) return;
  int as_int = 0;
  if (nh.getParam(name, *value)) return;
  if (nh.getParam(name, as_int)) {  // "1" in a launch file is an int
    *value = as_int;
    return;
  }
  throw std::invalid_argument("parameter ~" + name + " must be a number");
}

}  // namespace

MapperParameters readMapperParameters(const ros::NodeHandle& nh) {
  MapperParameters p;
  // As build_map: ~1300-face scans, missing data re-projected to 4 m.
  p.scan.reduction.target_faces = 1294;
  p.scan.reduction.limit = std::numeric_limits<double>::infinity();
  p.scan.preparation.frontier_distance = 4.0;

  // Scan (thesis -c -o -f -m and the rest).
  read(nh, "crop", &p.scan.preparation.crop);
  read(nh, "connect_origin", &p.scan.connect_origin);
  readDouble(nh, "frontier_distance", &p.scan.preparation.frontier_distance);
  read(nh, "method", &p.scan.reduction.method);
  readDouble(nh, "min_depth", &p.scan.preparation.min_depth);
  read(nh, "fill_holes", &p.scan.preparation.fill_holes);
  readDouble(nh, "occlusion_angle", &p.scan.typing.occlusion_angle);
  read(nh, "occlusion_min_faces", &p.scan.typing.occlusion_min_faces);
  readDouble(nh, "max_type_change", &p.scan.reduction.max_type_change);
  readDouble(nh, "value_band", &p.scan.reduction.value_band);
  // A limit alone stops at the limit; target_faces alone (or both) as the CLI.
  if (nh.hasParam("limit")) {
    readDouble(nh, "limit", &p.scan.reduction.limit);
    if (!nh.hasParam("target_faces")) p.scan.reduction.target_faces = 0;
  }
  read(nh, "target_faces", &p.scan.reduction.target_faces);

  // Map and planner (thesis -t): the fields the command-line tools have switches for, by the
  // same names.
  auto underscored = [](std::string name) {
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  };
  for (const auto& field : mapNumberFields(&p.map))
    readDouble(nh, underscored(field.first), field.second);
  read(nh, "union_retries", &p.map.union_retries);
  for (const auto& field : plannerNumberFields(&p.planner))
    readDouble(nh, underscored(field.first), field.second);
  read(nh, "shortcut", &p.planner.shortcut);
  read(nh, "use_tetra_planner", &p.use_tetra_planner);

  // ROS side.
  read(nh, "world_frame", &p.world_frame);
  readDouble(nh, "tf_timeout", &p.tf_timeout_s);
  read(nh, "load_map", &p.load_map);
  if (!p.world_frame.empty() && p.world_frame[0] == '/') p.world_frame.erase(0, 1);
  if (p.world_frame.empty()) throw std::invalid_argument("parameter ~world_frame is empty");
  if (!(p.tf_timeout_s >= 0.0)) throw std::invalid_argument("parameter ~tf_timeout must be >= 0");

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
