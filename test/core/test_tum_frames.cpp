// Real Kinect frames (TUM freiburg1_xyz, shipped in ../shared): every polyhedron is a valid solid,
// type regions survive, the reduction error stays bounded. And the CLI's error paths.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/cli_run.h"
#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/mesh_validation.h"
#include "polyhedral_exploration/core/pcd_io.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/surface_distance.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> tumDepthFiles() {
  std::vector<std::string> files;
  std::ifstream list(std::string(PE_TUM_DIR) + "/depth.txt");
  for (std::string line; std::getline(list, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string stamp, name;
    words >> stamp >> name;
    files.push_back(std::string(PE_TUM_DIR) + "/" + name);
  }
  // A test failure with the reason, not a vacuous pass or a crash on a missing frame.
  if (files.empty()) throw std::runtime_error(std::string("no TUM frames listed in ") + PE_TUM_DIR);
  return files;
}

// Frame `index` of the shipped sequence (throws where it is missing).
std::string tumDepthFile(size_t index) {
  const std::vector<std::string> files = tumDepthFiles();
  if (index >= files.size()) {
    throw std::runtime_error("frame " + std::to_string(index) + " missing: " + PE_TUM_DIR +
                             " lists " + std::to_string(files.size()));
  }
  return files[index];
}

struct FrameCheck {
  pe::MeshValidity validity;
  pe::ScanPolyhedronResult result;
  double agreement = 0.0;
  std::string consistency;
  pe::SurfaceDistance error;
};

FrameCheck checkFrame(const std::string& path, const pe::ScanToPolyhedronConfig& config,
                      bool measure_error) {
  FrameCheck check;
  pe::ScanIntermediates intermediates;
  check.result = pe::scanToPolyhedron(pe::readTumDepthPng(path), pe::PinholeIntrinsics(),
                                      Eigen::Isometry3d::Identity(), config, &intermediates);
  check.validity = pe::validateMesh(check.result.polyhedron);
  check.agreement = pe::measureTypeAgreement(intermediates.reduced_mesh);
  check.consistency = intermediates.reduced_mesh.checkConsistency();
  if (measure_error) {
    const pe::Polyhedron surface = pe::buildScanPolyhedron(intermediates.reduced_mesh, false);
    check.error =
        pe::pointToMeshDistance(intermediates.valid_points_camera, surface.vertices, surface.faces);
  }
  return check;
}

// The defaults, stopping at `target` grid faces only.
pe::ScanToPolyhedronConfig faceTargetConfig(int target) {
  pe::ScanToPolyhedronConfig config;
  config.reduction.target_faces = target;
  config.reduction.limit = std::numeric_limits<double>::infinity();
  return config;
}

std::string frameAt(const std::string& path, int target) {
  return fs::path(path).filename().string() + " at " + std::to_string(target);
}

}  // namespace

TEST(TumFrames, AllShippedFramesAreData) { EXPECT_EQ(tumDepthFiles().size(), 200u); }

TEST(TumFrames, EveryShippedFrameBecomesAValidTypedSolid) {
  // The ~1300-face setting of the thesis's map experiment, on all 200 frames.
  pe::ScanToPolyhedronConfig config;
  config.reduction.target_faces = 1294;
  config.reduction.limit = std::numeric_limits<double>::infinity();
  const auto files = tumDepthFiles();
  for (size_t i = 0; i < files.size(); ++i) {
    const FrameCheck check = checkFrame(files[i], config, i % 20 == 0);
    const std::string name = fs::path(files[i]).filename().string();
    ASSERT_TRUE(check.validity.isValidSolid()) << name << ": " << check.validity.describe();
    ASSERT_EQ(check.consistency, "") << name;
    EXPECT_GE(check.agreement, 0.99) << name;
    EXPECT_NEAR(check.agreement, check.result.reduction.type_agreement, 1e-12) << name;
    EXPECT_LT(check.result.polyhedron.faceCount(), 6000) << name;
    if (i % 20 == 0) {
      EXPECT_LT(check.error.rms_m, 0.04) << name;
    }
  }
}

