// The world map (thesis chapter 2, 4.2.3, 5.6): the union of all observed free space, whose
// boundary faces are obstacles (observed surface) or frontiers (known free space meeting the
// unknown).
//
// The map is split into cubic blocks (block_grid.h); each block holds a closed polyhedron, its
// share of the free space (free space within the block's cube), as a CGAL Surface_mesh with a type
// per face. Faces on a block's walls, where the free space continues into the neighbouring block,
// are typed kBlockBoundary. A scan touches only the blocks it reaches, so the cost of integrating
// it depends on what it touches, not on the size of the map.
//
// integrate(scan) first settles the scan's vertices that agree with the map into it
// (WorldMapConfig::settle_depth) and simplifies the scan as the blocks are, then, for every block
// the scan reaches and says something new about: intersects the scan with the block's cube
// (clipToBox, box_clipping.h; the corefinement where that leaves a case to it), unions
// the piece into the block with PMP::corefine_and_compute_union (types carried by a corefinement
// visitor: sub-faces inherit their parent's type, copies keep theirs; where faces of the two
// operands coincide, obstacle beats frontier, and free space through a wall beats both),
// re-simplifies what the operation changed by edge collapse (block_simplification.h) and checks the
// result (closed, manifold, no degenerate face, free of self-intersections, bounding a volume, with
// small inside-out pieces turned the right way out again). When the check fails, the unsimplified
// union is checked too: if it is broken, the operation is redone with exact constructions and
// rounded, vertices that rounding put on the wrong side of a nearly coplanar face pushed back to
// the exact side (failing that, redone with the scan shrunk a little); if it is valid, the
// simplification is redone with the broken places frozen. Each changed block is then welded
// (vertex_welding.h: clusters of vertices under a micrometre apart merged where the block stays
// valid). All blocks change together or none does:
// a scan that fails anywhere leaves the map exactly as it was and is reported with the reason.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "polyhedral_exploration/core/block_grid.h"
#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/rigid_pose.h"
#include "polyhedral_exploration/core/typed_surface_mesh.h"
#include "polyhedral_exploration/core/view_pyramid.h"

