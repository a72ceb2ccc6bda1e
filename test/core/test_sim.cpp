// The simulator's parts against exact answers: ray casting and rendered depth of boxes and planes
// at known poses, the Kinect noise's statistics, the robot's motion and its refusal of collisions,
// and the scene readers (PLY, OBJ, STL) on the same box and on bad files.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "../common/box_scene.h"
#include "polyhedral_exploration/core/sim/depth_camera.h"
#include "polyhedral_exploration/core/sim/holonomic_robot.h"
#include "polyhedral_exploration/core/sim/observability.h"
#include "polyhedral_exploration/core/sim/ray_caster.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace pe = polyhedral_exploration;
namespace fs = std::filesystem;

namespace {

// An axis-aligned box [lo, hi] as 12 triangles (either side may be seen).
pe::SceneMesh boxScene(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  pe::SceneMesh scene;
  pe::testing::appendBox(&scene, lo, hi);
  return scene;
}

// The optical frame at `position` looking along world +x (z forward, x right = -y, y down = -z).
Eigen::Isometry3d lookingAlongX(const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = position;
  return T;
}

struct TempDir {
  TempDir() {
    char pattern[] = "/tmp/pe_sim_XXXXXX";
    path = ::mkdtemp(pattern);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string path;
};

}  // namespace

TEST(RayCaster, AxisRaysFromInsideAClosedBoxHitItsWallsExactly) {
  const pe::RayCaster caster(boxScene({-1, -2, -3}, {4, 5, 6}));
  const Eigen::Vector3f origin(0.5f, 0.25f, 1.0f);
  const std::pair<Eigen::Vector3f, float> rays[] = {
      {Eigen::Vector3f::UnitX(), 3.5f},  {-Eigen::Vector3f::UnitX(), 1.5f},
      {Eigen::Vector3f::UnitY(), 4.75f}, {-Eigen::Vector3f::UnitY(), 2.25f},
      {Eigen::Vector3f::UnitZ(), 5.0f},  {-Eigen::Vector3f::UnitZ(), 4.0f}};
  for (const auto& ray : rays) {
    const pe::RayHit hit = caster.cast(origin, ray.first, 0.0f, 100.0f);
    ASSERT_TRUE(hit.hit) << ray.first.transpose();
    EXPECT_NEAR(hit.distance_m, ray.second, 1e-5f) << ray.first.transpose();
    EXPECT_NEAR(std::abs(hit.normal.dot(ray.first)), 1.0f, 1e-6f);
    EXPECT_TRUE(caster.occluded(origin, ray.first, 0.0f, ray.second + 0.01f));
    EXPECT_FALSE(caster.occluded(origin, ray.first, 0.0f, ray.second - 0.01f));
  }
  EXPECT_FALSE(caster.cast(origin, Eigen::Vector3f::UnitX(), 0.0f, 3.0f).hit);  // short ray
}

TEST(Observability, EachSampleIsFirstSeenFromTheEarliestPoseThatSeesIt) {
  const pe::SceneMesh scene = boxScene({-3, -3, 0}, {3, 3, 3});
  const pe::RayCaster caster(scene);
  const pe::SurfaceSamples samples = pe::sampleSurface(
      scene, Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, -1), Eigen::Vector3d(4, 4, 4)), 400, 1);
  // Pose 0 sees the wall at x = 3 from 4 m, pose 1 from 2 m (the nearer view is tried first,
  // the earlier one counts); pose 2 looks the other way, at the wall at x = -3.
  Eigen::Isometry3d back = lookingAlongX({0, 0, 1.5});
  back.linear() =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix() * back.linear();
  const std::vector<Eigen::Isometry3d> poses = {lookingAlongX({-1, 0, 1.5}),
                                                lookingAlongX({1, 0, 1.5}), back};
  const std::vector<uint32_t> seen_by =
      pe::firstSeeingPoses(caster, samples, poses, pe::PinholeIntrinsics(), 640, 480, {});
  ASSERT_EQ(seen_by.size(), samples.points.size());
  int front = 0, behind = 0, aside = 0;
  for (size_t i = 0; i < samples.points.size(); ++i) {
    const Eigen::Vector3f& p = samples.points[i];
    const bool central = std::abs(p.y()) < 1.0f && std::abs(p.z() - 1.5f) < 0.8f;
    if (central && p.x() > 2.99f) {
      EXPECT_EQ(seen_by[i], 0u) << p.transpose();
      ++front;
    } else if (central && p.x() < -2.99f) {
      EXPECT_EQ(seen_by[i], 2u) << p.transpose();
      ++behind;
    } else if (std::abs(p.y()) > 2.99f) {  // the side walls: outside every view
      EXPECT_EQ(seen_by[i], pe::kNotSeen) << p.transpose();
      ++aside;
    }
    EXPECT_NE(seen_by[i], 1u) << "pose 1 sees nothing pose 0 has not seen: " << p.transpose();
  }
  EXPECT_GT(front, 100);
  EXPECT_GT(behind, 100);
  EXPECT_GT(aside, 1000);
}