// Budget pacing (ReductionConfig::pace_type_budget) spends the type-change budget on the removals
// that change fewest faces: frames whose budget ran out above the face target come nearer to it,
// none ends above both the face count it had without pacing and the target, and the budget
// still holds.
TEST(TumFrames, PacedTypeBudgetBringsFramesNearerTheFaceTarget) {
  const auto files = tumDepthFiles();
  pe::ScanToPolyhedronConfig paced;
  paced.reduction.target_faces = 1294;
  paced.reduction.limit = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(paced.reduction.pace_type_budget);  // the default
  pe::ScanToPolyhedronConfig unpaced = paced;
  unpaced.reduction.pace_type_budget = false;
  long paced_sum = 0, unpaced_sum = 0;
  int deferred = 0;
  for (size_t i = 0; i < files.size(); i += 20) {
    const std::string name = fs::path(files[i]).filename().string();
    const FrameCheck with = checkFrame(files[i], paced, false);
    const FrameCheck without = checkFrame(files[i], unpaced, false);
    const pe::ReductionReport& r = with.result.reduction;
    EXPECT_LE(r.faces_after, std::max(without.result.reduction.faces_after, 1294)) << name;
    EXPECT_GE(with.agreement, 0.99) << name;
    EXPECT_NEAR(with.agreement, r.type_agreement, 1e-12) << name;
    EXPECT_TRUE(with.validity.isValidSolid()) << name << ": " << with.validity.describe();
    paced_sum += r.faces_after;
    unpaced_sum += without.result.reduction.faces_after;
    deferred += r.type_deferred;
    EXPECT_EQ(without.result.reduction.type_deferred, 0) << name;
  }
  EXPECT_GT(deferred, 0);
  EXPECT_LT(paced_sum, 0.92 * unpaced_sum) << paced_sum << " against " << unpaced_sum;
}

TEST(TumFrames, OtherSettingsStayValid) {
  const auto files = tumDepthFiles();
  struct Setting {
    const char* name;
    pe::ScanToPolyhedronConfig config;
    double max_rms_m;
  };
  std::vector<Setting> settings(6);
  settings[0].name = "default limit";
  settings[0].max_rms_m = 0.006;
  settings[5].name = "LSQ, factor-2 bands";
  settings[5].config.reduction.method = 0;
  settings[5].config.reduction.value_band = 1.0;
  settings[5].max_rms_m = 0.006;
  settings[1].name = "centroid";
  settings[1].config.reduction.method = 1;
  settings[1].max_rms_m = 0.01;
  settings[2].name = "plane";
  settings[2].config.reduction.method = 2;
  settings[2].max_rms_m = 0.006;
  settings[3].name = "exact heap order, crop 40, no flat blocks";
  settings[3].config.reduction.value_band = 0.0;
  settings[3].config.preparation.crop = 40;
  settings[3].config.reduction.flat_block_tolerance = 0.0;  // every vertex one by one
  settings[3].max_rms_m = 0.006;
  settings[4].name = "20518 faces, frontier distance 3 m, type change cost";
  settings[4].config.reduction.target_faces = 20518;
  settings[4].config.reduction.limit = std::numeric_limits<double>::infinity();
  settings[4].config.preparation.frontier_distance = 3.0;
  settings[4].config.reduction.type_change_cost = 0.002;
  settings[4].max_rms_m = 0.006;
  for (const auto& setting : settings) {
    for (size_t i = 5; i < files.size(); i += 50) {
      const FrameCheck check = checkFrame(files[i], setting.config, true);
      const std::string what =
          std::string(setting.name) + " " + fs::path(files[i]).filename().string();
      EXPECT_TRUE(check.validity.isValidSolid()) << what << ": " << check.validity.describe();
      EXPECT_EQ(check.consistency, "") << what;
      EXPECT_GE(check.agreement, 0.99) << what;
      EXPECT_LT(check.error.rms_m, setting.max_rms_m) << what;
    }
  }
}

