// The world map's block grid (block_grid.h): every point lies in the cube of its key, and
// neighbouring blocks compute their shared wall to the same double.
#include <gtest/gtest.h>

#include <random>

#include "polyhedral_exploration/core/block_grid.h"

namespace polyhedral_exploration {
namespace {

TEST(BlockGrid, EveryPointLiesInTheCubeOfItsKey) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-30.0, 30.0);
  for (const BlockGrid grid :
       {BlockGrid{4.0, 0.0}, BlockGrid{4.0, 0.5}, BlockGrid{0.3, 0.25}, BlockGrid{1.0, 0.999}}) {
    for (int k = 0; k < 2000; ++k) {
      const double x = coordinate(random), y = coordinate(random), z = coordinate(random);
      const BlockKey key = grid.keyOf(x, y, z);
      const Kernel::Iso_cuboid_3 cube = grid.cubeOf(key);
      ASSERT_TRUE(cube.xmin() <= x && x < cube.xmax() && cube.ymin() <= y && y < cube.ymax() &&
                  cube.zmin() <= z && z < cube.zmax())
          << "(" << x << ", " << y << ", " << z << ") size " << grid.size_m << " shift "
          << grid.shift;
      // The upper wall of this block is, bit for bit, the lower wall of the next one.
      const BlockKey next{key.x + 1, key.y, key.z};
      EXPECT_EQ(cube.xmax(), grid.cubeOf(next).xmin());
    }
  }
}

TEST(BlockGrid, TheDefaultShiftPutsHalfABlockBetweenTheWallsAndTheWorldOrigin) {
  const BlockGrid grid;  // 4 m blocks shifted by half a block: walls at -2 and 2 around z = 0
  EXPECT_EQ(grid.index(-0.01), grid.index(0.01));
  EXPECT_DOUBLE_EQ(grid.wall(grid.index(0.0)), -2.0);
  EXPECT_DOUBLE_EQ(grid.wall(grid.index(0.0) + 1), 2.0);
  EXPECT_NE((BlockGrid{4.0, 0.0}.index(-0.01)), (BlockGrid{4.0, 0.0}.index(0.01)));
}

}  // namespace
}  // namespace polyhedral_exploration
