// Scan -> polyhedron in one call (thesis Scenario 2): prepare the grid, triangulate, reduce, flip
// edges to fit the measured points, refit the vertex depths, close to the camera origin, move into
// the world frame.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_refit.h"
#include "polyhedral_exploration/core/edge_flipping.h"
#include "polyhedral_exploration/core/grid_mesh.h"
#include "polyhedral_exploration/core/mesh_reduction.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace polyhedral_exploration {

struct ScanToPolyhedronConfig {
  ScanPreparationConfig preparation;
  GridTypingConfig typing;
  ReductionConfig reduction;
  EdgeFlipConfig flipping;
  DepthRefitConfig refit;
  bool connect_origin = true;  // false: thesis -o, the open surface instead of a polyhedron

  void validate() const;
};

// Wall-clock milliseconds per stage.
struct ScanStageTimes {
  double prepare_ms = 0.0;      // crop, re-project missing data
  double triangulate_ms = 0.0;  // grid triangulation and face typing
  double reduce_ms = 0.0;       // polygon reduction
  double flip_ms = 0.0;         // data-dependent edge flips
  double refit_ms = 0.0;        // vertex depths fitted to the measured points
  double polyhedron_ms = 0.0;   // closing faces, compaction
  double transform_ms = 0.0;    // camera -> world
  // Calls fn(name, milliseconds) for every stage in pipeline order, by the names the stats use
  // (the field without "_ms"), so that every report lists the same stages.
  template <class Fn>
  void forEachStage(Fn&& fn) const {
    fn("prepare", prepare_ms);
    fn("triangulate", triangulate_ms);
    fn("reduce", reduce_ms);
    fn("flip", flip_ms);
    fn("refit", refit_ms);
    fn("polyhedron", polyhedron_ms);
    fn("transform", transform_ms);
  }
  double total() const {
    double sum = 0.0;
    forEachStage([&sum](const char*, double ms) { sum += ms; });
    return sum;
  }
};

struct ScanPolyhedronResult {
  Polyhedron polyhedron;  // world frame (camera frame for an identity pose)
  ScanStageTimes times;
  ReductionReport reduction;  // grid mesh counts before and after, stop reason, type agreement
  EdgeFlipReport flipping;
  DepthRefitReport refit;
  int valid_pixels = 0;  // measured pixels after cropping
};

// What an evaluation needs beside the result: the measured points (camera frame) and the reduced
// grid mesh.
struct ScanIntermediates {
  std::vector<Eigen::Vector3f> valid_points_camera;
  GridMesh reduced_mesh;
};

// Throws std::invalid_argument (bad configuration, nonsense intrinsics, empty frame) with a
// one-line reason. Fills `intermediates` when given.
ScanPolyhedronResult scanToPolyhedron(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                                      const Eigen::Isometry3d& T_world_camera,
                                      const ScanToPolyhedronConfig& config,
                                      ScanIntermediates* intermediates = nullptr);

}  // namespace polyhedral_exploration