// The depth refit weights each pixel by its face's incidence cosine, so it fits distances to the
// surface, not along the rays: on real frames at the thesis's 20518 faces the reduced surface is
// nearer the measured points than with plain depth residuals (min_incidence_cos = 1).
TEST(TumFrames, RefitWeightedByIncidenceFitsTheMeasuredPointsCloser) {
  const auto files = tumDepthFiles();
  pe::ScanToPolyhedronConfig weighted;
  weighted.reduction.target_faces = 20518;
  weighted.reduction.limit = std::numeric_limits<double>::infinity();
  pe::ScanToPolyhedronConfig plain = weighted;
  plain.refit.min_incidence_cos = 1.0;
  for (size_t i = 0; i < files.size(); i += 100) {
    const double weighted_rms = checkFrame(files[i], weighted, true).error.rms_m;
    const double plain_rms = checkFrame(files[i], plain, true).error.rms_m;
    EXPECT_LT(weighted_rms, plain_rms) << fs::path(files[i]).filename().string();
  }
}

// Edge flips after the reduction: on real frames at both of the thesis's face counts, the reduced
// surface is nearer the measured points than without them, with the same faces, vertices and type
// agreement, and the polyhedron stays a valid solid.
TEST(TumFrames, EdgeFlipsFitTheMeasuredPointsCloser) {
  const auto files = tumDepthFiles();
  for (int target : {1294, 20518}) {
    const pe::ScanToPolyhedronConfig flipped = faceTargetConfig(target);
    ASSERT_TRUE(flipped.flipping.flip_edges);  // the default
    pe::ScanToPolyhedronConfig unflipped = flipped;
    unflipped.flipping.flip_edges = false;
    for (size_t i = 0; i < files.size(); i += 100) {
      const std::string what = frameAt(files[i], target);
      const FrameCheck with = checkFrame(files[i], flipped, true);
      const FrameCheck without = checkFrame(files[i], unflipped, true);
      EXPECT_GT(with.result.flipping.flips, 0) << what;
      EXPECT_LT(with.result.flipping.misfit_after_m2, with.result.flipping.misfit_before_m2)
          << what;
      EXPECT_LT(with.error.rms_m, without.error.rms_m) << what;
      EXPECT_EQ(with.result.reduction.faces_after, without.result.reduction.faces_after) << what;
      EXPECT_EQ(with.result.polyhedron.vertices.size(), without.result.polyhedron.vertices.size())
          << what;
      EXPECT_DOUBLE_EQ(with.agreement, without.agreement) << what;
      EXPECT_EQ(with.consistency, "") << what;
      EXPECT_TRUE(with.validity.isValidSolid()) << what << ": " << with.validity.describe();
    }
  }
}

// The far frontier weighed less than observed surface (ReductionConfig::far_frontier_weight): on
// real frames at both of the thesis's face counts, the faces it frees go to the observed surface,
// which comes nearer the measured points; the type budget holds and the polyhedron stays valid.
TEST(TumFrames, ALighterFarFrontierFitsTheObservedSurfaceCloser) {
  const auto files = tumDepthFiles();
  for (int target : {1294, 20518}) {
    const pe::ScanToPolyhedronConfig light = faceTargetConfig(target);
    ASSERT_LT(light.reduction.far_frontier_weight, 0.1);  // the default
    pe::ScanToPolyhedronConfig full = light;
    full.reduction.far_frontier_weight = 1.0;
    for (size_t i = 0; i < files.size(); i += 100) {
      const std::string what = frameAt(files[i], target);
      const FrameCheck with = checkFrame(files[i], light, true);
      const FrameCheck without = checkFrame(files[i], full, true);
      EXPECT_LT(with.error.rms_m, without.error.rms_m) << what;
      EXPECT_GE(with.agreement, 0.99) << what;
      EXPECT_TRUE(with.validity.isValidSolid()) << what << ": " << with.validity.describe();
    }
  }
}

TEST(TumFrames, TheCloudPathGivesTheSamePolyhedronAsTheDepthPath) {
  const std::string path = tumDepthFile(17);
  const pe::DepthImage depth = pe::readTumDepthPng(path);
  const pe::PinholeIntrinsics k;
  pe::OrganizedCloud cloud;
  cloud.width = depth.width;
  cloud.height = depth.height;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      cloud.points_camera.push_back(std::isfinite(z) ? k.pointAtDepth(u, v, z)
                                                     : Eigen::Vector3f::Zero());
    }
  }
  const auto a = pe::scanToPolyhedron(depth, k, Eigen::Isometry3d::Identity(), {});
  const auto b =
      pe::scanToPolyhedron(pe::depthImageFromCloud(cloud, k), k, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(a.polyhedron.faces, b.polyhedron.faces);
  EXPECT_EQ(a.polyhedron.face_types, b.polyhedron.face_types);
}

