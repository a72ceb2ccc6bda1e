// Free space a map claims through a scene's surfaces (claimed_free_space): none for a map inside
// the room the start is in; the part past a wall for one that reaches through it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "../common/box_polyhedron.h"
#include "../common/box_scene.h"
#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/sim/claimed_free_space.h"

namespace pe = polyhedral_exploration;

namespace {

// Two 2 x 4 x 2.5 m rooms side by side, split by a closed wall at x = 2 m (a box's faces each).
pe::SceneMesh twoRooms() {
  pe::SceneMesh scene;
  pe::testing::appendBox(&scene, {0, 0, 0}, {2, 4, 2.5});
  pe::testing::appendBox(&scene, {2, 0, 0}, {4, 4, 2.5});
  return scene;
}

pe::WorldMap mapOfBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  pe::WorldMap map(pe::testing::unionEverythingConfig(4.0));
  const auto report =
      map.integrate(pe::testing::boxPolyhedron(lo, hi, pe::testing::allOf(pe::FaceType::kObstacle)),
                    Eigen::Isometry3d::Identity());
  EXPECT_TRUE(report.ok) << report.status;
  return map;
}

const Eigen::AlignedBox3d kBounds(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 2.5));
const Eigen::Vector3d kStart(1.0, 2.0, 1.0);

}  // namespace

TEST(ClaimedFreeSpace, AMapInsideTheStartsRoomClaimsNothingThroughAWall) {
  const pe::WorldMap map = mapOfBox({0.2, 0.2, 0.2}, {1.8, 3.8, 2.3});
  const pe::ClaimedFreeSpace claimed =
      pe::claimedFreeSpace(pe::FreeSpaceGeometry(map), twoRooms(), kBounds, kStart, 0.1, 0.05);
  EXPECT_NEAR(claimed.free_m3, 1.6 * 3.6 * 2.1, 0.15);
  EXPECT_EQ(claimed.claimed_m3, 0.0);
  EXPECT_EQ(claimed.voxels, 40L * 40 * 25);
}

TEST(ClaimedFreeSpace, AMapThroughAWallClaimsThePartBeyondIt) {
  // Free from x = 0.2 to 3.0 m: the 0.95 m beyond the wall's 5 cm margin are claimed through it.
  const pe::WorldMap map = mapOfBox({0.2, 0.2, 0.2}, {3.0, 3.8, 2.3});
  const pe::ClaimedFreeSpace claimed =
      pe::claimedFreeSpace(pe::FreeSpaceGeometry(map), twoRooms(), kBounds, kStart, 0.1, 0.05);
  EXPECT_NEAR(claimed.free_m3, 2.8 * 3.6 * 2.1, 0.25);
  EXPECT_NEAR(claimed.claimed_m3, 1.0 * 3.6 * 2.1, 0.3);
  EXPECT_THROW(pe::claimedFreeSpace(pe::FreeSpaceGeometry(map), twoRooms(), kBounds,
                                    Eigen::Vector3d(2.0, 2.0, 1.0), 0.1, 0.05),
               std::invalid_argument)
      << "a start on the wall";
}
