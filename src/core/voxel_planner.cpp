#include "polyhedral_exploration/core/voxel_planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <sstream>
#include <unordered_set>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

void VoxelPlannerConfig::validate() const {
  validateGoalRules(robot_radius, min_frontier_area, min_goal_distance, blacklist_radius);
  requireInRange("cluster_radius", cluster_radius, aboveRange(0.0, 100.0), "m");
  requireInRange("reach_distance", reach_distance, closedRange(0.0, 100.0), "m");
}

namespace {

const int kFaceSteps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// The 26 neighbours' offsets and their lengths (cells).
struct Step {
  int d[3];
  float length;
};
std::vector<Step> neighbourSteps() {
  std::vector<Step> steps;
  for (int z = -1; z <= 1; ++z) {
    for (int y = -1; y <= 1; ++y) {
      for (int x = -1; x <= 1; ++x) {
        if (x == 0 && y == 0 && z == 0) continue;
        steps.push_back(Step{{x, y, z}, std::sqrt(static_cast<float>(x * x + y * y + z * z))});
      }
    }
  }
  return steps;
}
const std::vector<Step> kSteps = neighbourSteps();

bool isFree(const VoxelGrid& grid, const Eigen::Vector3i& c) {
  return grid.state(c.x(), c.y(), c.z()) == VoxelState::kFree;
}

// Cells^2 a cell centre must be from the nearest source cell's centre to keep `metres` from the
// source voxel (its centre less half a voxel).
float clearanceCells2(double metres, double resolution) {
  const double cells = metres / resolution + 0.5;
  return static_cast<float>(cells * cells);
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

VoxelPlannerConfig validated(const VoxelPlannerConfig& config) {
  config.validate();
  return config;
}

}  // namespace

VoxelPlanner::VoxelPlanner(const octomap::OcTree& tree, const VoxelPlannerConfig& config)
    : config_(validated(config)), grid_(tree) {
  obstacle_distance2_.assign(grid_.cells(), kNoSource);
  const std::vector<uint8_t>& states = grid_.states();
  for (int64_t i = 0; i < grid_.cells(); ++i) {
    if (states[i] == static_cast<uint8_t>(VoxelState::kOccupied)) obstacle_distance2_[i] = 0.0f;
  }
  const int size[3] = {grid_.size(0), grid_.size(1), grid_.size(2)};
  squaredDistanceTransform(&obstacle_distance2_, size);
  findFrontiers();
}

void VoxelPlanner::findFrontiers() {
  const double res = grid_.resolution();
  const int64_t n = grid_.cells();
  std::vector<uint8_t> frontier(n, 0);
  for (int64_t i = 0; i < n; ++i) {
    if (grid_.states()[i] != static_cast<uint8_t>(VoxelState::kFree)) continue;
    const Eigen::Vector3i c = grid_.cellAt(i);
    for (const auto& d : kFaceSteps) {
      if (grid_.state(c.x() + d[0], c.y() + d[1], c.z() + d[2]) == VoxelState::kUnknown) {
        frontier[i] = 1;
        break;
      }
    }
  }
  cluster_of_.assign(n, -1);
  const double radius2 = std::pow(config_.cluster_radius / res, 2);
  for (int64_t seed = 0; seed < n; ++seed) {
    if (!frontier[seed] || cluster_of_[seed] >= 0) continue;
    const int32_t id = static_cast<int32_t>(frontiers_.size());
    VoxelFrontier cluster;
    const Eigen::Vector3i origin = grid_.cellAt(seed);
    std::deque<int64_t> open{seed};
    cluster_of_[seed] = id;
    while (!open.empty()) {
      const int64_t i = open.front();
      open.pop_front();
      cluster.cells.push_back(i);
      const Eigen::Vector3i c = grid_.cellAt(i);
      for (const Step& s : kSteps) {
        const Eigen::Vector3i m(c.x() + s.d[0], c.y() + s.d[1], c.z() + s.d[2]);
        if (!grid_.inside(m.x(), m.y(), m.z())) continue;
        const int64_t j = grid_.index(m.x(), m.y(), m.z());
        if (!frontier[j] || cluster_of_[j] >= 0) continue;
        if ((m - origin).cast<double>().squaredNorm() > radius2) continue;
        cluster_of_[j] = id;
        open.push_back(j);
      }
    }
    std::vector<Eigen::Vector3d>& faces = cluster.faces;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    for (int64_t i : cluster.cells) {
      const Eigen::Vector3i c = grid_.cellAt(i);
      for (const auto& d : kFaceSteps) {
        if (grid_.state(c.x() + d[0], c.y() + d[1], c.z() + d[2]) != VoxelState::kUnknown) continue;
        const Eigen::Vector3d step(d[0], d[1], d[2]);
        faces.push_back(grid_.centre(c) + 0.5 * res * step);
        direction += step;
      }
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& f : faces) mean += f;
    mean /= static_cast<double>(faces.size());
    cluster.centroid =
        *std::min_element(faces.begin(), faces.end(), [&](const auto& a, const auto& b) {
          return (a - mean).squaredNorm() < (b - mean).squaredNorm();
        });
    // Faces in opposite directions cancel: a thin free sheet between unknown has no direction.
    cluster.normal = direction.norm() > 1e-9 ? Eigen::Vector3d(direction.normalized())
                                             : Eigen::Vector3d::UnitZ();
    cluster.area_m2 = static_cast<double>(faces.size()) * res * res;
    frontiers_.push_back(std::move(cluster));
  }
}

const std::vector<uint8_t>& VoxelPlanner::robotCells(double frontier_clearance) const {
  if (frontier_clearance == robot_clearance_) return robot_;
  const double res = grid_.resolution();
  const int64_t n = grid_.cells();
  const float obstacle_min2 = clearanceCells2(config_.robot_radius, res);
  std::vector<float> below;  // cells^2 to the nearest unknown voxel under a free one
  float below_min2 = 0.0f;
  if (frontier_clearance > 0.0) {
    below.assign(n, kNoSource);
    for (int64_t i = 0; i < n; ++i) {
      if (grid_.states()[i] != static_cast<uint8_t>(VoxelState::kUnknown)) continue;
      const Eigen::Vector3i c = grid_.cellAt(i);
      if (isFree(grid_, Eigen::Vector3i(c.x(), c.y(), c.z() + 1))) below[i] = 0.0f;
    }
    const int size[3] = {grid_.size(0), grid_.size(1), grid_.size(2)};
    squaredDistanceTransform(&below, size);
    below_min2 = clearanceCells2(frontier_clearance, res);
  }
  robot_.assign(n, 0);
  for (int64_t i = 0; i < n; ++i) {
    robot_[i] = grid_.states()[i] == static_cast<uint8_t>(VoxelState::kFree) &&
                obstacle_distance2_[i] >= obstacle_min2 &&
                (below.empty() || below[i] >= below_min2);
  }
  robot_clearance_ = frontier_clearance;
  return robot_;
}

bool VoxelPlanner::robotFits(int64_t i, double frontier_clearance) const {
  return robotCells(frontier_clearance)[i] != 0;
}

int64_t VoxelPlanner::startCell(const Eigen::Vector3d& start, const std::vector<uint8_t>& robot,
                                bool* moved) const {
  *moved = false;
  const Eigen::Vector3i c = grid_.cellOf(start);
  if (!grid_.inside(c.x(), c.y(), c.z())) return -1;
  const int64_t first = grid_.index(c.x(), c.y(), c.z());
  if (robot[first]) return first;
  // Breadth first through free voxels, nearest steps first, up to reach_distance.
  const int max_steps = static_cast<int>(std::ceil(config_.reach_distance / grid_.resolution()));
  std::deque<std::pair<int64_t, int>> open{{first, 0}};
  std::unordered_set<int64_t> seen{first};
  while (!open.empty()) {
    const auto [i, steps] = open.front();
    open.pop_front();
    if (robot[i]) {
      *moved = true;
      return i;
    }
    if (steps >= max_steps) continue;
    const Eigen::Vector3i u = grid_.cellAt(i);
    for (const Step& s : kSteps) {
      const Eigen::Vector3i m(u.x() + s.d[0], u.y() + s.d[1], u.z() + s.d[2]);
      if (!isFree(grid_, m)) continue;
      const int64_t j = grid_.index(m.x(), m.y(), m.z());
      if (!seen.insert(j).second) continue;
      open.emplace_back(j, steps + 1);
    }
  }
  return -1;
}

bool VoxelPlanner::lineClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const std::vector<uint8_t>& robot) const {
  const double step = 0.25 * grid_.resolution();
  const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= samples; ++k) {
    const Eigen::Vector3i c = grid_.cellOf(a + (b - a) * (static_cast<double>(k) / samples));
    if (!grid_.inside(c.x(), c.y(), c.z()) || !robot[grid_.index(c.x(), c.y(), c.z())]) {
      return false;
    }
  }
  return true;
}