namespace polyhedral_exploration {

struct WorldMapConfig {
  double block_size = 4.0;  // metres, edge of the cubic blocks
  // Block edges: the walls of the block grid lie at (k + block_grid_shift) * block_size on every
  // axis (block_grid.h). World frames put z = 0 on the floor, and a wall along a surface the
  // sensor sees splits it into slivers on both sides wherever its noise crosses the wall: on the
  // shipped frames, with walls at multiples of 4 m (shift 0), the floor at z ~ 0 held 1,269 of the
  // map's 4,752 faces, 374 of them walls, and 55 of its 97 frontier regions were specks on
  // observed surface (bench/map_bench.py); shifted by half a block, 4,438 faces, 278 of them walls,
  // and 17 specks of 55 frontier regions (now, with the collapse tolerance of
  // block_simplification.h, 4,178 faces, 251 walls, 20 of 55 shifted against 4,346, 495, 44 of 85
  // unshifted).
  double block_grid_shift = 0.5;
  // Metres; distance the re-simplification may move obstacles, as the RMS distance of a merged
  // vertex to the planes its vertices absorbed, weighted by area (Garland-Heckbert). An RMS bound
  // lets a small face beside large ones move farther; see collapse_deviation_factor.
  double simplify_tolerance = 0.01;
  // Metres; the same for the rest: frontier and block-wall faces away from any obstacle. They bound
  // the unknown, mostly at the frontier distance (metres away), where the far caps of successive
  // views meet in creases that a centimetre bound would keep forever.
  double frontier_simplify_tolerance = 0.05;
  // Metres; how far the re-simplification may move a type boundary next to an obstacle (where the
  // observed surface ends and a frontier begins) while straightening it; never less than
  // simplify_tolerance, and the surface itself stays within that. Such a boundary is the edge of
  // what a view measured, and the scans are themselves 10-13 mm RMS off the measured points at
  // ~1300 faces (bench/results/reduction_bench.md); held to a centimetre, these curves kept 3,505
  // of the 200-frame map's 5,093 vertices.
  double boundary_simplify_tolerance = 0.02;
  // No single collapse of the re-simplification may move any point of the surface around it by
  // more than this many times its tolerance (above; sampled both ways at the moved vertex, its
  // edges' midpoints and the face centroids). 0: no such bound. Without it, a 12 cm bar reaching
  // out of a 1 m cube lost a 12 cm wedge at its root (the test
  // ReSimplificationKeepsASmallBarBesideLargeFaces). On the shipped frames, 0 / 1 / 2 / 3 / 5 / 10
  // left 4,506 / 6,526 / 5,034 / 4,752 / 4,738 / 4,608 map faces (on noisy surfaces the RMS bound
  // is what smooths the noise), 1 to 5 kept the bar (10 did not), and at 3 union + simplification
  // took 80-84 against 78-81 ms per keyframe (medians, runs in turn). Successive collapses can
  // still add up: at 3, 0.9% of the obstacle surface the unions made moved farther than
  // simplify_tolerance (1.1% at 0), by at most 89 mm, where obstacle specks under min_region_area
  // took a frontier's type and so its tolerance (build_map --measure-simplification).
  double collapse_deviation_factor = 3.0;
  // Metres: each scan is shrunk towards its sensor by this much before the union (vertices slide
  // along their rays, so the scan stays star-shaped). Free space that repeated observations agree
  // on is then already in the map, the union leaves it alone, and the map stops growing from sensor
  // noise; the cost is a margin of this size in front of every obstacle, which is conservative.
  double scan_erosion = 0.0;
  // Metres: the far frontier of each scan (missing data re-projected to the frontier distance) is
  // pulled in towards the sensor by this much more. Successive views put their far caps metres
  // away within centimetres of each other, crossing at grazing angles; pulled in, a new cap lies
  // inside the caps already mapped wherever the view adds less than this, and the union leaves them
  // alone instead of cutting a web of creases into the far frontier. Conservative: the frontier
  // sits this much nearer, in space nothing was measured in.
  double far_frontier_erosion = 0.3;
  // Metres: a block is updated only where the scan extends its free space by more than this. Scans
  // reduced to ~1300 faces deviate from the true surface by centimetres, and the union of many of
  // them would grow by the envelope of those deviations with every frame; below this tolerance a
  // scan says nothing new, unless it observes a surface within it of a frontier of the map. 0:
  // every scan is unioned wherever it reaches.
  double change_tolerance = 0.05;
  // Metres: a scan vertex whose ray leaves the map's free space within change_tolerance of it (the
  // scan agrees with the map there) is moved to this depth inside the map before the union. Two
  // observations of one surface otherwise cross each other everywhere, and the union cuts a web of
  // slivers into both. An observed vertex (on an obstacle face of the scan) settles only onto an
  // obstacle face of the map, so a frontier is never kept where the scan sees a surface. 0: off.
  double settle_depth = 0.02;
  // Square metres: ... and only where the scan surface beyond change_tolerance covers at least this
  // much of the block (thin spikes of flickering missing data and noise tails stay out, and so do
  // news too small to pay for recomputing a block). build_map on the shipped frames with 0.02 /
  // 0.05 / 0.1 / 0.2: 59 / 56 / 52 / 50 block unions, 4,690 / 4,610 / 4,506 / 4,422 faces,
  // obstacle surface 10.85 / 10.87 / 10.78 / 10.71 m^2, volume 6.81 / 6.80 / 6.80 / 6.78 m^3; three
  // runs each in turn, 0.02 against 0.1: union + simplification 102-109 against 72-74 ms per
  // keyframe (medians), 1,779-1,868 against 1,583-1,639 ms summed over the 18 keyframes.
  double min_change_area = 0.1;
  // Square metres: before each re-simplification, a type region smaller than this that borders
  // only one other region (say a speck of one view's frontier on another's observed surface, or of
  // surface in a frontier) takes that region's type; geometry does not change. Such specks are the
  // noise of the views' disagreement, and the boundary curves around them would hold most of the
  // map's vertices. 0: off.
  double min_region_area = 0.02;
  // A scan is unioned only from a new view: its sensor at least keyframe_distance (metres) or
  // keyframe_angle (degrees) away from every view unioned so far. Frames from (nearly) the same
  // view add only their noise; unioning them grows the map by slivers along every nearly coincident
  // surface. 0 and 0: every scan is unioned.
  double keyframe_distance = 0.10;
  double keyframe_angle = 10.0;
  // ... or, however near a keyframe (but not standing at one, see WorldMap::standsAtKeyframe),
  // when at least this share of the depth frame's points (sampled
  // every MappingPipeline::kNewsSampleStridePx pixels, nearer than the far frontier) lies outside
  // the map's free space by more than change_tolerance: a view beside a keyframe that sees past
  // what the keyframes saw (MappingPipeline tests it; the test reads every frame's depth). 0: the
  // pose rule alone. On the shipped frames, 0.05 takes 24 views instead of 18 (9 of them for their
  // news) and 16% more observed surface (12.6 against 10.9 m^2); of the 182 frames tested, the
  // median sees 0.1% of its points outside the map, the most 18%.
  double keyframe_news_fraction = 0.05;
  // Failed unions are retried with the scan shrunk towards the sensor by a little more (1, 3, 9,
  // 27, 81 mm) and shifted by half that: the failures come from near-coincident surfaces, which a
  // perturbation separates.
  int union_retries = 5;
  // Metres: a scan with a vertex, or a sensor, farther than this from the world origin on any axis
  // is refused (a broken pose or cloud, not geometry: the unions' predicates would crawl).
  double max_coordinate = kDefaultMaxCoordinateM;
  // Seconds: an integration (or news test) still running after this long is abandoned, the map
  // left exactly as it was, and the frame reported as such; 0: no limit. Far above a keyframe's
  // cost (docs/map.md), it only stops work that would otherwise hang the mapper.
  double integration_timeout = 10.0;
  // Metres: a frame whose view holds an observed obstacle of the map nearer than this to its
  // sensor is not unioned. A Kinect sees nothing nearer than its minimum range (0.5 m) and nothing
  // edge-on, and the scan re-projects what it misses to the frontier distance: from a doorway, the
  // wall it passes claims free space through the wall, which no later view takes back (the map's
  // free space only grows). Obstacles outside the view hide nothing from it. 0 (default): every
  // frame.
  double sensor_clearance = 0.0;
  // Evaluation: measure how far each re-simplification after a union moved the observed surface
  // (IntegrationReport::simplification_*; build_map --measure-simplification). Slow (on the shipped
  // frames, ~4 s against ~1.5 s for all the unions); changes nothing; off in operation.
  bool measure_simplification = false;

