// Stage 1 of scan -> polyhedron: the cropped depth frame as a grid of camera-frame points, with
// missing data re-projected to the frontier distance (thesis 5.4).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"

namespace polyhedral_exploration {

struct ScanPreparationConfig {
  int crop = 0;  // pixels cut from every side of the frame (thesis -c)
  double frontier_distance =
      8.0;                  // metres; depth of re-projected missing data (thesis -f, Eq. 5.1)
  double min_depth = 0.05;  // metres; valid depths below this count as missing
  // Metres; measured depths beyond this count as missing (a sensor's range; values farther off
  // are a broken driver's, not geometry).
  double max_depth = 20.0;
  // Pixels. A component of missing data (4-connected) this small, not touching the frame's
  // border, is a sensor dropout on a surface, not a view into the unknown: it is filled by
  // interpolating its border's depths instead of becoming a frontier. 0 turns filling off.
  int fill_holes = 64;
  // A larger component of missing data inside the frame (not touching its border) is a shadow or
  // a surface the sensor cannot see, behind which nothing was observed: true re-projects it to the
  // largest depth of the measured pixels around it (at most frontier_distance) instead of to the
  // frontier distance, so that its frontier faces close the hole near the surface rather than a
  // cone of free space through it. false (default): the thesis's rule, all missing data at the
  // frontier distance. Maps bound missing data by bound_missing_within instead; this adds little
  // to it (`build_map --bound-enclosed-missing 1` on the shipped frames: 10,826 faces and 0 failed
  // unions, against 10,768 and 0).
  bool bound_enclosed_missing = false;
  // Pixels. A missing pixel within this many pixels (in rows and columns) of measured depth is
  // re-projected to the largest measured depth in that window (at most frontier_distance): shadow
  // bands beside objects, dark or shiny surfaces and dropouts then close as frontier near the
  // surfaces around them instead of opening thin cones of free space through them, which unions of
  // many views pile up into spikes. Missing data farther from any measurement (the sensor's dead
  // border, open views) keeps the frontier distance. 0 (default): the thesis's rule.
  int bound_missing_within = 0;
  // true: a missing pixel bounded by bound_missing_within takes the smallest depth among the
  // nearest measured pixels left, right, above and below it in its row and column (each within
  // bound_missing_within pixels), not the largest in its window. A surface seen edge-on or from
  // nearer than the sensor's range between a near and a far one then closes at the near one, so
  // that no free space is claimed through it: the rule for maps a robot plans its paths in.
  // false (default): the largest depth in the window (bound_missing_within).
  bool bound_missing_nearest = false;
  // After the crop, also cut the rows and columns at the frame's edges in which at least
  // kDeadLineMissingShare of the pixels are missing: the dead border that depth-to-colour
  // registration leaves (freiburg1 frames: ~36 rows at the top, ~45 columns at the right). It is
  // not a view into the unknown but no view at all; re-projected to the frontier distance it claims
  // cubic metres of free space no sensor saw, and a map's unions carve that through the obstacles
  // other views observed. false (default): the thesis's rule.
  bool crop_dead_border = false;

  // Throws std::invalid_argument with the offending parameter unless the values make sense.
  void validate() const;
};

// Share of missing pixels that makes an edge row or column of the frame dead (crop_dead_border).
constexpr double kDeadLineMissingShare = 0.9;

// Every grid pixel carries a point on its pixel ray: measured points keep their depth; missing ones
// lie at the frontier distance and are marked (thesis 5.4.2, 5.7.1). Grid pixel (col, row) is
// pixel (col + column_offset, row + row_offset) of the original image (the crop, and with
// crop_dead_border the dead rows and columns cut on the left and top).
struct ScanGrid {
  int width = 0;
  int height = 0;
  int column_offset = 0;
  int row_offset = 0;
  PinholeIntrinsics intrinsics;                // of the original image
  std::vector<Eigen::Vector3f> points_camera;  // row-major, camera optical frame, metres
  std::vector<uint8_t> missing;                // 1 where the depth was missing (a frontier point)
  std::vector<uint8_t> filled;                 // 1 where a small hole was filled by interpolation
  int valid_count = 0;                         // pixels with measured depth
  int filled_count = 0;                        // pixels filled (neither measured nor missing)

  int index(int col, int row) const { return row * width + col; }
};

// Crops the frame, fills small holes and re-projects the remaining missing data. Throws
// std::invalid_argument when the intrinsics are nonsense, the crop leaves less than 2x2 pixels, or
// no pixel has a valid depth.
ScanGrid prepareScanGrid(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                         const ScanPreparationConfig& config);

}  // namespace polyhedral_exploration
