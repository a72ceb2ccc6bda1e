#include "polyhedral_exploration/core/mapping_pipeline.h"

#include <exception>
#include <utility>

namespace polyhedral_exploration {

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
  if (!T_world_camera.matrix().allFinite()) {
    report.status = "the camera pose is not finite";
    return report;
  }
  std::string known_view;
  if (!map_.isNewView(T_world_camera, &known_view)) {
    report.ok = true;
    report.status = "ok: " + known_view;
    return report;
  }
  const DepthImage& image = depth();
  try {
    const ScanPolyhedronResult scan =
        scanToPolyhedron(image, intrinsics, T_world_camera, scan_config_);
    report.scanned = true;
    report.scan_times = scan.times;
    report.scan_faces = scan.polyhedron.faceCount();
    report.integration = map_.integrate(scan.polyhedron, T_world_camera);
    report.ok = report.integration.ok;
    report.status = report.integration.status;
    if (scan_world) *scan_world = scan.polyhedron;
  } catch (const std::exception& error) {  // bad frame: unusable depth, intrinsics, ...
    report.status = std::string("scan failed: ") + error.what();
  }
  return report;
}

}  // namespace polyhedral_exploration