  void validate() const;
};

// Wall-clock milliseconds of one integration, per stage, and what happened.
struct IntegrationReport {
  bool ok = false;
  // "ok"; "ok: no new view (...)" when the keyframe rule skipped the scan; else why the scan was
  // rejected (the map is then unchanged).
  std::string status;
  bool keyframe = false;            // the scan was unioned
  bool timed_out = false;           // abandoned at WorldMapConfig::integration_timeout
  int blocks_touched = 0;           // blocks the scan reaches
  int blocks_changed = 0;           // of them, blocks whose polyhedron changed
  int retries = 0;                  // unions redone with a perturbed scan
  int simplifications_dropped = 0;  // re-simplifications discarded because they broke validity
  int frozen_regions = 0;           // places the re-simplification left alone to keep blocks valid
  int exact_operations = 0;         // booleans redone with exact constructions
  int rounding_repairs = 0;         // of them, rounded results whose crossings were pushed apart
  int clip_fallbacks = 0;           // scan pieces cut by the corefinement where clipToBox could not
  int welded_clusters = 0;          // vertex clusters under kWeldEdgeM welded (vertex_welding.h)
  int welds_refused = 0;            // clusters left: no vertex on all their walls, or invalid
  // Frontier faces of the map that the scan observes as surface (within change_tolerance of its
  // obstacle faces), given the obstacle type (observed_retyping.h).
  int faces_retyped = 0;
  // The unions' results before re-simplification, summed over the changed blocks: vertices the
  // corefinement made where it cut the block with the scan's piece (the intersection curves; what
  // the union's time grows with), and faces (what the re-simplification had to reduce).
  int intersection_vertices = 0;
  int unsimplified_faces = 0;
  // With WorldMapConfig::measure_simplification, summed over the changed blocks: the obstacle
  // surface of the unions' results before re-simplification, about one sample per square
  // centimetre, and its distance to the re-simplified blocks: the area measured (the whole block,
  // most of it unchanged), the area farther than simplify_tolerance, and the largest distance. The
  // measuring's own time falls in other_ms.
  double simplification_measured_m2 = 0.0;
  double simplification_beyond_m2 = 0.0;
  double simplification_max_m = 0.0;
  double settle_ms = 0.0;    // moving the scan's vertices that agree with the map into it
  double clip_ms = 0.0;      // the scan simplified once, and its pieces per block
  double union_ms = 0.0;     // corefinement unions
  double simplify_ms = 0.0;  // re-simplification
  double validate_ms = 0.0;  // closed, manifold, self-intersection checks
  // The rest of the wall time: face-type resolution, mesh copies and conversions, storing the
  // changed blocks (grows with the blocks touched).
  double other_ms = 0.0;
  double total_ms() const {
    return settle_ms + clip_ms + union_ms + simplify_ms + validate_ms + other_ms;
  }
  // Settling, clipping and unions together: the `union_ms` of build_map's stats and ScanStats.
  double unionStageMs() const { return settle_ms + clip_ms + union_ms; }
};

struct MapStats {
  int blocks = 0;
  int faces = 0;  // block walls included
  int vertices = 0;
  size_t bytes = 0;
  double obstacle_area_m2 = 0.0;
  double frontier_area_m2 = 0.0;
  double volume_m3 = 0.0;  // of the known free space
};

// Why `block` is not a valid map block ("" if it is): closed, manifold, no degenerate face, free of
// self-intersections, of positive volume, bounding a volume (no inside-out component).
std::string blockDefect(const SurfaceMesh& block);

class WorldMap {
 public:
  explicit WorldMap(const WorldMapConfig& config = WorldMapConfig());

