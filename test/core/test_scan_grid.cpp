// Stage 1 of scan -> polyhedron (thesis 5.4): which pixels become the grid, and where missing data
// is re-projected to.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

pe::PinholeIntrinsics centredIntrinsics(const pe::DepthImage& depth) {
  pe::PinholeIntrinsics k;
  k.cx = (depth.width - 1) / 2.0;
  k.cy = (depth.height - 1) / 2.0;
  return k;
}

void setMissing(pe::DepthImage* depth, int col, int row) {
  depth->depth_m[static_cast<size_t>(row) * depth->width + col] = kMissing;
}

}  // namespace

TEST(ScanGrid, DeadBorderIsCutAndGridPixelsKeepTheirRays) {
  // 5 dead rows at the top, 7 dead columns at the right (each at least 90% missing; the last one
  // keeps a few measured pixels), a live frame elsewhere with missing pixels of its own.
  const int w = 60, h = 40;
  pe::DepthImage depth = pe::testing::planeDepth(w, h, 2.0f);
  for (int col = 0; col < w; ++col) {
    for (int row = 0; row < 5; ++row) setMissing(&depth, col, row);
  }
  for (int row = 0; row < h; ++row) {
    for (int col = w - 7; col < w; ++col) {
      if (!(col == w - 7 && row % 20 == 10)) setMissing(&depth, col, row);
    }
  }
  setMissing(&depth, 10, 20);  // a dropout inside: the frame is not cut there
  for (int col = 0; col < w; col += 2) setMissing(&depth, col, h - 1);  // half missing: live
  const pe::PinholeIntrinsics k = centredIntrinsics(depth);
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;

  const pe::ScanGrid whole = pe::prepareScanGrid(depth, k, prep);
  EXPECT_EQ(whole.width, w);
  EXPECT_EQ(whole.height, h);

  prep.crop_dead_border = true;
  const pe::ScanGrid cut = pe::prepareScanGrid(depth, k, prep);
  EXPECT_EQ(cut.column_offset, 0);
  EXPECT_EQ(cut.row_offset, 5);
  EXPECT_EQ(cut.width, w - 7);
  EXPECT_EQ(cut.height, h - 5);
  // Grid pixel (col, row) is frame pixel (col, row + 5): the same point on the same ray.
  for (int row = 0; row < cut.height; ++row) {
    for (int col = 0; col < cut.width; ++col) {
      const Eigen::Vector3f& p = cut.points_camera[cut.index(col, row)];
      const Eigen::Vector3f& q = whole.points_camera[whole.index(col, row + 5)];
      ASSERT_LT((p - q).norm(), 1e-6f) << "grid pixel " << col << ", " << row;
      ASSERT_EQ(cut.missing[cut.index(col, row)], whole.missing[whole.index(col, row + 5)]);
    }
  }
  EXPECT_EQ(cut.valid_count, whole.valid_count - 2);  // the two measured pixels of a dead column

  // With a uniform crop as well, the dead lines are found inside the cropped window.
  prep.crop = 2;
  const pe::ScanGrid both = pe::prepareScanGrid(depth, k, prep);
  EXPECT_EQ(both.column_offset, 2);
  EXPECT_EQ(both.row_offset, 5);
  EXPECT_EQ(both.width, w - 2 - 7);
  EXPECT_EQ(both.height, h - 5 - 2);
}

TEST(ScanGrid, AFrameWithoutDepthIsRejectedAfterCuttingItsDeadBorder) {
  pe::DepthImage depth = pe::testing::planeDepth(20, 10, 1.0f);
  for (float& z : depth.depth_m) z = kMissing;
  pe::ScanPreparationConfig prep;
  prep.crop_dead_border = true;
  try {
    pe::prepareScanGrid(depth, centredIntrinsics(depth), prep);
    FAIL() << "a frame without depth was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("no valid depth"), std::string::npos) << error.what();
  }
}

namespace {

// 80 x 30 pixels: a near plane (1 m) left of a far one (2 m) with a shadow band of 4 missing
// columns between them (20-23), and a wide missing region on the right (50-79), touching the
// border.
pe::DepthImage nearFarAndMissing() {
  const int w = 80, h = 30;
  pe::DepthImage depth = pe::testing::planeDepth(w, h, 1.0f);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      float& z = depth.depth_m[static_cast<size_t>(row) * w + col];
      if (col >= 24) z = 2.0f;
      if ((col >= 20 && col < 24) || col >= 50) z = kMissing;
    }
  }
  return depth;
}

}  // namespace