void VoxelPlanner::finishPath(const std::vector<int64_t>& cells, const Eigen::Vector3d& start,
                              const Eigen::Vector3d* end, const std::vector<uint8_t>& robot,
                              PlanResult* result) const {
  // `cells`: the robot's voxels from the start's on, at least that one (`end`, the frontier
  // voxel reached, after).
  std::vector<Eigen::Vector3d> raw{start};
  for (int64_t i : cells) raw.push_back(grid_.centre(grid_.cellAt(i)));
  std::vector<Eigen::Vector3d> path{raw[0], raw[1]};
  if (config_.shortcut) {
    size_t anchor = 1;
    for (size_t j = 2; j < raw.size(); ++j) {
      if (!lineClear(raw[anchor], raw[j], robot)) {
        path.push_back(raw[j - 1]);
        anchor = j - 1;
      }
    }
    if (raw.size() > 2) path.push_back(raw.back());
  } else {
    path.assign(raw.begin(), raw.end());
  }
  if (path.size() > 1 && (path[1] - path[0]).norm() < 1e-9) path.erase(path.begin() + 1);
  if (end != nullptr) {
    path.push_back(*end);
    raw.push_back(*end);
  }
  result->raw_length_m = pathLength(raw);
  result->raw_path = std::move(raw);
  result->path = std::move(path);
  result->length_m = pathLength(result->path);
}