  // A scan whose bounding box spans more blocks than this is refused before any work (a block size
  // far too small for the sensor's range).
  static constexpr int kMaxBlocksPerScan = 20000;

  // How integrate() decides that a scan comes from a new view.
  enum class ViewRule {
    kPose,     // the keyframe rule: keyframe_distance or keyframe_angle from every earlier view
    kNewView,  // the caller decided the view is new (MappingPipeline: by the pose rule, or because
               // its frame sees news, keyframe_news_fraction)
  };

  // Unions a closed, outward-oriented scan polyhedron (world frame) taken from sensor pose
  // T_world_sensor into the map (from a new view, by `rule`). Never throws for bad input: the
  // report says why it was refused, and the map is then exactly as it was. Runs at most
  // integration_timeout (the report says timed_out).
  IntegrationReport integrate(const Polyhedron& scan_world, const Eigen::Isometry3d& T_world_sensor,
                              ViewRule rule = ViewRule::kPose);

  // Whether integrate() would union a scan from this sensor pose (the keyframe rule): callers may
  // skip computing the scans of views the map already has. `why` (if given) says which keyframe
  // the view repeats.
  bool isNewView(const Eigen::Isometry3d& T_world_sensor, std::string* why = nullptr) const;
  // Whether the sensor stands (nearly) where a keyframe was taken: within kStandingStillShare of
  // keyframe_distance and keyframe_angle of it. The news rule leaves such views alone: the map has
  // a scan from there, and what it still calls news there (points its reduced scans cut corners
  // before) would be scanned again with every frame of a sensor standing still.
  bool standsAtKeyframe(const Eigen::Isometry3d& T_world_sensor) const;
  static constexpr double kStandingStillShare = 0.1;
  // The share of `points_world` (measured surface points, world frame) that lie outside the map's
  // free space by more than change_tolerance: a point in no block counts as outside, one in a full
  // block as inside. 0 for no points. Throws DeadlineExceeded past integration_timeout.
  double shareOutsideFreeSpace(const std::vector<Eigen::Vector3d>& points_world) const;
  // Metres from p to the nearest observed obstacle face of the map, if nearer than `within`;
  // otherwise `within`.
  double obstacleDistance(const Eigen::Vector3d& p, double within) const;
  // Metres from the camera's optical centre to the nearest point of an observed obstacle face that
  // lies inside its view pyramid (camera optical frame), if nearer than `within`; else `within`.
  double obstacleDistanceInView(const Eigen::Isometry3d& T_world_camera, const ViewPyramid& view,
                                double within) const;

