#include "polyhedral_exploration/core/path_planner.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;
using CellBase =
    CGAL::Triangulation_cell_base_with_info_3<int, Kernel,
                                              CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Delaunay =
    CGAL::Delaunay_triangulation_3<Kernel,
                                   CGAL::Triangulation_data_structure_3<VertexBase, CellBase>>;

constexpr int kNotFrontier = -1;
// Metres beyond the robot radius at which obstacle faces get a point in front of them.
constexpr double kClearanceMargin = 0.02;
// Candidates a free point is tried against, and links it keeps (nearest first).
constexpr int kLinkCandidates = 64;
constexpr int kLinks = 8;
// Nodes tried, nearest first, when the start is not in free space.
constexpr int kMoveCandidates = 20000;

Eigen::Vector3d toVector(const Kernel::Point_3& p) { return Eigen::Vector3d(p.x(), p.y(), p.z()); }

std::string formatPoint(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << "(" << p.x() << " " << p.y() << " " << p.z() << ")";
  return out.str();
}

std::string formatMetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f m", metres);
  return text;
}

// A fixed offset in [-1, 1]^3 for grid cell (i, j, k) (a hash: the same map gives the same graph).
Eigen::Vector3d gridJitter(int64_t i, int64_t j, int64_t k) {
  uint64_t x = static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
               static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^
               static_cast<uint64_t>(k) * 0x165667B19E3779F9ull;
  Eigen::Vector3d offset;
  for (int axis = 0; axis < 3; ++axis) {
    x ^= x >> 33;  // splitmix64-style mixing
    x *= 0xFF51AFD7ED558CCDull;
    x ^= x >> 29;
    offset[axis] = static_cast<double>(x >> 11) / static_cast<double>(1ull << 53) * 2.0 - 1.0;
  }
  return offset;
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace

void PlannerConfig::validate() const {
  validateGoalRules(robot_radius, min_frontier_area, min_goal_distance, blacklist_radius);
  requireInRange("frontier_offset", frontier_offset, Range{0.0, 1.0, true, true}, "m");
  requireInRange("sample_spacing", sample_spacing, closedRange(0.05, 10.0), "m");
}

PathPlanner::PathPlanner(const WorldMap& map, const PlannerConfig& config) : config_(config) {
  config_.validate();
  for (const auto& entry : map.blocks()) {
    if (!CGAL::is_closed(entry.second) || !CGAL::is_triangle_mesh(entry.second)) {
      std::ostringstream out;
      out << "map block (" << entry.first.x << ", " << entry.first.y << ", " << entry.first.z
          << ") is not a closed triangle mesh";
      throw std::runtime_error(out.str());
    }
  }
  StageClock clock;
  geometry_ = std::make_unique<FreeSpaceGeometry>(map);
  build_times_.geometry_ms = clock.lapMs();

  // Points to triangulate: the map's vertices, one point just inside every frontier face, one just
  // beyond the clearance in front of every obstacle face.
  const double obstacle_offset = config_.robot_radius + kClearanceMargin;
  std::vector<std::pair<Kernel::Point_3, int>> points;
  for (const auto& entry : map.blocks()) {
    const SurfaceMesh& mesh = entry.second;
    for (auto v : mesh.vertices()) points.emplace_back(mesh.point(v), kNotFrontier);
    for (auto f : mesh.faces()) {
      const FaceType type = faceTypeOf(mesh, f);
      if (type == FaceType::kBlockBoundary) continue;
      const auto h = mesh.halfedge(f);
      const Eigen::Vector3d a = toVector(mesh.point(mesh.source(h)));
      const Eigen::Vector3d b = toVector(mesh.point(mesh.target(h)));
      const Eigen::Vector3d c = toVector(mesh.point(mesh.target(mesh.next(h))));
      const Eigen::Vector3d normal = (b - a).cross(c - a);  // outward, |normal| = 2 area
      const double twice_area = normal.norm();
      if (!(twice_area > 0.0)) continue;
      const Eigen::Vector3d centroid = (a + b + c) / 3.0;
      if (type == FaceType::kObstacle) {
        // A point just beyond the robot's clearance in front of the face: narrow passages get
        // nodes the robot fits at, however coarse the grid.
        const Eigen::Vector3d p = centroid - normal * (obstacle_offset / twice_area);
        if (geometry_->isFree(p))
          points.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), kNotFrontier);
        continue;
      }
      // A point a little farther inside than a path kept clear of the frontiers must stay
      // (PlanRequest::frontier_clearance): thin free space (a view's edge) gets nodes there.
      const Eigen::Vector3d clear_inside = centroid - normal * (kFrontierNodeDepthM / twice_area);
      if (geometry_->isFree(clear_inside))
        points.emplace_back(Kernel::Point_3(clear_inside.x(), clear_inside.y(), clear_inside.z()),
                            kNotFrontier);
      if (twice_area / 2.0 < config_.min_frontier_area) continue;  // never a goal: no node
      const Eigen::Vector3d inside = centroid - normal * (config_.frontier_offset / twice_area);
      points.emplace_back(Kernel::Point_3(inside.x(), inside.y(), inside.z()),
                          static_cast<int>(frontiers_.size()));
      frontiers_.push_back(Frontier{centroid, normal / twice_area, twice_area / 2.0, type});
    }
  }
  // The grid points in free space: cell centres of a grid aligned to the origin, each moved by a
  // fixed pseudo-random fifth of the spacing at most (a regular grid is the Delaunay
  // triangulation's worst case: eight cospherical points per cell send every predicate to exact
  // arithmetic).
  const double h = config_.sample_spacing;
  double grid_points = 0.0;  // bounded before any is tested: hostile settings must not hang
  for (const auto& entry : map.blocks()) {
    const CGAL::Bbox_3 box = PMP::bbox(entry.second);
    grid_points += std::ceil((box.xmax() - box.xmin()) / h + 1) *
                   std::ceil((box.ymax() - box.ymin()) / h + 1) *
                   std::ceil((box.zmax() - box.zmin()) / h + 1);
  }
  if (grid_points > kMaxGridPoints) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "the free-space grid would take %.3g points (sample_spacing %g m over %zu "
                  "blocks); at most %.0f: a larger sample_spacing",
                  grid_points, h, map.blocks().size(), kMaxGridPoints);
    throw std::runtime_error(text);
  }
  for (const auto& entry : map.blocks()) {
    const CGAL::Bbox_3 box = PMP::bbox(entry.second);
    const auto first = [h](double lo) { return static_cast<int64_t>(std::floor(lo / h)); };
    for (int64_t i = first(box.xmin()); (i + 0.5) * h < box.xmax(); ++i) {
      for (int64_t j = first(box.ymin()); (j + 0.5) * h < box.ymax(); ++j) {
        for (int64_t k = first(box.zmin()); (k + 0.5) * h < box.zmax(); ++k) {
          const Eigen::Vector3d p = (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * h +
                                    gridJitter(i, j, k) * (0.2 * h);
          if (geometry_->isFree(p))
            points.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), kNotFrontier);
        }
      }
    }
  }
  build_times_.points_ms = clock.lapMs();
  const Delaunay triangulation(points.begin(), points.end());
  build_times_.tetrahedralize_ms = clock.lapMs();

  // Nodes: the finite cells' centroids, then the frontier faces' inside points.
  std::vector<Delaunay::Cell_handle> cells;
  cells.reserve(triangulation.number_of_finite_cells());
  for (auto c = triangulation.finite_cells_begin(); c != triangulation.finite_cells_end(); ++c) {
    c->info() = static_cast<int>(cells.size());
    cells.push_back(c);
  }
  cell_count_ = static_cast<int>(cells.size());
  nodes_.reserve(cells.size() + frontiers_.size());
  for (const auto& c : cells) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) centroid += toVector(c->vertex(k)->point());
    nodes_.push_back(PlannerNode{centroid / 4.0, false});
  }
  // Edges (both directions): cells through shared facets, frontier faces to the cells around
  // their point; then sorted into CSR by a counting sort.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(4 * cells.size() + 8 * frontiers_.size());
  for (const auto& c : cells) {
    for (int k = 0; k < 4; ++k) {
      const auto n = c->neighbor(k);
      if (!triangulation.is_infinite(n)) edges.emplace_back(c->info(), n->info());
    }
  }
  std::vector<Eigen::Vector3d> frontier_points(frontiers_.size(), Eigen::Vector3d::Zero());
  std::vector<Delaunay::Cell_handle> incident;
  for (auto v = triangulation.finite_vertices_begin(); v != triangulation.finite_vertices_end();
       ++v) {
    if (v->info() == kNotFrontier) continue;
    const int node = cell_count_ + v->info();
    frontier_points[v->info()] = toVector(v->point());
    incident.clear();
    triangulation.incident_cells(v, std::back_inserter(incident));
    for (const auto& c : incident) {
      if (triangulation.is_infinite(c)) continue;
      edges.emplace_back(node, c->info());
      edges.emplace_back(c->info(), node);
    }
  }
  for (const Eigen::Vector3d& p : frontier_points) nodes_.push_back(PlannerNode{p, true});
  offsets_.assign(nodes_.size() + 1, 0);
  for (const auto& e : edges) ++offsets_[e.first + 1];
  for (size_t i = 0; i < nodes_.size(); ++i) offsets_[i + 1] += offsets_[i];
  targets_.resize(edges.size());
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (const auto& e : edges) targets_[fill[e.first]++] = e.second;
  for (auto& states : edge_state_) states.assign(targets_.size(), EdgeState::kUnknown);
  node_clearance_.assign(nodes_.size(), std::numeric_limits<float>::quiet_NaN());
  frontier_clearance_of_.assign(nodes_.size(), std::numeric_limits<float>::quiet_NaN());
  build_times_.graph_ms = clock.lapMs();
}

