#include "polyhedral_exploration/core/world_map.h"

#include "polyhedral_exploration/core/block_operations.h"
#include "polyhedral_exploration/core/block_simplification.h"
#include "polyhedral_exploration/core/box_clipping.h"
#include "polyhedral_exploration/core/deadline.h"
#include "polyhedral_exploration/core/observed_retyping.h"
#include "polyhedral_exploration/core/rounding_repair.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/triangle_crossing.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/core/vertex_welding.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <utility>
#include <vector>

namespace polyhedral_exploration {

using namespace block_operations;  // NOLINT: the map's own internals

std::string blockDefect(const SurfaceMesh& block) { return findDefect(block).reason; }

void WorldMapConfig::validate() const {
  requireInRange("block_size", block_size, closedRange(0.5, 1000.0), "m");
  requireInRange("block_grid_shift", block_grid_shift, Range{0.0, 1.0, false, true}, "blocks");
  requireInRange("simplify_tolerance", simplify_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("frontier_simplify_tolerance", frontier_simplify_tolerance, closedRange(0.0, 1.0),
                 "m");
  requireInRange("boundary_simplify_tolerance", boundary_simplify_tolerance, closedRange(0.0, 1.0),
                 "m");
  requireInRange("collapse_deviation_factor", collapse_deviation_factor, closedRange(0.0, 100.0));
  requireInRange("scan_erosion", scan_erosion, closedRange(0.0, 1.0), "m");
  requireInRange("far_frontier_erosion", far_frontier_erosion, closedRange(0.0, 10.0), "m");
  requireInRange("change_tolerance", change_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("settle_depth", settle_depth, closedRange(0.0, 1.0), "m");
  requireInRange("min_change_area", min_change_area, closedRange(0.0, 100.0), "m^2");
  requireInRange("min_region_area", min_region_area, closedRange(0.0, 100.0), "m^2");
  requireInRange("keyframe_distance", keyframe_distance, closedRange(0.0, 100.0), "m");
  requireInRange("keyframe_angle", keyframe_angle, closedRange(0.0, 180.0), "deg");
  requireInRange("keyframe_news_fraction", keyframe_news_fraction, closedRange(0.0, 1.0));
  requireInRange("union_retries", union_retries, closedRange(0, 10));
  requireInRange("max_coordinate", max_coordinate, aboveRange(0.0, 1e7), "m");
  requireInRange("integration_timeout", integration_timeout, closedRange(0.0, 3600.0), "s");
  requireInRange("sensor_clearance", sensor_clearance, closedRange(0.0, 100.0), "m");
}

WorldMap::WorldMap(const WorldMapConfig& config) : config_(config) { config_.validate(); }

void WorldMap::setConfig(const WorldMapConfig& config) {
  config.validate();
  if ((config.block_size != config_.block_size ||
       config.block_grid_shift != config_.block_grid_shift) &&
      !blocks_.empty()) {
    throw std::invalid_argument(
        "block_size and block_grid_shift cannot change while the map has blocks");
  }
  config_ = config;
}

namespace {

using ScanPrimitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using ScanTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, ScanPrimitive>>;

// A point on the scan's surface, the area it stands for, whether it is observed surface (on an
// obstacle face) rather than frontier, and the scan vertex it lies at (-1: none).
struct SurfaceSample {
  Kernel::Point_3 point;
  double area_m2;
  bool observed;
  int32_t vertex;
};

// Points on the scan's surface, binned by block: on each face its corners and the centres of cells
// at most `spacing` wide in strips parallel to its longest edge (as many strips as its height
// needs: a side face, metres long and centimetres wide, takes a few dozen points, not the ~800 of a
// lattice as fine along every edge). Each stands for an equal share of its face's area.
std::map<BlockKey, std::vector<SurfaceSample>> surfaceSamples(const SurfaceMesh& scan,
                                                              const BlockGrid& grid,
                                                              double spacing) {
  std::map<BlockKey, std::vector<SurfaceSample>> bins;
  std::vector<SurfaceSample> face_samples;
  for (Face f : scan.faces()) {
    const bool observed = faceTypeOf(scan, f) == FaceType::kObstacle;
    // Corners from the longest edge (p, q) round to r.
    std::array<Vertex, 3> corner;
    int filled = 0;
    for (Vertex v : CGAL::vertices_around_face(scan.halfedge(f), scan)) corner[filled++] = v;
    double longest = -1.0;
    int longest_from = 0;
    for (int i = 0; i < 3; ++i) {
      const double squared =
          CGAL::squared_distance(scan.point(corner[i]), scan.point(corner[(i + 1) % 3]));
      if (squared > longest) {
        longest = squared;
        longest_from = i;
      }
    }
    std::rotate(corner.begin(), corner.begin() + longest_from, corner.end());
    const Kernel::Point_3 &p = scan.point(corner[0]), &q = scan.point(corner[1]),
                          &r = scan.point(corner[2]);
    const double area = std::sqrt(CGAL::squared_area(p, q, r));
    const double length = std::sqrt(longest), height = length > 0.0 ? 2.0 * area / length : 0.0;
    face_samples.clear();
    auto add = [&](const Kernel::Point_3& point, int32_t vertex) {
      face_samples.push_back(SurfaceSample{point, 0.0, observed, vertex});
    };
    for (Vertex v : corner) add(scan.point(v), static_cast<int32_t>(v.idx()));
    // The centres of cells about `spacing` wide along strips parallel to (p, q).
    const int strips = std::max(1, static_cast<int>(std::ceil(height / spacing)));
    for (int strip = 0; strip < strips; ++strip) {
      const double t = (strip + 0.5) / strips;
      const Kernel::Point_3 from = p + t * (r - p), to = q + t * (r - q);
      const int cells = std::max(1, static_cast<int>(std::ceil((1.0 - t) * length / spacing)));
      for (int cell = 0; cell < cells; ++cell) add(from + ((cell + 0.5) / cells) * (to - from), -1);
    }
    for (SurfaceSample& sample : face_samples) {
      sample.area_m2 = area / static_cast<double>(face_samples.size());
      bins[grid.keyOf(sample.point.x(), sample.point.y(), sample.point.z())].push_back(sample);
    }
  }
  return bins;
}

bool isFullCube(const SurfaceMesh& mesh) {
  if (mesh.number_of_faces() != 12) return false;
  for (Face f : mesh.faces()) {
    if (faceTypeOf(mesh, f) != FaceType::kBlockBoundary) return false;
  }
  return true;
}

}  // namespace

struct WorldMap::BlockIndex {
  explicit BlockIndex(const SurfaceMesh& block)
      : mesh(&block), tree(faces(block).first, faces(block).second, block), inside(tree) {
    tree.accelerate_distance_queries();
  }
  const SurfaceMesh* mesh;
  ScanTree tree;
  CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, ScanTree> inside;

  // How far p lies outside the block's free space (0 inside).
  double outsideDistance(const Kernel::Point_3& p) const {
    return inside(p) == CGAL::ON_UNBOUNDED_SIDE ? std::sqrt(tree.squared_distance(p)) : 0.0;
  }
  // Whether the scan's surface at `sample` tells the block something new: it lies outside the
  // block's free space, by more than `tolerance` or, if it is observed surface, within `tolerance`
  // of a frontier of the block (the scan sees a surface where the block only knows its free space
  // ends). A sample inside the free space is no news: the union leaves the block as it is there.
  // (Counting observed samples near a frontier inside it too, five views unioned ten rounds over
  // grew the map from 2,626 to 3,564 faces without adding to it: every view was news every time.)
  bool isNews(const SurfaceSample& sample, double tolerance) const {
    if (inside(sample.point) != CGAL::ON_UNBOUNDED_SIDE) return false;
    const auto nearest = tree.closest_point_and_primitive(sample.point);
    const bool near = CGAL::squared_distance(sample.point, nearest.first) <= tolerance * tolerance;
    return !near || (sample.observed && isFrontier(faceTypeOf(*mesh, nearest.second)));
  }
};

const WorldMap::BlockIndex& WorldMap::indexOf(const BlockKey& key) const {
  auto& index = indices_[key];
  if (!index) index = std::make_shared<BlockIndex>(blocks_.at(key));
  return *index;
}

Polyhedron WorldMap::settleIntoMap(const Polyhedron& scan_world,
                                   const Eigen::Vector3d& sensor_world) const {
  const double reach = config_.change_tolerance, depth = config_.settle_depth;
  if (blocks_.empty() || !(depth > 0.0) || !(reach > 0.0)) return scan_world;
  const std::vector<uint8_t> observed = verticesOnType(scan_world, FaceType::kObstacle);
  const BlockGrid grid = this->grid();
  auto keyOf = [&grid](const Eigen::Vector3d& p) { return grid.keyOf(p.x(), p.y(), p.z()); };
  using Hit = ScanTree::Intersection_and_primitive_id<Kernel::Segment_3>::Type;
  std::vector<Hit> hits;
  Polyhedron settled = scan_world;
  for (size_t i = 0; i < settled.vertices.size(); ++i) {
    checkDeadline();
    Eigen::Vector3d& v = settled.vertices[i];
    Eigen::Vector3d ray = v - sensor_world;
    const double range = ray.norm();
    if (!(range > 2.0 * (reach + depth))) continue;  // the sensor's own vertex, or too near it
    ray /= range;
    // Where along the ray, from `reach` before the vertex to `depth` beyond it, the ray leaves the
    // map's free space (through a face the vertex may settle onto) nearest to the vertex.
    const Eigen::Vector3d from = sensor_world + ray * (range - reach),
                          to = sensor_world + ray * (range + depth);
    const Kernel::Segment_3 segment(Kernel::Point_3(from.x(), from.y(), from.z()),
                                    Kernel::Point_3(to.x(), to.y(), to.z()));
    const BlockKey keys[2] = {keyOf(from), keyOf(to)};
    double exit_range = INFINITY;
    for (int k = 0; k < (keys[1] == keys[0] ? 1 : 2); ++k) {
      const auto block = blocks_.find(keys[k]);
      if (block == blocks_.end() || isFullCube(block->second)) continue;
      const SurfaceMesh& mesh = block->second;
      hits.clear();
      indexOf(keys[k]).tree.all_intersections(segment, std::back_inserter(hits));
      for (const Hit& hit : hits) {
        const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&hit.first);
        const FaceType type = faceTypeOf(mesh, hit.second);
        if (p == nullptr || type == FaceType::kBlockBoundary) continue;  // walls are no exit
        if (observed[i] && type != FaceType::kObstacle) continue;
        const auto h = mesh.halfedge(hit.second);
        const Kernel::Vector_3 normal =
            CGAL::cross_product(mesh.point(mesh.target(h)) - mesh.point(mesh.source(h)),
                                mesh.point(mesh.target(mesh.next(h))) - mesh.point(mesh.source(h)));
        if (!(normal * Kernel::Vector_3(ray.x(), ray.y(), ray.z()) > 0.0)) continue;  // an entry
        const double at = (Eigen::Vector3d(p->x(), p->y(), p->z()) - sensor_world).dot(ray);
        if (std::abs(at - range) < std::abs(exit_range - range)) exit_range = at;
      }
    }
    if (std::isfinite(exit_range)) v = sensor_world + ray * std::min(range, exit_range - depth);
  }
  return settled;
}

IntegrationReport WorldMap::integrate(const Polyhedron& scan_world,
                                      const Eigen::Isometry3d& T_world_sensor, ViewRule rule) {
  IntegrationReport report;
  StageClock clock, wall;
  const Eigen::Vector3d sensor_world = T_world_sensor.translation();
  try {
    requirePoseWithin("the sensor pose", T_world_sensor, config_.max_coordinate);
  } catch (const std::invalid_argument& error) {
    report.status = error.what();
    return report;
  }
  const ScopedDeadline deadline(config_.integration_timeout, "integration_timeout");
  std::string known_view;
  if (rule == ViewRule::kPose && !isNewView(T_world_sensor, &known_view)) {
    report.ok = true;
    report.status = "ok: " + known_view;
    return report;
  }
  std::vector<std::pair<BlockKey, SurfaceMesh>> changed;
  const BlockGrid grid = this->grid();
  const SimplifyTolerance tolerance{config_.simplify_tolerance, config_.frontier_simplify_tolerance,
                                    config_.boundary_simplify_tolerance, config_.min_region_area,
                                    config_.collapse_deviation_factor};
  try {
    for (const auto& v : scan_world.vertices) {
      if (!v.allFinite()) throw Rejected("the scan has a non-finite vertex");
      if (v.cwiseAbs().maxCoeff() > config_.max_coordinate) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      "the scan has a vertex at (%g, %g, %g) m; allowed: within max_coordinate "
                      "%g m of the origin",
                      v.x(), v.y(), v.z(), config_.max_coordinate);
        throw Rejected(text);
      }
    }
    // The scan shrunk and settled into the map (where it agrees with it), as it is unioned.
    const Polyhedron settled = settleIntoMap(
        erode(scan_world, sensor_world, config_.scan_erosion, config_.far_frontier_erosion),
        sensor_world);
    report.settle_ms = clock.lapMs();
    // The scan, perturbed for retry k: shrunk by a little more, and shifted by half that much.
    // (Shrinking alone slides vertices along their rays, which leaves the side faces in their
    // planes through the sensor; the shift moves those too.)
    auto scanMesh = [&](int attempt, StageTimes* times) {
      const double extra[6] = {0.0, 0.001, 0.003, 0.009, 0.027, 0.081};
      const double shrink = extra[std::min(attempt, 5)];
      const Eigen::Vector3d shift = 0.5 * shrink * Eigen::Vector3d(0.48, 0.64, 0.6).normalized();
      SurfaceMesh mesh;
      try {
        Polyhedron perturbed = erode(settled, sensor_world, shrink, 0.0);
        for (Eigen::Vector3d& v : perturbed.vertices) v += shift;
        mesh = toSurfaceMesh(perturbed);
      } catch (const std::exception& error) {
        throw Rejected(std::string("the scan is not a polyhedron: ") + error.what());
      }
      if (mesh.is_empty()) throw Rejected("the scan is empty");
      if (!CGAL::is_closed(mesh)) throw Rejected("the scan is not closed");
      if (!(PMP::volume(mesh) > 0.0)) throw Rejected("the scan is not outward-oriented");
      return simplifiedScan(mesh, tolerance, times);
    };
    StageTimes scan_times;
    const SurfaceMesh scan = scanMesh(0, &scan_times);
    // Its simplification counts as clipping; building and checking it, as validation.
    report.clip_ms += scan_times.simplify_ms;
    report.validate_ms += clock.lapMs() - scan_times.simplify_ms;
    report.simplifications_dropped += scan_times.simplifications_dropped;
    const Polyhedron scan_faces = toPolyhedron(scan);  // what clipToBox cuts
    const ScanTree scan_tree(faces(scan).first, faces(scan).second, scan);
    const CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, ScanTree> inside_scan(
        scan_tree);
    const auto samples = surfaceSamples(
        scan, grid, std::min(grid.size_m / 4.0, std::max(0.05, 2.0 * config_.change_tolerance)));
    report.validate_ms += clock.lapMs();

    std::vector<int8_t> vertex_news;  // see the news test below
    const CGAL::Bbox_3 box = PMP::bbox(scan);
    const double spanned =
        static_cast<double>(grid.index(box.xmax()) - grid.index(box.xmin()) + 1) *
        (grid.index(box.ymax()) - grid.index(box.ymin()) + 1) *
        (grid.index(box.zmax()) - grid.index(box.zmin()) + 1);
    if (spanned > kMaxBlocksPerScan) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "the scan spans %.0f blocks of %g m; at most %d (a larger block_size?)",
                    spanned, grid.size_m, kMaxBlocksPerScan);
      throw Rejected(text);
    }
    // The scan's observed surface as measured (neither eroded nor settled), for retyping.
    const ObservedSurface observed_surface(scan_world);
    auto observedFrontiers = [&](const SurfaceMesh& block) {
      auto faces = observed_surface.observedFrontiers(block, config_.change_tolerance);
      report.faces_retyped += static_cast<int>(faces.size());
      return faces;
    };
    for (int32_t x = grid.index(box.xmin()); x <= grid.index(box.xmax()); ++x) {
      for (int32_t y = grid.index(box.ymin()); y <= grid.index(box.ymax()); ++y) {
        for (int32_t z = grid.index(box.zmin()); z <= grid.index(box.zmax()); ++z) {
          checkDeadline();
          const BlockKey key{x, y, z};
          const auto cube = grid.cubeOf(key);
          const auto existing = blocks_.find(key);
          const auto in_block = samples.find(key);
          const bool crossed = in_block != samples.end() || scan_tree.do_intersect(cube.bbox());
          if (!crossed &&
              inside_scan(CGAL::midpoint(cube.min(), cube.max())) != CGAL::ON_BOUNDED_SIDE) {
            continue;  // the scan does not reach this block
          }
          ++report.blocks_touched;
          if (existing != blocks_.end()) {
            // Does the scan extend this block's free space by more than the tolerance anywhere, or
            // see a surface where the block has a frontier?
            if (isFullCube(existing->second)) continue;
            const BlockIndex& index = indexOf(key);
            bool extends = false;
            if (in_block != samples.end()) {
              // A scan vertex is sampled at every face around it (~6): tested once per kind of
              // face (observed or not), by vertex. -1: not yet.
              vertex_news.assign(2 * scan.num_vertices(), -1);  // removed ones included
              double new_area = 0.0;
              for (const auto& sample : in_block->second) {
                checkDeadline();
                bool news;
                if (sample.vertex >= 0) {
                  int8_t& known = vertex_news[2 * sample.vertex + (sample.observed ? 1 : 0)];
                  if (known < 0) known = index.isNews(sample, config_.change_tolerance) ? 1 : 0;
                  news = known == 1;
                } else {
                  news = index.isNews(sample, config_.change_tolerance);
                }
                if (news) new_area += sample.area_m2;
                if (new_area >= config_.min_change_area) {
                  extends = true;
                  break;
                }
              }
            }
            for (int corner = 0; corner < 8 && !extends; ++corner) {
              const Kernel::Point_3 p(corner & 1 ? cube.xmax() : cube.xmin(),
                                      corner & 2 ? cube.ymax() : cube.ymin(),
                                      corner & 4 ? cube.zmax() : cube.zmin());
              extends = inside_scan(p) == CGAL::ON_BOUNDED_SIDE &&
                        index.outsideDistance(p) > config_.change_tolerance;
            }
            report.validate_ms += clock.lapMs();
            if (!extends && config_.change_tolerance > 0.0) {
              // No news for the union; the scan may still see surface where the block has a
              // frontier (inside its free space, where the news test does not look).
              const auto observed = observedFrontiers(existing->second);
              if (!observed.empty()) {
                SurfaceMesh retyped = existing->second;
                markObserved(observed, &retyped);
                changed.emplace_back(key, std::move(retyped));
              }
              clock.lapMs();  // counted in other_ms
              continue;
            }
          }
          // Union the scan's share of the block, retrying with a perturbed scan if it fails.
          SurfaceMesh merged;
          for (int attempt = 0;; ++attempt) {
            try {
              SurfaceMesh piece;
              StageTimes clip, merge;
              merge.measure = config_.measure_simplification;
              if (!crossed) {
                piece = cubeMesh(key, grid);
              } else {
                if (attempt == 0) {
                  piece = clipToBlock(scan, scan_faces, key, grid, tolerance, &clip);
                } else {
                  const SurfaceMesh perturbed = scanMesh(attempt, &clip);
                  piece =
                      clipToBlock(perturbed, toPolyhedron(perturbed), key, grid, tolerance, &clip);
                }
              }
              report.clip_ms += clip.boolean_ms + clip.simplify_ms;
              report.validate_ms += clip.validate_ms;
              if (piece.is_empty()) break;
              if (existing == blocks_.end()) {
                merged = std::move(piece);
              } else {
                merged = booleanWithTypes(existing->second, piece, BooleanOperation::kUnion, key,
                                          grid, tolerance, &merge);
              }
              report.simplifications_dropped +=
                  clip.simplifications_dropped + merge.simplifications_dropped;
              report.frozen_regions += clip.frozen_regions + merge.frozen_regions;
              report.exact_operations += clip.exact_operations + merge.exact_operations;
              report.rounding_repairs += clip.rounding_repairs + merge.rounding_repairs;
              report.clip_fallbacks += clip.clip_fallbacks;
              report.intersection_vertices += merge.intersection_vertices;
              report.unsimplified_faces += merge.unsimplified_faces;
              report.simplification_measured_m2 += merge.measured_m2;
              report.simplification_beyond_m2 += merge.beyond_m2;
              report.simplification_max_m = std::max(report.simplification_max_m, merge.max_m);
              report.union_ms += merge.boolean_ms;
              report.simplify_ms += merge.simplify_ms;
              report.validate_ms += merge.validate_ms;
              break;
            } catch (const Rejected&) {
              if (attempt >= config_.union_retries) throw;
              ++report.retries;
            }
          }
          clock.lapMs();
          if (merged.is_empty()) continue;
          merged = weldedBlock(std::move(merged), key, grid, &report);
          report.validate_ms += clock.lapMs();
          markObserved(observedFrontiers(merged), &merged);
          clock.lapMs();  // counted in other_ms
          changed.emplace_back(key, std::move(merged));
        }
      }
    }
  } catch (const Rejected& rejection) {
    report.status = rejection.what();
    return report;
  } catch (const DeadlineExceeded& timeout) {
    report.status = timeout.what();
    report.timed_out = true;
    return report;
  } catch (const std::bad_alloc&) {
    report.status = "out of memory while integrating the scan";
    return report;
  } catch (const std::exception& error) {
    report.status = std::string("unexpected failure: ") + error.what();
    return report;
  }
  for (const auto& entry : changed) storeBlock(entry.first, entry.second);
  report.blocks_changed = static_cast<int>(changed.size());
  keyframes_.push_back(T_world_sensor);
  report.keyframe = true;
  report.ok = true;
  report.status = "ok";
  report.other_ms = std::max(0.0, wall.lapMs() - report.total_ms());
  return report;
}

