// Free space a map claims through a scene's surfaces (claimed_free_space): none for a map inside
// the room the start is in; the part past a wall for one that reaches through it, a polyhedral map
// or an OcTree; the tool's figures and its one-line refusals.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "../common/box_polyhedron.h"
#include "../common/box_scene.h"
#include "../common/cli_run.h"
#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/map_io.h"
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

// claimed_through_surfaces_m3 of the tool's JSON (-1 without it).
double claimedIn(const std::string& path) {
  std::ifstream json(path);
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  const size_t at = text.find("\"claimed_through_surfaces_m3\":");
  return at == std::string::npos ? -1.0 : std::atof(text.c_str() + at + 30);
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

TEST(ClaimedFreeSpace, TheToolReportsTheVolumesOrOneLineAndExit1Or2) {
  const std::string dir = ::testing::TempDir() + "pe_claimed_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string map = dir + "/map.ply", scene = dir + "/rooms.ply", out = dir + "/c.json";
  pe::saveMap(map, mapOfBox({0.2, 0.2, 0.2}, {3.0, 3.8, 2.3}));
  {
    const pe::SceneMesh rooms = twoRooms();
    std::ofstream ply(scene);
    ply << "ply\nformat ascii 1.0\nelement vertex " << rooms.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
        << rooms.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : rooms.vertices) ply << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : rooms.triangles) ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  const std::string common = " --bounds \"0 0 0 4 4 2.5\" --voxel 0.1 --ground-plane 0";
  const pe::testing::CliRun ok =
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--map " + map + " --scene " + scene + common +
                                                     " --start \"1 2 1\" --output " + out);
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_NEAR(claimedIn(out), 1.0 * 3.6 * 2.1, 0.3);
  const pe::testing::CliRun no_map =
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--map " + dir + "/none.ply --scene " + scene +
                                                     common + " --start \"1 2 1\"");
  EXPECT_EQ(no_map.status, 1);
  EXPECT_EQ(pe::testing::lineCount(no_map.output), 1) << no_map.output;
  const pe::testing::CliRun outside = pe::testing::runCli(
      PE_CLAIMED_FREE_SPACE, "--map " + map + " --scene " + scene + common + " --start \"9 2 1\"");
  EXPECT_EQ(outside.status, 1);
  EXPECT_EQ(pe::testing::lineCount(outside.output), 1) << outside.output;
  EXPECT_EQ(
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--map " + map + " --scene " + scene +
                                                     " --bounds \"0 0 0 4 4\" --start \"1 2 1\"")
          .status,
      2);

  // An OcTree whose free voxels fill the same box claims the same part through the wall.
  octomap::OcTree tree(0.1);
  for (double x = 0.25; x < 3.0; x += 0.1) {
    for (double y = 0.25; y < 3.8; y += 0.1) {
      for (double z = 0.25; z < 2.3; z += 0.1) tree.updateNode(x, y, z, false);
    }
  }
  const std::string bt = dir + "/map.bt";
  ASSERT_TRUE(tree.writeBinary(bt));
  const pe::testing::CliRun voxels =
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--octomap " + bt + " --scene " + scene + common +
                                                     " --start \"1 2 1\" --output " + out);
  ASSERT_EQ(voxels.status, 0) << voxels.output;
  EXPECT_NEAR(claimedIn(out), 1.0 * 3.6 * 2.1, 0.3);
  const pe::testing::CliRun not_a_tree =
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--octomap " + scene + " --scene " + scene +
                                                     common + " --start \"1 2 1\"");
  EXPECT_EQ(not_a_tree.status, 1);
  EXPECT_EQ(pe::testing::lineCount(not_a_tree.output), 1) << not_a_tree.output;
  EXPECT_EQ(
      pe::testing::runCli(PE_CLAIMED_FREE_SPACE, "--map " + map + " --octomap " + bt + " --scene " +
                                                     scene + common + " --start \"1 2 1\"")
          .status,
      2);
  std::filesystem::remove_all(dir);
}
