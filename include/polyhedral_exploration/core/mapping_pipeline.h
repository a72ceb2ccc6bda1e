// One depth frame through the whole mapping pipeline: the keyframe rule, scan -> polyhedron
// (world frame), union into the world map. The one place the command-line tools and the ROS
// nodelet share, so both do exactly the same work per frame.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

struct FrameReport {
  bool ok = false;       // integrated, or skipped as a view the map already has
  bool scanned = false;  // a new view: its polyhedron was computed
  // "ok", "ok: no new view (...)", or why the frame was rejected (the map is then unchanged).
  std::string status;
  ScanStageTimes scan_times;
  int scan_faces = 0;
  // For a view the pose rule calls known: the share of its sampled depth points outside the map's
  // free space (WorldMapConfig::keyframe_news_fraction); -1 when not tested.
  double news_fraction = -1.0;
  IntegrationReport integration;
  // Wall-clock milliseconds of the whole frame in process(): the stages above and what lies
  // between them (the DepthSource, the keyframe rule, conversions, storing the changed blocks).
  double wall_ms = 0.0;
};

class MappingPipeline {
 public:
  // Continues `map` (empty, or loaded). Throws std::invalid_argument (naming the field) for a bad
  // scan configuration.
  MappingPipeline(const ScanToPolyhedronConfig& scan_config, WorldMap map);

  // The news test (WorldMapConfig::keyframe_news_fraction) samples every this many pixels, in
  // rows and columns: ~1,200 points of a 640x480 frame (build_map on the shipped frames: 7.9 ms a
  // tested frame, median, reading its PNG included).
  static constexpr int kNewsSampleStridePx = 16;

  // Where a frame's depth image comes from; called only for a new view or one to test for news (a
  // view at a keyframe's pose, or any known view when keyframe_news_fraction is 0, costs no reading
  // or decoding). An exception it throws propagates to the caller of process().
  using DepthSource = std::function<const DepthImage&()>;

  // A depth frame taken from T_world_camera (optical frame). Never throws for bad data: the
  // report says why the frame was rejected, and the map is then exactly as it was. `scan_world`,
  // if given, receives the scan polyhedron of a new view (world frame).
  FrameReport process(const DepthSource& depth, const PinholeIntrinsics& intrinsics,
                      const Eigen::Isometry3d& T_world_camera, Polyhedron* scan_world = nullptr);
  FrameReport process(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                      const Eigen::Isometry3d& T_world_camera, Polyhedron* scan_world = nullptr) {
    return process([&depth]() -> const DepthImage& { return depth; }, intrinsics, T_world_camera,
                   scan_world);
  }

  WorldMap& map() { return map_; }
  const WorldMap& map() const { return map_; }
  const ScanToPolyhedronConfig& scanConfig() const { return scan_config_; }
  // For the frames to come; throws std::invalid_argument (naming the field) for a bad one.
  void setScanConfig(const ScanToPolyhedronConfig& config);

 private:
  FrameReport processUntimed(const DepthSource& depth, const PinholeIntrinsics& intrinsics,
                             const Eigen::Isometry3d& T_world_camera, Polyhedron* scan_world);

  ScanToPolyhedronConfig scan_config_;
  WorldMap map_;
};

}  // namespace polyhedral_exploration