PathPlanner::~PathPlanner() = default;

PathPlanner::Clearance PathPlanner::nodeClearance(int i) const {
  if (std::isnan(node_clearance_[i]))
    node_clearance_[i] = static_cast<float>(geometry_->obstacleDistance(nodes_[i].position));
  double frontiers = std::numeric_limits<double>::infinity();
  if (frontier_clearance_ > 0.0 && i < cell_count_) {
    if (std::isnan(frontier_clearance_of_[i]))
      frontier_clearance_of_[i] =
          static_cast<float>(geometry_->frontierDistance(nodes_[i].position));
    frontiers = frontier_clearance_of_[i];
  }
  return Clearance{node_clearance_[i], frontiers};
}

PathPlanner::Clearance PathPlanner::clearanceAt(const Eigen::Vector3d& p) const {
  return Clearance{geometry_->obstacleDistance(p), frontier_clearance_ > 0.0
                                                       ? geometry_->frontierDistance(p)
                                                       : std::numeric_limits<double>::infinity()};
}

bool PathPlanner::clear(const Clearance& c, bool of_frontiers) const {
  return c.obstacles >= config_.robot_radius &&
         (!of_frontiers || frontier_clearance_ <= 0.0 || c.frontiers >= frontier_clearance_);
}

bool PathPlanner::inBounds(const Frontier& frontier, const Eigen::AlignedBox3d& bounds) {
  return bounds.isEmpty() ||
         bounds.contains(frontier.centroid + PlanRequest::kBeyondFrontierM * frontier.normal);
}