TEST(DepthCamera, ExactDepthOfAWallAFloorAndACeilingAtKnownPoses) {
  // A room 13 m long: the camera 1.5 m above the floor, 2.5 m below the ceiling, 6 m from the far
  // wall.
  const pe::RayCaster caster(boxScene({-7, -5, 0}, {6, 5, 4}));
  pe::DepthCameraConfig config;
  config.noise = false;
  config.max_range = 8.0;
  pe::DepthCamera camera(config);
  const pe::DepthImage depth = camera.render(caster, lookingAlongX({0.0, 0.0, 1.5}));
  const pe::PinholeIntrinsics& k = config.intrinsics;
  int wall = 0, floor = 0, ceiling = 0;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      ASSERT_FALSE(std::isnan(z)) << u << ", " << v;
      // The ray through (u, v) goes (1, -(u - cx) / fx, -(v - cy) / fy) per metre of depth.
      const double floor_depth = v > k.cy ? 1.5 * k.fy / (v - k.cy) : INFINITY;
      const double ceiling_depth = v < k.cy ? 2.5 * k.fy / (k.cy - v) : INFINITY;
      const double side_depth = 5.0 * k.fx / std::abs(u - k.cx);
      const double expected = std::min({6.0, floor_depth, ceiling_depth, side_depth});
      EXPECT_NEAR(z, expected, 2e-5 * expected) << u << ", " << v;
      wall += expected == 6.0;
      floor += expected == floor_depth;
      ceiling += expected == ceiling_depth;
    }
  }
  EXPECT_GT(wall, 150000);
  EXPECT_GT(floor, 60000);
  EXPECT_GT(ceiling, 10000);
}

TEST(DepthCamera, RangeAndGrazingAnglesGiveMissingData) {
  // Straight down at the floor from 1.5 m: every depth is 1.5 m; the ray through a pixel r pixels
  // from the principal point meets the floor atan(r / f) from its normal.
  const pe::RayCaster caster(boxScene({-20, -20, 0}, {20, 20, 4}));
  Eigen::Isometry3d down = Eigen::Isometry3d::Identity();
  down.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  down.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
  pe::DepthCameraConfig config;
  config.noise = false;
  config.max_incidence_angle = 30.0;
  pe::DepthCamera camera(config);
  const pe::DepthImage depth = camera.render(caster, down);
  const pe::PinholeIntrinsics& k = config.intrinsics;
  const double radius_px = k.fx * std::tan(30.0 * M_PI / 180.0);
  int missing = 0;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const double r = std::hypot(u - k.cx, v - k.cy);
      if (std::abs(r - radius_px) < 2.0) continue;  // on the edge: either way
      const float z = depth.at(u, v);
      EXPECT_EQ(std::isnan(z), r > radius_px) << u << ", " << v;
      if (!std::isnan(z)) {
        EXPECT_NEAR(z, 1.5f, 1e-5f);
      }
      missing += std::isnan(z);
    }
  }
  EXPECT_GT(missing, 20000);
  // Beyond max_range: missing; nearer than min_range: missing.
  config.max_incidence_angle = 80.0;
  config.max_range = 1.4;
  const pe::DepthImage far = pe::DepthCamera(config).render(caster, down);
  EXPECT_EQ(
      std::count_if(far.depth_m.begin(), far.depth_m.end(), [](float z) { return !std::isnan(z); }),
      0);
  config.max_range = 4.5;
  config.min_range = 1.6;
  const pe::DepthImage near = pe::DepthCamera(config).render(caster, down);
  EXPECT_EQ(std::count_if(near.depth_m.begin(), near.depth_m.end(),
                          [](float z) { return !std::isnan(z); }),
            0);
}

