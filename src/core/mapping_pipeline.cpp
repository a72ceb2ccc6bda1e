#include "polyhedral_exploration/core/mapping_pipeline.h"

#include <cstdio>
#include <exception>
#include <utility>
#include <vector>

#include "polyhedral_exploration/core/deadline.h"
#include "polyhedral_exploration/core/rigid_pose.h"
#include "polyhedral_exploration/core/view_pyramid.h"

namespace polyhedral_exploration {
namespace {

// The measured points of `image` every `stride` pixels (rows and columns), nearer than
// `max_depth_m` (optical-axis depth), in the world frame. Throws std::invalid_argument for
// intrinsics that do not fit the image.
std::vector<Eigen::Vector3d> sampledPointsWorld(const DepthImage& image,
                                                const PinholeIntrinsics& intrinsics,
                                                const Eigen::Isometry3d& T_world_camera, int stride,
                                                double min_depth_m, double max_depth_m) {
  intrinsics.validate(image.width, image.height);
  std::vector<Eigen::Vector3d> points;
  for (int v = stride / 2; v < image.height; v += stride) {
    for (int u = stride / 2; u < image.width; u += stride) {
      const double depth_m = image.at(u, v);
      if (!(depth_m >= min_depth_m && depth_m < max_depth_m)) continue;  // missing, NaN, too far
      points.push_back(T_world_camera * intrinsics.pointAtDepth(u, v, depth_m).cast<double>());
    }
  }
  return points;
}

}  // namespace

MappingPipeline::MappingPipeline(const ScanToPolyhedronConfig& scan_config, WorldMap map)
    : scan_config_(scan_config), map_(std::move(map)) {
  scan_config_.validate();
}

void MappingPipeline::setScanConfig(const ScanToPolyhedronConfig& config) {
  config.validate();
  scan_config_ = config;
}

FrameReport MappingPipeline::process(const DepthSource& depth, const PinholeIntrinsics& intrinsics,
                                     const Eigen::Isometry3d& T_world_camera,
                                     Polyhedron* scan_world) {
  StageClock clock;
  FrameReport report = processUntimed(depth, intrinsics, T_world_camera, scan_world);
  report.wall_ms = clock.lapMs();
  return report;
}

FrameReport MappingPipeline::processUntimed(const DepthSource& depth,
                                            const PinholeIntrinsics& intrinsics,
                                            const Eigen::Isometry3d& T_world_camera,
                                            Polyhedron* scan_world) {
  FrameReport report;
  try {
    requirePoseWithin("the camera pose", T_world_camera, map_.config().max_coordinate);
  } catch (const std::invalid_argument& error) {
    report.status = error.what();
    return report;
  }
  std::string known_view;
  const WorldMapConfig& map_config = map_.config();
  const bool new_pose = map_.isNewView(T_world_camera, &known_view);
  // A view near a keyframe (not at one) is still new if its frame sees past what the map knows.
  const bool test_news = !new_pose && map_config.keyframe_news_fraction > 0.0 && !map_.empty() &&
                         !map_.standsAtKeyframe(T_world_camera);
  if (!new_pose && !test_news) {
    report.ok = true;
    report.status = "ok: " + known_view;
    return report;
  }
  const DepthImage& image = depth();
  if (image.width < 2 || image.height < 2 || image.width > kMaxDepthImageSide ||
      image.height > kMaxDepthImageSide ||
      image.depth_m.size() != static_cast<size_t>(image.width) * image.height) {
    report.status = "the depth image is empty or inconsistent (" + std::to_string(image.width) +
                    "x" + std::to_string(image.height) + ", " +
                    std::to_string(image.depth_m.size()) + " values)";
    return report;
  }
  if (map_config.sensor_clearance > 0.0 && !map_.empty()) {
    const double clearance = map_.obstacleDistanceInView(
        T_world_camera, ViewPyramid(intrinsics, image.width, image.height),
        map_config.sensor_clearance);
    if (clearance < map_config.sensor_clearance) {
      char near[160];
      std::snprintf(near, sizeof(near),
                    "ok: not unioned, the sensor sees an obstacle %.2f m away (sensor_clearance "
                    "%.2f m)",
                    clearance, map_config.sensor_clearance);
      report.ok = true;
      report.status = near;
      return report;
    }
  }
  // The news test, the scan and the union together: integrate() keeps its own budget too.
  const ScopedDeadline deadline(map_config.integration_timeout, "integration_timeout");
  try {
    if (test_news) {
      // Beyond the far frontier (pulled in by far_frontier_erosion) no scan puts a surface: such
      // points would always count as news.
      const double max_depth_m =
          scan_config_.preparation.frontier_distance - map_config.far_frontier_erosion;
      report.news_fraction = map_.shareOutsideFreeSpace(
          sampledPointsWorld(image, intrinsics, T_world_camera, kNewsSampleStridePx,
                             scan_config_.preparation.min_depth, max_depth_m));
      if (report.news_fraction < map_config.keyframe_news_fraction) {
        char news[96];
        std::snprintf(news, sizeof(news), ", %.1f%% of its depth points outside the map",
                      100.0 * report.news_fraction);
        report.ok = true;
        report.status = "ok: " + known_view + news;
        return report;
      }
    }
    const ScanPolyhedronResult scan =
        scanToPolyhedron(image, intrinsics, T_world_camera, scan_config_);
    report.scanned = true;
    report.scan_times = scan.times;
    report.scan_faces = scan.polyhedron.faceCount();
    // The view is new (its pose or its news said so above): integrate() need not ask again.
    report.integration =
        map_.integrate(scan.polyhedron, T_world_camera, WorldMap::ViewRule::kNewView);
    report.ok = report.integration.ok;
    report.status = report.integration.status;
    if (scan_world) *scan_world = scan.polyhedron;
  } catch (const DeadlineExceeded& timeout) {
    report.status = timeout.what();
    report.integration.timed_out = true;
  } catch (const std::bad_alloc&) {
    report.status = "out of memory while scanning the frame";
  } catch (const std::exception& error) {  // bad frame: unusable depth, intrinsics, ...
    report.status = std::string("scan failed: ") + error.what();
  }
  return report;
}

}  // namespace polyhedral_exploration
