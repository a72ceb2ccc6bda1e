// octomap_frames and heldout_eval on the shipped Kinect frames: a map holds the points of the
// frames it was built from (near its surface, never deep in its free space), for an OcTree and for
// a polyhedral map alike; bad input is one line and exit 1, a usage mistake exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// The states of heldout_eval's --points PLY (after its header; 13 bytes a point, the state last).
std::vector<int> pointStates(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string ply = text.str();
  const size_t end = ply.find("end_header\n");
  const size_t count_at = ply.find("element vertex ");
  if (end == std::string::npos || count_at == std::string::npos) return {};
  const long count = std::atol(ply.c_str() + count_at + 15);
  const size_t body = end + 11;
  if (ply.size() != body + 13 * static_cast<size_t>(count)) return {};
  std::vector<int> states;
  for (long i = 0; i < count; ++i) states.push_back(static_cast<uint8_t>(ply[body + 13 * i + 12]));
  return states;
}

// heldout_eval on the frames a map was built from (every second one of the first twelve).
std::string ownFrames(const std::string& map_switch, const std::string& output) {
  return std::string(PE_TUM_DIR) + " " + map_switch + " --every 2 --first 0 --max-frames 6 " +
         "--stride 8 --output " + output;
}

// Removes the scratch folder when the tests end.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(fs::path(scratch("x")).parent_path(), ignored);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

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
  const std::string points = scratch("own_map_heldout.ply");
  const pe::testing::CliRun run =
      pe::testing::runCli(PE_HELDOUT_EVAL, ownFrames("--map " + map, held) + " --points " + points);
  ASSERT_EQ(run.status, 0) << run.output;
  // The scans are reduced to 1,294 faces each: their surface lies within centimetres of the
  // points, not on them (docs/evaluation.md).
  EXPECT_GE(lastNumber(held, "near_share"), 0.9);
  EXPECT_LE(lastNumber(held, "contradicted_share"), 0.1);
  // --points holds every tested point, its state counted as in the shares.
  const std::vector<int> states = pointStates(points);
  ASSERT_EQ(static_cast<double>(states.size()), lastNumber(held, "points"));
  const auto share = [&](int state) {
    return static_cast<double>(std::count(states.begin(), states.end(), state)) / states.size();
  };
  EXPECT_NEAR(share(0), lastNumber(held, "near_share"), 1e-6);
  EXPECT_NEAR(share(1), lastNumber(held, "contradicted_share"), 1e-6);
  EXPECT_EQ(std::count_if(states.begin(), states.end(), [](int s) { return s > 2; }), 0);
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
