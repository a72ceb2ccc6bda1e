#include "polyhedral_exploration/core/scan_to_polyhedron.h"

#include <utility>

#include "polyhedral_exploration/core/stage_clock.h"

namespace polyhedral_exploration {

void ScanToPolyhedronConfig::validate() const {
  preparation.validate();
  typing.validate();
  reduction.validate();
  flipping.validate();
  refit.validate();
}

ScanPolyhedronResult scanToPolyhedron(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                                      const Eigen::Isometry3d& T_world_camera,
                                      const ScanToPolyhedronConfig& config,
                                      ScanIntermediates* intermediates) {
  config.validate();
  ScanPolyhedronResult result;
  StageClock clock;
  ScanGrid grid = prepareScanGrid(depth, intrinsics, config.preparation);
  result.valid_pixels = grid.valid_count;
  result.times.prepare_ms = clock.lapMs();
  if (intermediates != nullptr) {  // not timed: evaluation only
    intermediates->valid_points_camera.clear();
    intermediates->valid_points_camera.reserve(grid.valid_count);
    for (size_t i = 0; i < grid.points_camera.size(); ++i) {
      if (!grid.missing[i] && !grid.filled[i]) {
        intermediates->valid_points_camera.push_back(grid.points_camera[i]);
      }
    }
    clock.lapMs();
  }
  GridMesh mesh = GridMesh::triangulate(std::move(grid), config.typing);
  result.times.triangulate_ms = clock.lapMs();
  result.reduction = reduceGridMesh(&mesh, config.reduction);
  result.times.reduce_ms = clock.lapMs();
  result.flipping = flipEdgesToFitSurface(&mesh, config.flipping);
  result.times.flip_ms = clock.lapMs();
  result.refit = refitDepths(&mesh, config.refit);
  result.times.refit_ms = clock.lapMs();
  result.polyhedron = buildScanPolyhedron(mesh, config.connect_origin);
  result.times.polyhedron_ms = clock.lapMs();
  transformPolyhedron(T_world_camera, &result.polyhedron);
  result.times.transform_ms = clock.lapMs();
  if (intermediates != nullptr) intermediates->reduced_mesh = std::move(mesh);
  return result;
}

}  // namespace polyhedral_exploration