bool PathPlanner::segmentUsable(const Eigen::Vector3d& a, const Clearance& clearance_a,
                                const Eigen::Vector3d& b, const Clearance& clearance_b,
                                bool of_frontiers) const {
  ++edges_checked_;
  if (!clear(clearance_a, of_frontiers) || !clear(clearance_b, of_frontiers)) return false;
  if (!geometry_->segmentInside(a, b)) return false;
  // Distances to faces are 1-Lipschitz: no point of the segment is nearer than this.
  const double length = (b - a).norm();
  auto keeps = [&](double from_a, double from_b, double clearance, FreeSpaceGeometry::Faces faces) {
    return 0.5 * (from_a + from_b - length) >= clearance ||
           geometry_->segmentClear(a, b, clearance, faces);
  };
  if (!keeps(clearance_a.obstacles, clearance_b.obstacles, config_.robot_radius,
             FreeSpaceGeometry::Faces::kObstacles)) {
    return false;
  }
  return !of_frontiers || frontier_clearance_ <= 0.0 ||
         keeps(clearance_a.frontiers, clearance_b.frontiers, frontier_clearance_,
               FreeSpaceGeometry::Faces::kFrontiers);
}

bool PathPlanner::reachesFrontierNode(const Eigen::Vector3d& cell, const Clearance& clearance,
                                      const Eigen::Vector3d& frontier) const {
  ++edges_checked_;
  return clear(clearance, false) && geometry_->segmentInside(cell, frontier);
}