TEST(DepthCamera, KinectNoiseHasTheAxialSpreadAndDisparitySteps) {
  const pe::RayCaster caster(boxScene({-7, -50, -50}, {2, 50, 50}));  // a wall 2 m ahead
  pe::DepthCameraConfig config;
  config.max_range = 8.0;
  pe::DepthCamera camera(config);
  const pe::DepthImage depth = camera.render(caster, lookingAlongX({0.0, 0.0, 0.0}));
  std::vector<double> values;
  for (int v = 200; v < 280; ++v) {
    for (int u = 280; u < 360; ++u) values.push_back(depth.at(u, v));  // near the axis: ~2 m
  }
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double variance = 0.0;
  for (double z : values) variance += (z - mean) * (z - mean);
  const double sigma = std::sqrt(variance / values.size());
  // Axial noise at 2 m and the disparity lattice's step there (its rounding adds step / sqrt(12)).
  const double step = 2.0 * 2.0 * config.disparity_step / (config.intrinsics.fx * config.baseline);
  const double expected =
      std::sqrt(std::pow(pe::DepthCamera::axialSigma(2.0), 2) + step * step / 12.0);
  EXPECT_NEAR(mean, 2.0, 0.003);
  EXPECT_NEAR(sigma, expected, 0.2 * expected) << "step " << step;
  // Every depth lies on the disparity lattice.
  for (double z : values) {
    const double steps = config.intrinsics.fx * config.baseline / z / config.disparity_step;
    EXPECT_NEAR(steps, std::round(steps), 1e-3) << z;
  }
  // The same seed gives the same frame, another seed another.
  pe::DepthCamera again(config);
  EXPECT_EQ(again.render(caster, lookingAlongX({0.0, 0.0, 0.0})).depth_m, depth.depth_m);
  config.seed = 2;
  pe::DepthCamera other(config);
  EXPECT_NE(other.render(caster, lookingAlongX({0.0, 0.0, 0.0})).depth_m, depth.depth_m);
}

TEST(HolonomicRobot, FollowsAPathAtItsSpeedAndRefusesStepsIntoTheScene) {
  const pe::SceneMesh scene = boxScene({-5, -5, 0}, {5, 5, 3});  // the robot inside the room
  const pe::SceneClearance clearance(scene);
  pe::RobotConfig config;
  pe::RobotPose start;
  start.position = {0.0, 0.0, 1.0};
  pe::HolonomicRobot robot(config, start, clearance);
  pe::Waypoint a, b;
  a.position = {1.0, 0.0, 1.0};
  b.position = {1.0, 1.0, 1.0};
  b.has_yaw = true;
  b.yaw = M_PI / 2;
  robot.follow({a, b});
  robot.step(1.0);  // 0.5 m at 0.5 m/s
  EXPECT_NEAR(robot.pose().position.x(), 0.5, 1e-9);
  for (int i = 0; i < 5; ++i) robot.step(0.2);  // to a, then 2 s to b (1 m, and 90 deg in 1 s)
  EXPECT_NEAR(robot.pose().position.x(), 1.0, 1e-9);
  EXPECT_NEAR(robot.pose().position.y(), 0.0, 1e-9);
  robot.step(1.0);
  EXPECT_NEAR(robot.pose().position.y(), 0.5, 1e-9);
  EXPECT_NEAR(robot.pose().yaw, M_PI / 4, 1e-9);  // the turn spread over the segment
  robot.step(1.0);
  EXPECT_NEAR(robot.pose().position.x(), 1.0, 1e-9);
  EXPECT_NEAR(robot.pose().position.y(), 1.0, 1e-9);
  EXPECT_NEAR(robot.pose().yaw, M_PI / 2, 1e-9);
  EXPECT_TRUE(robot.idle());
  EXPECT_EQ(robot.collisions(), 0);
  EXPECT_NEAR(robot.pathLength(), 2.0, 1e-9);
  // Into the wall at x = 5: refused 0.2 m short of it, counted, the path dropped.
  pe::Waypoint wall;
  wall.position = {6.0, 1.0, 1.0};
  robot.follow({wall});
  bool collided = false;
  for (int i = 0; i < 100 && !collided; ++i) collided = robot.step(0.2).collided;
  EXPECT_TRUE(collided);
  EXPECT_EQ(robot.collisions(), 1);
  EXPECT_TRUE(robot.idle());
  EXPECT_GE(clearance.distance(robot.pose().position), config.robot_radius);
  EXPECT_GT(robot.pose().position.x(), 4.7);
  // A start nearer the scene than the radius is refused with one line.
  start.position = {4.9, 0.0, 1.0};
  try {
    pe::HolonomicRobot inside(config, start, clearance);
    ADD_FAILURE() << "a start 0.1 m from a wall was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("robot_radius"), std::string::npos) << error.what();
  }
}

