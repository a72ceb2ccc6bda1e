// ViewPyramid: the distance from a camera's optical centre to what of a triangle its image sees.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "polyhedral_exploration/core/view_pyramid.h"

namespace polyhedral_exploration {
namespace {

const double kInfinity = std::numeric_limits<double>::infinity();

ViewPyramid kinect() { return ViewPyramid(PinholeIntrinsics(), 640, 480); }

TEST(ViewPyramid, ATriangleAcrossTheAxisIsAsFarAsItsPlane) {
  EXPECT_NEAR(kinect().distanceTo({-1.0, -1.0, 2.0}, {1.0, -1.0, 2.0}, {0.0, 1.0, 2.0}), 2.0,
              1e-12);
}

TEST(ViewPyramid, ATriangleBehindOrBesideTheViewIsNotSeen) {
  const ViewPyramid view = kinect();
  EXPECT_EQ(view.distanceTo({-1.0, -1.0, -0.3}, {1.0, -1.0, -0.3}, {0.0, 1.0, -0.3}), kInfinity);
  // Left of the left image edge (x / z < -320 / 525) all along: near, but out of sight.
  EXPECT_EQ(view.distanceTo({-0.3, -1.0, 0.1}, {-0.3, 1.0, 0.1}, {-2.0, 0.0, 2.0}), kInfinity);
}

// A wall beside the camera, parallel to its axis 0.3 m to its right: 0.3 m from the camera, but
// the image sees it only from where x / z = (639.5 - 319.5) / 525 on, at z = 0.3 * 525 / 320.
TEST(ViewPyramid, AWallBesideTheAxisIsSeenOnlyFromWhereTheImageReachesIt) {
  const double z = 0.3 * 525.0 / 320.0;
  EXPECT_NEAR(kinect().distanceTo({0.3, -0.1, 0.0}, {0.3, -0.1, 5.0}, {0.3, 0.1, 0.0}),
              std::hypot(0.3, z), 1e-9);
}

}  // namespace
}  // namespace polyhedral_exploration