bool PathPlanner::edgeUsable(int from, int slot) const {
  std::vector<EdgeState>& states = edge_state_[frontier_clearance_ > 0.0 ? 1 : 0];
  EdgeState& state = states[slot];
  if (state == EdgeState::kUnknown) {
    const int to = targets_[slot];
    // Between cells: clear of the obstacles and (with frontier_clearance) the frontiers; between
    // a cell and a frontier's node: see reachesFrontierNode.
    const bool from_cell = from < cell_count_;
    const int cell = from_cell ? from : to, other = from_cell ? to : from;
    const bool usable = other < cell_count_
                            ? segmentUsable(nodes_[from].position, nodeClearance(from),
                                            nodes_[to].position, nodeClearance(to), true)
                            : reachesFrontierNode(nodes_[cell].position, nodeClearance(cell),
                                                  nodes_[other].position);
    state = usable ? EdgeState::kUsable : EdgeState::kBlocked;
    // The reverse slot gets the same answer.
    for (int s = offsets_[to]; s < offsets_[to + 1]; ++s) {
      if (targets_[s] == from) states[s] = state;
    }
  }
  return state == EdgeState::kUsable;
}

std::vector<int> PathPlanner::usableNeighbours(int i) const {
  std::vector<int> result;
  if (i >= cell_count_) return result;  // a frontier's node ends a path
  for (int s = offsets_[i]; s < offsets_[i + 1]; ++s) {
    if (edgeUsable(i, s)) result.push_back(targets_[s]);
  }
  return result;
}

bool PathPlanner::isGoal(int i, const Eigen::Vector3d& start, const Eigen::AlignedBox3d& bounds,
                         const std::vector<Eigen::Vector3d>& blacklist) const {
  if (i < cell_count_ || i >= nodeCount()) return false;
  const Frontier& frontier = frontiers_[i - cell_count_];
  if (frontier.area_m2 < config_.min_frontier_area) return false;
  if (!inBounds(frontier, bounds)) return false;
  if ((frontier.centroid - start).norm() < config_.min_goal_distance) return false;
  for (const auto& p : blacklist) {
    if ((frontier.centroid - p).norm() <= config_.blacklist_radius) return false;
  }
  return true;
}

std::vector<int> PathPlanner::linkedNodes(const Eigen::Vector3d& p) const {
  std::vector<int> links;
  const Clearance clearance = clearanceAt(p);
  if (!geometry_->isFree(p) || !clear(clearance, true)) return links;
  std::vector<std::pair<double, int>> nearest;
  nearest.reserve(nodes_.size());
  for (int i = 0; i < nodeCount(); ++i)
    nearest.emplace_back((nodes_[i].position - p).squaredNorm(), i);
  const size_t candidates = std::min<size_t>(kLinkCandidates, nearest.size());
  std::partial_sort(nearest.begin(), nearest.begin() + candidates, nearest.end());
  for (size_t k = 0; k < candidates && links.size() < static_cast<size_t>(kLinks); ++k) {
    const int i = nearest[k].second;
    if (i >= cell_count_) continue;  // frontier nodes: goals only
    if (segmentUsable(p, clearance, nodes_[i].position, nodeClearance(i), true)) {
      links.push_back(i);
    }
  }
  return links;
}