  // Counts and memory only (cheap: no areas or volume).
  MapStats size() const;
  MapStats stats() const;
  // The obstacle and frontier faces of all blocks (block walls left out), world frame.
  Polyhedron surface() const;
  const std::map<BlockKey, SurfaceMesh>& blocks() const { return blocks_; }
  const WorldMapConfig& config() const { return config_; }
  BlockGrid grid() const { return BlockGrid{config_.block_size, config_.block_grid_shift}; }
  // Changes the configuration of the scans to come. Throws std::invalid_argument for an invalid
  // one, or one with another block grid while the map has blocks.
  void setConfig(const WorldMapConfig& config);
  bool empty() const { return blocks_.empty(); }

  // The sensor poses of the scans unioned so far (the keyframe rule compares against them).
  const std::vector<Eigen::Isometry3d>& keyframes() const { return keyframes_; }

  // Welds every block as integrate() welds the blocks it changes (vertex_welding.h), where the
  // block stays valid; returns the clusters welded. The loader calls it, so that a map saved before
  // blocks were welded is healed (a block holding such a cluster may fail every later union of it,
  // so integrate() would never get to weld it). A no-op on maps this version saved.
  int weldBlocks();

  // Replaces the content (used by the map loader); every mesh must be a valid closed block.
  void restore(std::map<BlockKey, SurfaceMesh> blocks, std::vector<Eigen::Isometry3d> keyframes) {
    blocks_ = std::move(blocks);
    keyframes_ = std::move(keyframes);
    indices_.clear();
    for (const auto& entry : blocks_) revisions_[entry.first] = ++revision_;
  }

  // A number that changes whenever block `key` changes (0: no such block): what a cache of
  // per-block results keys on.
  uint64_t blockRevision(const BlockKey& key) const {
    const auto it = revisions_.find(key);
    return it == revisions_.end() || !blocks_.count(key) ? 0 : it->second;
  }

 private:
  // Whether a keyframe lies within `share` of keyframe_distance and keyframe_angle of the pose;
  // `why` (if given) names it.
  bool nearKeyframe(const Eigen::Isometry3d& T_world_sensor, double share, std::string* why) const;
  struct BlockIndex;  // AABB tree and inside test of a block, built when first needed
  const BlockIndex& indexOf(const BlockKey& key) const;
  // The least of `within` and distance(a, b, c) over the obstacle faces (corners a, b, c) of the
  // blocks within `within` of p.
  template <typename TriangleDistance>
  double nearestObstacle(const Eigen::Vector3d& p, double within,
                         const TriangleDistance& distance) const;
  // Stores `block` as block `key`, in canonical form (rebuilt from its vertex and face lists, as
  // the loader does), so that a saved and loaded map continues exactly as one that never stopped.
  void storeBlock(const BlockKey& key, const SurfaceMesh& block);
  // The scan with the vertices that agree with the map moved settle_depth inside it (world frame).
  Polyhedron settleIntoMap(const Polyhedron& scan_world, const Eigen::Vector3d& sensor_world) const;

  WorldMapConfig config_;
  std::map<BlockKey, SurfaceMesh> blocks_;
  std::vector<Eigen::Isometry3d> keyframes_;
  mutable std::map<BlockKey, std::shared_ptr<BlockIndex>> indices_;
  std::map<BlockKey, uint64_t> revisions_;
  uint64_t revision_ = 0;
};

}  // namespace polyhedral_exploration
