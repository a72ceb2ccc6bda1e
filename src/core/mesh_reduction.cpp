#include "polyhedral_exploration/core/mesh_reduction.h"

#include "polyhedral_exploration/core/grid_reducer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/flat_block_coarsening.h"
#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/hole_triangulation.h"
#include "polyhedral_exploration/core/indexed_min_heap.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/core/vertex_quadric.h"

namespace polyhedral_exploration {

void ReductionConfig::validate() const {
  if (method < 0 || method > 3) {
    throw std::invalid_argument("method is " + std::to_string(method) +
                                "; allowed: 0 (LSQ), 1 (centroid), 2 (plane) or 3 (quadric)");
  }
  if (std::isnan(limit) || limit < 0.0) {
    throw std::invalid_argument("limit must be >= 0 metres (infinity for none)");
  }
  requireInRange("target_faces", target_faces, closedRange(0, 1e8));
  requireInRange("type_change_cost", type_change_cost, closedRange(0.0, 1.0), "m");
  requireInRange("far_frontier_weight", far_frontier_weight, closedRange(0.0, 1.0));
  requireInRange("flat_block_tolerance", flat_block_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("max_type_change", max_type_change, closedRange(0.0, 1.0));
  // 0, or wide enough that the 4096 bands reach far beyond any contribution value.
  if (!(value_band == 0.0 || (value_band >= 0.01 && value_band <= 10.0))) {
    throw std::invalid_argument("value_band must be 0 (exact order) or in [0.01, 10]");
  }
}

using grid_reduction::Reducer;

ReductionReport reduceGridMesh(GridMesh* mesh, const ReductionConfig& config) {
  config.validate();
  const int vertices_before = mesh->vertexCount(), faces_before = mesh->faceCount();
  StageClock clock;
  // A block's points and its fan lie within the tolerance of one plane, so a removed point is
  // at most about twice the tolerance from the new surface: half the limit keeps it.
  const FlatBlockReport flat =
      coarsenFlatBlocks(mesh, std::min(config.flat_block_tolerance, 0.5 * config.limit));
  const double flat_block_ms = clock.lapMs();
  Reducer reducer(mesh, config);
  ReductionReport report = reducer.run();
  report.vertices_before = vertices_before;
  report.faces_before = faces_before;
  report.flat_blocks = flat.blocks;
  report.removed_flat = flat.vertices_removed;
  report.flat_block_ms = flat_block_ms;
  return report;
}

double measureTypeAgreement(const GridMesh& mesh) {
  const int samples = mesh.originalFaceCount();
  std::vector<int> covering(samples, -1);
  long doubly_covered = 0;
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto& fv = mesh.faceVertices(f);
    forEachFaceSample(mesh.pixel(fv[0]), mesh.pixel(fv[1]), mesh.pixel(fv[2]), mesh.width(),
                      [&](int sample) {
                        doubly_covered += covering[sample] >= 0 ? 1 : 0;
                        covering[sample] = f;
                      });
  }
  if (doubly_covered > 0) return -1.0;  // not a partition: the mesh overlaps itself
  long agree = 0;
  for (int s = 0; s < samples; ++s) {
    if (covering[s] >= 0 &&
        isFrontier(mesh.faceType(covering[s])) == isFrontier(mesh.originalFaceType(s))) {
      ++agree;
    }
  }
  return static_cast<double>(agree) / std::max(1, samples);
}

}  // namespace polyhedral_exploration
