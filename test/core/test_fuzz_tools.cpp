// Fuzz tests of the command-line tools on mutated files and folders (see test_fuzz_inputs.cpp for
// the readers): exit status, one line on failure, no signal, no hang, bounded memory, no output
// unless they succeed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <png.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "../common/box_polyhedron.h"
#include "../common/fuzz_files.h"
#include "../common/heap_meter.h"
#include "../common/mutator.h"
#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/pcd_io.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/tum_dataset.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;
using pe::testing::fileBytes;
using pe::testing::Mutator;
using pe::testing::roomFrame;
using pe::testing::TempDir;
using pe::testing::withPngCrcsFixed;
using pe::testing::writeBytes;

namespace {

// One run of a tool: its exit status (-signal when a signal ended it), stderr, peak memory.
struct ToolRun {
  int status = 0;
  std::string error;
  long max_rss_kb = 0;
  bool timed_out = false;
};

// Runs `argv` with stdout discarded and stderr captured, killed after `timeout_s`.
ToolRun runTool(const std::vector<std::string>& argv, double timeout_s) {
  char pattern[] = "/tmp/pe_fuzz_err_XXXXXX";
  const int error_fd = ::mkstemp(pattern);
  const pid_t child = ::fork();
  if (child == 0) {
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    ::dup2(error_fd, 2);
    std::vector<char*> args;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ToolRun run;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  struct rusage usage {};
  while (::wait4(child, &status, WNOHANG, &usage) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(child, SIGKILL);
      run.timed_out = true;
      ::wait4(child, &status, 0, &usage);
      break;
    }
    ::usleep(2000);
  }
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  run.max_rss_kb = usage.ru_maxrss;
  ::close(error_fd);
  run.error = fileBytes(pattern);
  std::remove(pattern);
  return run;
}

int lineCount(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

int linesStartingWith(const std::string& text, const std::string& prefix) {
  std::istringstream lines(text);
  int count = 0;
  for (std::string line; std::getline(lines, line);) count += line.rfind(prefix, 0) == 0;
  return count;
}

}  // namespace

// The command-line tools on mutated files and folders: exit status 0 or 1 (2 only for usage),
// one line on stderr when they fail, no signal, no hang, memory near that of a valid input, and
// no output file unless they succeed.
TEST(Fuzz, ToolsOnMutatedInputsExitCleanly) {
  const TempDir dir;
  pe::PinholeIntrinsics k;
  const pe::DepthImage depth = roomFrame(64, 48, &k);
  pe::writeTumDepthPng(dir.path + "/seed.png", depth);
  pe::writeOrganizedPcd(dir.path + "/seed.pcd", pe::testing::cloudFromDepth(depth, k));
  const std::vector<std::string> intrinsics = {
      "--fx", std::to_string(k.fx), "--fy", std::to_string(k.fy),
      "--cx", std::to_string(k.cx), "--cy", std::to_string(k.cy)};
  auto scanArgs = [&](const std::string& flag, const std::string& input) {
    std::vector<std::string> argv = {PE_SCAN_TO_POLYHEDRON, flag,  input,
                                     "--target-faces",      "200", "--output",
                                     dir.path + "/out.ply"};
    argv.insert(argv.end(), intrinsics.begin(), intrinsics.end());
    return argv;
  };
  const ToolRun baseline = runTool(scanArgs("--depth", dir.path + "/seed.png"), 60.0);
  ASSERT_EQ(baseline.status, 0) << baseline.error;
  std::remove((dir.path + "/out.ply").c_str());
  Mutator mutator(2700);
  const std::pair<std::string, std::string> seeds[] = {{"--depth", "/seed.png"},
                                                       {"--pcd", "/seed.pcd"}};
  int refused = 0;
  for (int i = 0; i < 40; ++i) {
    const auto& seed = seeds[i % 2];
    std::string input = mutator.mutate(fileBytes(dir.path + seed.second), 200);
    if (seed.first == "--depth" && i % 4 == 0) input = withPngCrcsFixed(input);
    const std::string path = dir.path + "/mutated" + seed.second.substr(5);
    writeBytes(path, input);
    const ToolRun run = runTool(scanArgs(seed.first, path), 60.0);
    const bool wrote = fs::exists(dir.path + "/out.ply");
    std::remove((dir.path + "/out.ply").c_str());
    EXPECT_FALSE(run.timed_out) << i;
    ASSERT_TRUE(run.status == 0 || run.status == 1)
        << i << ": status " << run.status << ", " << run.error;
    EXPECT_LT(run.max_rss_kb, 2 * baseline.max_rss_kb + 64 * 1024) << i;
    if (run.status == 1) {
      ++refused;
      EXPECT_EQ(lineCount(run.error), 1) << i << ": " << run.error;
      EXPECT_NE(run.error.find(path), std::string::npos) << i << ": " << run.error;
      EXPECT_FALSE(wrote) << i << ": a failed run left an output";
    } else {
      EXPECT_TRUE(wrote) << i;
    }
  }
  EXPECT_GT(refused, 10);

  // build_map on a folder of three of the shipped frames (linked, not copied), mutated.
  const std::string folder = dir.path + "/tum";
  fs::create_directories(folder + "/depth");
  const pe::TumSequence shipped = pe::readTumSequence(PE_TUM_DIR);
  std::ostringstream depth_list, truth;
  for (int f = 0; f < 3; ++f) {
    const pe::TumFrame& frame = shipped.frames[40 * f];
    const std::string name = fs::path(frame.depth_path).filename().string();
    fs::create_symlink(fs::absolute(frame.depth_path), folder + "/depth/" + name);
    const Eigen::Quaterniond q(frame.T_world_camera.linear());
    const Eigen::Vector3d t = frame.T_world_camera.translation();
    depth_list << std::fixed << std::setprecision(6) << frame.stamp << " depth/" << name << "\n";
    truth << std::fixed << std::setprecision(6) << frame.stamp << " " << t.x() << " " << t.y()
          << " " << t.z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << "\n";
  }
  const std::string seeds_text[2] = {depth_list.str(), truth.str()};
  const char* names[2] = {"/depth.txt", "/groundtruth.txt"};
  int built = 0;
  for (int i = 0; i < 12; ++i) {
    const int which = i % 2;
    writeBytes(folder + names[which],
               i < 2 ? seeds_text[which] : mutator.mutate(seeds_text[which]));
    writeBytes(folder + names[1 - which], seeds_text[1 - which]);
    const std::string map = dir.path + "/map.ply", stats = dir.path + "/stats.jsonl";
    const ToolRun run = runTool({PE_BUILD_MAP, folder, "--output", map, "--stats", stats}, 120.0);
    EXPECT_FALSE(run.timed_out) << i;
    ASSERT_TRUE(run.status == 0 || run.status == 1) << i << ": " << run.error;
    EXPECT_EQ(fs::exists(map), run.status == 0) << i << ": " << run.error;
    EXPECT_EQ(fs::exists(stats), run.status == 0) << i << ": " << run.error;
    if (run.status == 1) {  // one line says why (beside it: the progress bar's)
      EXPECT_EQ(linesStartingWith(run.error, "build_map: "), 1) << i << ": " << run.error;
    } else {
      ++built;
    }
    std::remove(map.c_str());
    std::remove(stats.c_str());
  }
  EXPECT_GE(built, 2);  // the unmutated seeds at least
  // A folder in which no frame is usable is an error, not an empty map.
  for (int f = 0; f < 3; ++f) {
    const pe::TumFrame& frame = shipped.frames[40 * f];
    const std::string link = folder + "/depth/" + fs::path(frame.depth_path).filename().string();
    fs::remove(link);
    writeBytes(link, "not a png");
  }
  writeBytes(folder + names[0], seeds_text[0]);
  writeBytes(folder + names[1], seeds_text[1]);
  const ToolRun nothing = runTool({PE_BUILD_MAP, folder, "--output", dir.path + "/map.ply"}, 60.0);
  EXPECT_EQ(nothing.status, 1) << nothing.error;
  EXPECT_NE(nothing.error.find("could be used"), std::string::npos) << nothing.error;
  EXPECT_FALSE(fs::exists(dir.path + "/map.ply"));
}