std::vector<Eigen::Vector3d> PathPlanner::shortcut(const std::vector<Eigen::Vector3d>& path,
                                                   bool ends_at_frontier) const {
  if (path.size() <= 2) return path;
  std::vector<Clearance> clearance(path.size());
  for (size_t i = 0; i < path.size(); ++i) clearance[i] = clearanceAt(path[i]);
  // Into a frontier's node: the graph's last edge as it was checked (reachesFrontierNode), or a
  // shortcut that keeps clear of the obstacles (none when kept clear of the frontiers too).
  auto usable = [&](size_t i, size_t j) {
    if (ends_at_frontier && j + 1 == path.size()) {
      if (j == i + 1) return reachesFrontierNode(path[i], clearance[i], path[j]);
      return frontier_clearance_ <= 0.0 &&
             segmentUsable(path[i], clearance[i], path[j], clearance[j], false);
    }
    return segmentUsable(path[i], clearance[i], path[j], clearance[j], true);
  };
  std::vector<Eigen::Vector3d> result{path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !usable(i, j)) --j;
    result.push_back(path[j]);
    i = j;
  }
  return result;
}

PlanResult PathPlanner::plan(const PlanRequest& request) const {
  if (!request.start.allFinite()) throw std::invalid_argument("the start is not a finite point");
  if (request.has_goal && !request.goal.allFinite())
    throw std::invalid_argument("the goal is not a finite point");
  PlanResult result;
  StageClock clock;
  edges_checked_ = 0;
  requireInRange("frontier_clearance", request.frontier_clearance, closedRange(0.0, 5.0), "m");
  frontier_clearance_ = request.frontier_clearance;
  if (frontier_clearance_ != edge_state_frontier_clearance_) {  // another clearance: edges anew
    edge_state_[1].assign(targets_.size(), EdgeState::kUnknown);
    edge_state_frontier_clearance_ = frontier_clearance_;
  }
  const int n = nodeCount();
  const int source = n, target = n + 1;  // virtual nodes: the start, the point goal

  // Join the start (or, if it is not in free space with clearance, the nearest node that is).
  Eigen::Vector3d start = request.start;
  std::vector<int> start_links = linkedNodes(start);
  if (start_links.empty()) {
    std::vector<std::pair<double, int>> nearest;
    for (int i = 0; i < cell_count_; ++i)
      nearest.emplace_back((nodes_[i].position - start).squaredNorm(), i);
    const size_t candidates = std::min<size_t>(kMoveCandidates, nearest.size());
    std::partial_sort(nearest.begin(), nearest.begin() + candidates, nearest.end());
    for (size_t k = 0; k < candidates && start_links.empty(); ++k) {
      const int i = nearest[k].second;
      if (clear(nodeClearance(i), true) && geometry_->isFree(nodes_[i].position))
        start_links.push_back(i);
    }
    if (start_links.empty()) {
      result.message = "no node of the map is in free space with " +
                       formatMetres(config_.robot_radius) + " clearance";
      result.times.connect_ms = clock.lapMs();
      return result;
    }
    const Eigen::Vector3d moved = nodes_[start_links.front()].position;
    result.start_moved = true;
    result.message = "the start " + formatPoint(start) + " is not in free space with " +
                     formatMetres(config_.robot_radius) + " clearance; starting from the " +
                     "nearest free node " + formatPoint(moved) + ", " +
                     formatMetres((moved - start).norm()) + " away";
    start = moved;
  }
  std::vector<int> goal_links;
  if (request.has_goal) {
    goal_links = linkedNodes(request.goal);
    if (goal_links.empty()) {
      result.message = "the goal " + formatPoint(request.goal) + " is not in free space with " +
                       formatMetres(config_.robot_radius) + " clearance";
      result.times.connect_ms = clock.lapMs();
      return result;
    }
  }
  std::vector<char> joins_goal(request.has_goal ? n : 0, 0);
  for (int i : goal_links) joins_goal[i] = 1;
  result.times.connect_ms = clock.lapMs();

  // A* (h = 0 towards the nearest frontier: Dijkstra, stopping at the first goal taken).
  auto position = [&](int i) -> const Eigen::Vector3d& {
    return i == source ? start : (i == target ? request.goal : nodes_[i].position);
  };
  auto heuristic = [&](int i) {
    return request.has_goal && request.euclidean_heuristic ? (position(i) - request.goal).norm()
                                                           : 0.0;
  };
  std::vector<double> cost(n + 2, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n + 2, -1);
  std::vector<char> closed(n + 2, 0);
  using Entry = std::pair<double, int>;  // (cost + heuristic, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto relax = [&](int from, int to) {
    const double c = cost[from] + (position(to) - position(from)).norm();
    if (c < cost[to]) {
      cost[to] = c;
      parent[to] = from;
      open.emplace(c + heuristic(to), to);
    }
  };
  cost[source] = 0.0;
  open.emplace(heuristic(source), source);
  int reached = -1;
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    ++result.expanded;
    if (u == target || (!request.has_goal && isGoal(u, start, request.bounds, request.blacklist))) {
      reached = u;
      break;
    }
    if (u == source) {
      for (int v : start_links) relax(source, v);
      continue;
    }
    // A frontier's node ends a path only: the edges into it need not keep the robot's clearance.
    if (u >= cell_count_ && u < n) continue;
    for (int s = offsets_[u]; s < offsets_[u + 1]; ++s) {
      const int v = targets_[s];
      if (!closed[v] && edgeUsable(u, s)) relax(u, v);
    }
    if (request.has_goal && joins_goal[u]) relax(u, target);
  }
  result.times.search_ms = clock.lapMs();
  result.edges_checked = edges_checked_;
  for (int i = cell_count_; i < n; ++i) {  // what the frontier goals were, for the caller
    const Frontier& frontier = frontiers_[i - cell_count_];
    if (frontier.area_m2 < config_.min_frontier_area) continue;
    if (!inBounds(frontier, request.bounds)) continue;
    ++result.frontiers_in_bounds;
    const bool blacklisted = std::any_of(
        request.blacklist.begin(), request.blacklist.end(),
        [&](const auto& p) { return (frontier.centroid - p).norm() <= config_.blacklist_radius; });
    result.frontiers_blacklisted += blacklisted ? 1 : 0;
    result.frontiers_unreached += !blacklisted && !closed[i] ? 1 : 0;
  }
  if (reached < 0) {
    result.message += std::string(result.message.empty() ? "" : "; ") +
                      (request.has_goal ? "the goal is not reachable" : "no reachable frontier");
    return result;
  }
  for (int i = reached; i >= 0; i = parent[i]) {
    if (result.raw_path.empty() || position(i) != result.raw_path.back())
      result.raw_path.push_back(position(i));
  }
  std::reverse(result.raw_path.begin(), result.raw_path.end());
  result.raw_length_m = pathLength(result.raw_path);
  if (request.has_goal) {
    result.goal_type = "point";
  } else {
    const Frontier& frontier = frontiers_[reached - cell_count_];
    result.goal_type = "frontier";
    result.frontier_centroid = frontier.centroid;
    result.frontier_normal = frontier.normal;
    result.frontier_area_m2 = frontier.area_m2;
    result.frontier_type = frontier.type;
  }
  result.path = config_.shortcut ? shortcut(result.raw_path, !request.has_goal) : result.raw_path;
  result.length_m = pathLength(result.path);
  result.edges_checked = edges_checked_;
  result.times.shortcut_ms = clock.lapMs();
  return result;
}

}  // namespace polyhedral_exploration