void WorldMap::storeBlock(const BlockKey& key, const SurfaceMesh& block) {
  blocks_[key] = toSurfaceMesh(toPolyhedron(block));
  indices_.erase(key);
  revisions_[key] = ++revision_;
}

int WorldMap::weldBlocks() {
  IntegrationReport report;  // only its weld counts
  for (auto& entry : blocks_) {
    const int before = report.welded_clusters;
    const SurfaceMesh welded = weldedBlock(entry.second, entry.first, grid(), &report);
    if (report.welded_clusters != before) storeBlock(entry.first, welded);
  }
  return report.welded_clusters;
}

double WorldMap::shareOutsideFreeSpace(const std::vector<Eigen::Vector3d>& points_world) const {
  if (points_world.empty()) return 0.0;
  const ScopedDeadline deadline(config_.integration_timeout, "integration_timeout");
  const BlockGrid grid = this->grid();
  size_t outside = 0;
  for (const Eigen::Vector3d& p : points_world) {
    checkDeadline();
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > config_.max_coordinate) {
      ++outside;  // nowhere in the map
      continue;
    }
    const BlockKey key = grid.keyOf(p.x(), p.y(), p.z());
    const auto block = blocks_.find(key);
    if (block == blocks_.end()) {
      ++outside;
    } else if (!isFullCube(block->second) && indexOf(key).outsideDistance(Kernel::Point_3(
                                                 p.x(), p.y(), p.z())) > config_.change_tolerance) {
      ++outside;
    }
  }
  return static_cast<double>(outside) / static_cast<double>(points_world.size());
}

}  // namespace polyhedral_exploration