TEST(SceneMesh, PlyObjAndStlOfOneBoxReadAlikeAndBadFilesAreRefused) {
  const TempDir dir;
  const pe::SceneMesh box = boxScene({0, 0, 0}, {1, 2, 3});
  {
    std::ofstream obj(dir.path + "/box.obj");
    obj << "# a box\no box\n";
    for (const auto& v : box.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    obj << "vn 0 0 1\n";
    for (int q = 0; q < 6; ++q) {  // quads, fanned by the reader
      const auto& t0 = box.triangles[2 * q];
      const auto& t1 = box.triangles[2 * q + 1];
      obj << "f " << t0[0] + 1 << "//1 " << t0[1] + 1 << " " << t0[2] + 1 << " " << t1[2] + 1
          << "\n";
    }
    std::ofstream stl(dir.path + "/box.stl");
    stl << "solid box\n";
    for (const auto& t : box.triangles) {
      stl << " facet normal 0 0 0\n  outer loop\n";
      for (uint32_t v : t) {
        stl << "   vertex " << box.vertices[v].x() << " " << box.vertices[v].y() << " "
            << box.vertices[v].z() << "\n";
      }
      stl << "  endloop\n endfacet\n";
    }
    stl << "endsolid box\n";
    std::ofstream binary(dir.path + "/binary.stl", std::ios::binary);
    char header[80] = "binary box";
    binary.write(header, 80);
    const uint32_t count = static_cast<uint32_t>(box.triangles.size());
    binary.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : box.triangles) {
      const float normal[3] = {0, 0, 0};
      binary.write(reinterpret_cast<const char*>(normal), 12);
      for (uint32_t v : t) binary.write(reinterpret_cast<const char*>(box.vertices[v].data()), 12);
      const uint16_t attribute = 0;
      binary.write(reinterpret_cast<const char*>(&attribute), 2);
    }
    std::ofstream ply(dir.path + "/box.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
           "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : box.vertices) ply << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (int q = 0; q < 6; ++q) {
      const auto& t0 = box.triangles[2 * q];
      ply << "4 " << t0[0] << " " << t0[1] << " " << t0[2] << " " << box.triangles[2 * q + 1][2]
          << "\n";
    }
  }
  for (const char* name : {"/box.obj", "/box.stl", "/binary.stl", "/box.ply"}) {
    const pe::SceneMesh read = pe::readSceneMesh(dir.path + name);
    EXPECT_EQ(read.triangles.size(), 12u) << name;
    EXPECT_NEAR(read.area(), box.area(), 1e-5) << name;
    EXPECT_TRUE(read.bounds().isApprox(box.bounds())) << name;
  }
  const std::pair<std::string, std::string> bad[] = {
      {"/none.ply", ""},
      {"/box.dae", "<COLLADA/>"},
      {"/nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"},
      {"/far.obj", "v 0 0 0\nv 1e9 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"/index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"},
      {"/flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"},
      {"/empty.stl", "solid nothing\nendsolid\n"},
      {"/cut.stl", std::string(84, '\x7f')},
  };
  for (const auto& entry : bad) {
    if (!entry.second.empty()) std::ofstream(dir.path + entry.first) << entry.second;
    try {
      pe::readSceneMesh(dir.path + entry.first);
      ADD_FAILURE() << entry.first << " was read";
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(dir.path + entry.first, 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(SceneMesh, TheBuildingMeshesReadWithAGroundPlane) {
  for (const char* name : {"cafe.ply", "osrf_first_office.ply"}) {
    pe::SceneMesh scene = pe::readSceneMesh(std::string(PE_SCENES_DIR) + "/" + name);
    const size_t triangles = scene.triangles.size();
    EXPECT_GT(triangles, 2000u) << name;
    pe::addGroundPlane(&scene);
    EXPECT_EQ(scene.triangles.size(), triangles + 2);
    const pe::RayCaster caster(scene);
    // Straight down from 1 m above the middle of the scene: the ground plane (or a floor).
    const Eigen::Vector3d middle = scene.bounds().center();
    const pe::RayHit hit = caster.cast(Eigen::Vector3f(middle.x(), middle.y(), 1.0f),
                                       -Eigen::Vector3f::UnitZ(), 0.0f, 10.0f);
    ASSERT_TRUE(hit.hit) << name;
    EXPECT_LE(hit.distance_m, 1.0f + 1e-5f) << name;
  }
}
