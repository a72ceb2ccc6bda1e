// octomap_frames and heldout_eval on the shipped Kinect frames: a map holds the points of the
// frames it was built from (near its surface, never deep in its free space), for an OcTree and for
// a polyhedral map alike; bad input is one line and exit 1, a usage mistake exit 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/cli_run.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("pe_octomap_tools_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// The number after "name": at the top level of heldout_eval's JSON (its last occurrence: the
// totals follow the frames).
double lastNumber(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  const size_t at = json.rfind("\"" + name + "\":");
  if (at == std::string::npos) return -1.0;
  return std::atof(json.c_str() + at + name.size() + 3);
}

// heldout_eval on the frames a map was built from (every second one of the first twelve).
std::string ownFrames(const std::string& map_switch, const std::string& output) {
  return std::string(PE_TUM_DIR) + " " + map_switch + " --every 2 --first 0 --max-frames 6 " +
         "--stride 8 --output " + output;
}

}  // namespace

TEST(OctomapTools, ATreeHoldsThePointsOfItsOwnFrames) {
  const std::string tree = scratch("own.bt"), stats = scratch("own.json"),
                    held = scratch("own_heldout.json");
  const pe::testing::CliRun build = pe::testing::runCli(
      PE_OCTOMAP_FRAMES, std::string(PE_TUM_DIR) + " --every 2 --max-frames 6 --stride 2 " +
                             "--output " + tree + " --stats " + stats);
  ASSERT_EQ(build.status, 0) << build.output;
  EXPECT_GT(lastNumber(stats, "occupied_leaves"), 0.0);
  EXPECT_EQ(lastNumber(stats, "file_bytes"), static_cast<double>(fs::file_size(tree)));
  const pe::testing::CliRun run =
      pe::testing::runCli(PE_HELDOUT_EVAL, ownFrames("--octomap " + tree, held));
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_GE(lastNumber(held, "near_share"), 0.95);
  EXPECT_LE(lastNumber(held, "contradicted_share"), 0.01);
}

TEST(OctomapTools, APolyhedralMapHoldsThePointsOfItsOwnFrames) {
  const std::string map = scratch("own.ply"), held = scratch("own_map_heldout.json");
  const pe::testing::CliRun build = pe::testing::runCli(
      PE_BUILD_MAP, std::string(PE_TUM_DIR) + " --every 2 --max-frames 6 --output " + map);
  ASSERT_EQ(build.status, 0) << build.output;
  const pe::testing::CliRun run =
      pe::testing::runCli(PE_HELDOUT_EVAL, ownFrames("--map " + map, held));
  ASSERT_EQ(run.status, 0) << run.output;
  // The scans are reduced to 1,294 faces each: their surface lies within centimetres of the
  // points, not on them (docs/evaluation.md).
  EXPECT_GE(lastNumber(held, "near_share"), 0.9);
  EXPECT_LE(lastNumber(held, "contradicted_share"), 0.1);
}

TEST(OctomapTools, BadInputIsOneLineAndUsageMistakesExit2) {
  const std::string not_a_tree = scratch("not_a_tree.bt");
  std::ofstream(not_a_tree) << "ply\n";
  const pe::testing::CliRun bad_tree =
      pe::testing::runCli(PE_HELDOUT_EVAL, std::string(PE_TUM_DIR) + " --octomap " + not_a_tree);
  EXPECT_EQ(bad_tree.status, 1);
  EXPECT_EQ(pe::testing::lineCount(bad_tree.output), 1) << bad_tree.output;
  EXPECT_NE(bad_tree.output.find(not_a_tree), std::string::npos) << bad_tree.output;
  const pe::testing::CliRun no_map = pe::testing::runCli(
      PE_HELDOUT_EVAL, std::string(PE_TUM_DIR) + " --map " + scratch("missing.ply"));
  EXPECT_EQ(no_map.status, 1);
  EXPECT_EQ(pe::testing::lineCount(no_map.output), 1) << no_map.output;
  EXPECT_EQ(
      pe::testing::runCli(PE_HELDOUT_EVAL, std::string(PE_TUM_DIR) + " --map a --octomap b").status,
      2);
  const pe::testing::CliRun no_folder =
      pe::testing::runCli(PE_OCTOMAP_FRAMES, scratch("no_folder") + " --output " + scratch("x.bt"));
  EXPECT_EQ(no_folder.status, 1);
  EXPECT_EQ(pe::testing::lineCount(no_folder.output), 1) << no_folder.output;
  EXPECT_EQ(pe::testing::runCli(PE_OCTOMAP_FRAMES,
                                std::string(PE_TUM_DIR) + " --output x.bt --resolution 0")
                .status,
            2);
  EXPECT_FALSE(fs::exists("x.bt"));
}