TEST(ScanGrid, MissingDataNearMeasurementsTakesTheDeepestDepthAround) {
  const int w = 80, h = 30;
  const pe::DepthImage depth = nearFarAndMissing();
  const pe::PinholeIntrinsics k = centredIntrinsics(depth);
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  prep.frontier_distance = 4.0;
  const int radius = 6;
  prep.bound_missing_within = radius;
  const pe::ScanGrid grid = pe::prepareScanGrid(depth, k, prep);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const int i = grid.index(col, row);
      const bool missing = (col >= 20 && col < 24) || col >= 50;
      ASSERT_EQ(grid.missing[i] != 0, missing) << col << ", " << row;  // still frontier points
      if (!missing) continue;
      // The nearest measured column is at most `radius` away: the deepest measured depth within
      // the window; else the frontier distance.
      const float expected = col < 24 ? 2.0f : (col - 49 <= radius ? 2.0f : 4.0f);
      ASSERT_NEAR(grid.points_camera[i].z(), expected, 1e-5) << col << ", " << row;
    }
  }
  // Never beyond the frontier distance.
  prep.frontier_distance = 1.5;
  const pe::ScanGrid near = pe::prepareScanGrid(depth, k, prep);
  EXPECT_NEAR(near.points_camera[near.index(21, 10)].z(), 1.5f, 1e-5);
  // Off: the thesis's rule, every missing pixel at the frontier distance.
  prep.bound_missing_within = 0;
  const pe::ScanGrid thesis = pe::prepareScanGrid(depth, k, prep);
  EXPECT_NEAR(thesis.points_camera[thesis.index(21, 10)].z(), 1.5f, 1e-5);
  EXPECT_NEAR(thesis.points_camera[thesis.index(52, 10)].z(), 1.5f, 1e-5);
}

// A band of missing data between a near and a far surface (an edge-on wall) closes at the near one
// with bound_missing_nearest; missing data with a measurement above or below takes the nearer of
// those too; beyond the radius in every direction, the frontier distance.
TEST(ScanGrid, BoundsMissingDataAtTheNearestDepthAroundIt) {
  const int h = 30;
  pe::DepthImage depth = nearFarAndMissing();
  for (int col = 70; col < 80; ++col) depth.depth_m[col] = 0.8f;  // near, above the right region
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  prep.frontier_distance = 4.0;
  prep.bound_missing_within = 6;
  prep.bound_missing_nearest = true;
  const pe::ScanGrid grid = pe::prepareScanGrid(depth, centredIntrinsics(depth), prep);
  auto z = [&](int col, int row) { return grid.points_camera[grid.index(col, row)].z(); };
  for (int row = 0; row < h; ++row) {
    for (int col = 20; col < 24; ++col) EXPECT_NEAR(z(col, row), 1.0f, 1e-5) << col << ", " << row;
  }
  EXPECT_NEAR(z(53, 15), 2.0f, 1e-5);  // 4 px right of the 2 m surface
  EXPECT_NEAR(z(60, 15), 4.0f, 1e-5);  // nothing within 6 px
  EXPECT_NEAR(z(75, 5), 0.8f, 1e-5);   // 5 px below the 0.8 m row
  EXPECT_NEAR(z(75, 7), 4.0f, 1e-5);   // 7 px below it
  EXPECT_NEAR(z(52, 3), 2.0f, 1e-5);   // the 2 m surface to the left, nothing above within 6 px
  // The default rule takes the deepest depth in the window: the band at the far surface's.
  prep.bound_missing_nearest = false;
  const pe::ScanGrid deepest = pe::prepareScanGrid(depth, centredIntrinsics(depth), prep);
  EXPECT_NEAR(deepest.points_camera[deepest.index(21, 10)].z(), 2.0f, 1e-5);
}

TEST(ScanGrid, RejectsANegativeRadius) {
  pe::ScanPreparationConfig prep;
  prep.bound_missing_within = -1;
  EXPECT_THROW(prep.validate(), std::invalid_argument);
}