PlanResult VoxelPlanner::plan(const PlanRequest& request) const {
  PlanResult result;
  const std::vector<uint8_t>& robot = robotCells(request.frontier_clearance);
  const double res = grid_.resolution();
  const int64_t n = grid_.cells();

  // Which clusters may be goals, and which voxels end a search.
  std::vector<uint8_t> goal_cluster(frontiers_.size(), 0);
  const double blacklist2 = config_.blacklist_radius * config_.blacklist_radius;
  for (size_t k = 0; k < frontiers_.size(); ++k) {
    const VoxelFrontier& f = frontiers_[k];
    if (f.area_m2 < config_.min_frontier_area) continue;
    if (!request.bounds.isEmpty() &&
        !request.bounds.contains(f.centroid + PlanRequest::kBeyondFrontierM * f.normal)) {
      continue;
    }
    ++result.frontiers_in_bounds;
    const bool blacklisted =
        std::any_of(request.blacklist.begin(), request.blacklist.end(),
                    [&](const auto& b) { return (b - f.centroid).squaredNorm() <= blacklist2; });
    if (blacklisted) {
      ++result.frontiers_blacklisted;
    } else {
      goal_cluster[k] = 1;
    }
  }

  bool moved = false;
  const int64_t start = startCell(request.start, robot, &moved);
  if (start < 0) {
    result.message =
        "the start is not in known free space with the robot's clearance, nor within "
        "reach_distance of it";
    result.frontiers_unreached = result.frontiers_in_bounds - result.frontiers_blacklisted;
    return result;
  }
  if (moved) {
    result.start_moved = true;
    result.message = "the start was moved to the nearest voxel with the robot's clearance";
  }
  int64_t goal = -1;
  if (request.has_goal) {
    const Eigen::Vector3i g = grid_.cellOf(request.goal);
    if (!grid_.inside(g.x(), g.y(), g.z()) || !robot[grid_.index(g.x(), g.y(), g.z())]) {
      result.message = "the goal is not in known free space with the robot's clearance";
      return result;
    }
    goal = grid_.index(g.x(), g.y(), g.z());
  }
  const Eigen::Vector3i goal_cell = goal >= 0 ? grid_.cellAt(goal) : Eigen::Vector3i::Zero();
  const double min_goal2 = config_.min_goal_distance * config_.min_goal_distance;
  const auto isTarget = [&](int64_t i) {
    if (goal >= 0) return i == goal;
    const int32_t k = cluster_of_[i];
    return k >= 0 && goal_cluster[k] &&
           (grid_.centre(grid_.cellAt(i)) - request.start).squaredNorm() >= min_goal2;
  };
  const auto heuristic = [&](const Eigen::Vector3i& c) {
    return goal >= 0 && request.euclidean_heuristic
               ? static_cast<float>((c - goal_cell).cast<double>().norm())
               : 0.0f;
  };

  // Dijkstra (A* to a point) over the robot's voxels; towards frontiers also a last stretch of at
  // most reach_distance through free voxels, which never returns to the robot's voxels.
  if (search_.seen.size() != static_cast<size_t>(n)) {
    search_.seen.assign(n, 0);
    search_.g.resize(n);
    search_.stretch.resize(n);
    search_.parent.resize(n);
  }
  const uint32_t generation = ++search_.generation;
  std::vector<float>& g = search_.g;
  std::vector<float>& stretch = search_.stretch;
  std::vector<int32_t>& parent = search_.parent;
  const auto cost_of = [&](int64_t i) {
    return search_.seen[i] == generation ? g[i] : std::numeric_limits<float>::infinity();
  };
  using Entry = std::pair<float, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  search_.seen[start] = generation;
  g[start] = 0.0f;
  parent[start] = -1;
  open.emplace(heuristic(grid_.cellAt(start)), start);
  const float reach = static_cast<float>(config_.reach_distance / res);
  int64_t reached = -1;
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const Eigen::Vector3i u = grid_.cellAt(i);
    if (f - heuristic(u) > cost_of(i) + 1e-4f) continue;  // a stale entry
    ++result.expanded;
    if (isTarget(i)) {
      reached = i;
      break;
    }
    const bool on_robot = robot[i] != 0;
    for (const Step& s : kSteps) {
      const Eigen::Vector3i m(u.x() + s.d[0], u.y() + s.d[1], u.z() + s.d[2]);
      if (!grid_.inside(m.x(), m.y(), m.z())) continue;
      const int64_t j = grid_.index(m.x(), m.y(), m.z());
      float next_stretch = 0.0f;
      if (!robot[j]) {
        if (goal >= 0 || grid_.states()[j] != static_cast<uint8_t>(VoxelState::kFree)) continue;
        next_stretch = (on_robot ? 0.0f : stretch[i]) + s.length;
        if (next_stretch > reach) continue;
      } else if (!on_robot) {
        continue;  // the stretch never returns to the robot's voxels
      }
      const float cost = g[i] + s.length;
      if (cost >= cost_of(j)) continue;
      search_.seen[j] = generation;
      g[j] = cost;
      stretch[j] = next_stretch;
      parent[j] = static_cast<int32_t>(i);
      open.emplace(cost + heuristic(m), j);
    }
  }
  if (reached < 0) {
    result.frontiers_unreached = result.frontiers_in_bounds - result.frontiers_blacklisted;
    if (goal >= 0) {
      result.message = "the goal is not reachable with the robot's clearance";
    } else {
      std::ostringstream out;
      out << "no reachable frontier: " << result.frontiers_unreached << " of "
          << result.frontiers_in_bounds << " goal-sized frontier clusters in the bounds unreached";
      result.message = out.str();
    }
    return result;
  }
  std::vector<int64_t> cells;
  for (int64_t i = reached; i >= 0; i = parent[i]) cells.push_back(i);
  std::reverse(cells.begin(), cells.end());
  if (goal >= 0) {
    result.goal_type = "point";
    finishPath(cells, request.start, nullptr, robot, &result);
    return result;
  }
  // The robot's part of the path ends at its last robot voxel; the frontier voxel follows.
  while (cells.size() > 1 && !robot[cells.back()]) cells.pop_back();
  const Eigen::Vector3d end = grid_.centre(grid_.cellAt(reached));
  finishPath(cells, request.start, robot[reached] ? nullptr : &end, robot, &result);
  const VoxelFrontier& f = frontiers_[cluster_of_[reached]];
  result.goal_type = "frontier";
  result.frontier_centroid = f.centroid;
  result.frontier_normal = f.normal;
  result.frontier_area_m2 = f.area_m2;
  result.frontiers_unreached = result.frontiers_in_bounds - result.frontiers_blacklisted - 1;
  return result;
}

}  // namespace polyhedral_exploration