// ------------------------------------------------------------------------------------- CLI ---

namespace {

using pe::testing::CliRun;

CliRun runCli(const std::string& arguments) {
  return pe::testing::runCli(PE_SCAN_TO_POLYHEDRON, arguments);
}

int lines(const std::string& text) { return pe::testing::lineCount(text); }

}  // namespace

TEST(ScanToPolyhedronCli, BadInputExitsNonZeroWithOneLine) {
  char pattern[] = "/tmp/pe_cli_XXXXXX";
  const std::string dir = ::mkdtemp(pattern);
  std::ofstream(dir + "/text.png") << "hello";
  pe::DepthImage zero;
  zero.width = 8;
  zero.height = 8;
  zero.depth_m.assign(64, std::numeric_limits<float>::quiet_NaN());
  pe::writeTumDepthPng(dir + "/empty.png", zero);
  pe::OrganizedCloud flat;
  flat.width = 64;
  flat.height = 1;
  flat.points_camera.assign(64, Eigen::Vector3f(0, 0, 1));
  pe::writeOrganizedPcd(dir + "/flat.pcd", flat);
  fs::copy_file(tumDepthFile(0), dir + "/cut.png");
  fs::resize_file(dir + "/cut.png", 4000);
  const std::string frame = tumDepthFile(0);
  const std::vector<std::pair<std::string, int>> cases = {
      {"--depth " + dir + "/missing.png", 1},
      {"--depth " + dir + "/text.png", 1},
      {"--depth " + dir + "/cut.png", 1},
      {"--depth " + dir + "/empty.png --fx 10 --fy 10 --cx 3.5 --cy 3.5", 1},
      {"--pcd " + dir + "/flat.pcd", 1},
      {"--depth " + frame + " -c 400", 1},
      {"--depth " + frame + " --output /nonexistent/dir/out.ply", 1},
      // Switch values out of their range are usage mistakes.
      {"--depth " + dir + "/empty.png", 2},  // the default intrinsics do not fit 8x8 pixels
      {"--depth " + frame + " --fx -5", 2},
      {"--depth " + frame + " --fx 1e-300", 2},
      {"--depth " + frame + " --cx 1e9", 2},
      {"--depth " + frame + " --pose '1 2 3'", 2},
      {"--depth " + frame + " --pose '1e300 0 0 0 0 0 1'", 2},
      {"--depth " + frame + " -f 1e300", 2},
      {"--depth " + frame + " -m 9", 2},
      {"--depth " + frame + " --depth-scale 0", 2},
      {"--depth " + frame + " --limit abc", 2},
      {"--depth " + frame + " --bogus", 2},
      {"--depth " + frame + " --pace-type-budget 2", 2},
      {"--depth " + frame + " --flip-edges yes", 2},
      {"--depth " + frame + " --far-frontier-weight 2", 2},
      {"", 2},
  };
  for (const auto& c : cases) {
    const CliRun run = runCli(c.first);
    EXPECT_EQ(run.status, c.second) << c.first << ": " << run.output;
    EXPECT_EQ(lines(run.output), 1) << c.first << ": " << run.output;
  }
  fs::remove_all(dir);
}

TEST(ScanToPolyhedronCli, WritesAPlyAndStats) {
  char pattern[] = "/tmp/pe_cli_XXXXXX";
  const std::string dir = ::mkdtemp(pattern);
  const CliRun run =
      runCli("--depth " + tumDepthFile(3) + " --target-faces 1294 -f 6000 -c 4 -m 0 --output " +
             dir + "/p.ply --stats " + dir + "/s.json --pose '1 0 0 0 0 0 1'");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(fs::exists(dir + "/p.ply"));
  std::ifstream stats(dir + "/s.json");
  const std::string json((std::istreambuf_iterator<char>(stats)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"times_ms\"", "\"reduce\"", "\"faces_before\"", "\"faces_after\"", "\"error_mm\"",
        "\"rms\"", "\"max\"", "\"valid_solid\":true", "\"pace_type_budget\":true",
        "\"type_deferred\"", "\"flip_edges\":true", "\"edge_flips\"", "\"flip\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  fs::remove_all(dir);
}
