// MappingPipeline's rules on which frames are unioned: the keyframe rule both mappers share, the
// news test beside a keyframe, and sensor_clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../common/synthetic_depth.h"
#include "../common/world_map_checks.h"
#include "polyhedral_exploration/core/keyframe_rule.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {
namespace {

using testing::RoomScans;

TEST(KeyframeRule, AViewIsNewOnlyAwayFromEveryKeyframeByDistanceOrAngle) {
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turned.translation() = Eigen::Vector3d(5, 0, 0);
  const std::vector<Eigen::Isometry3d> keyframes = {Eigen::Isometry3d::Identity(), turned};
  EXPECT_EQ(keyframeNear({}, turned, 0.3, 20).index, -1);
  Eigen::Isometry3d pose = turned;
  pose.translation().x() += 0.2;  // 0.2 m and 0 deg from the second keyframe
  const KeyframeNear near = keyframeNear(keyframes, pose, 0.3, 20);
  EXPECT_EQ(near.index, 1);
  EXPECT_NEAR(near.distance_m, 0.2, 1e-12);
  EXPECT_NEAR(near.angle_deg, 0.0, 1e-9);
  EXPECT_EQ(keyframeNear(keyframes, pose, 0.15, 20).index, -1);  // far enough
  pose.linear() = Eigen::AngleAxisd(M_PI / 2 + 0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_EQ(keyframeNear(keyframes, pose, 0.3, 20).index, -1);  // turned 28.6 deg
  EXPECT_EQ(keyframeNear(keyframes, pose, 0.3, 30).index, 1);
}

// A view near a keyframe (not at one) whose frame sees past the map is unioned when the news
// rule is on, and is left out without it; a frame at a keyframe's pose, or one seeing nothing the
// map lacks, is left alone.
TEST(MappingPipeline, AViewBesideAKeyframeThatSeesPastTheMapIsUnioned) {
  RoomScans room;
  room.scene.room = {{-3.0, -1.5, -2.0}, {1.5, 1.5, 2.0}};
  room.scene.obstacles.clear();
  testing::BoxScene wall = room.scene, window = room.scene;
  wall.obstacles.push_back({{0.8, -1.5, -2.0}, {0.9, 1.5, 2.0}});
  window.obstacles.push_back({{0.8, -1.5, -2.0}, {0.9, -0.2, 2.0}});
  window.obstacles.push_back({{0.8, 0.2, -2.0}, {0.9, 1.5, 2.0}});
  const Eigen::Isometry3d T = testing::lookAlongX(Eigen::Vector3d::Zero()),
                          T_beside = testing::lookAlongX(Eigen::Vector3d(0.0, 0.03, 0.0)),
                          T_on = testing::lookAlongX(Eigen::Vector3d(0.0, 0.06, 0.0));
  auto frame = [&](const testing::BoxScene& scene, const Eigen::Isometry3d& pose) {
    return testing::renderDepth(scene, pose, room.intrinsics, 160, 120);
  };
  for (const double news_fraction : {0.05, 0.0}) {
    WorldMapConfig config;
    config.keyframe_news_fraction = news_fraction;
    MappingPipeline pipeline(room.config, WorldMap(config));
    const FrameReport first = pipeline.process(frame(wall, T), room.intrinsics, T);
    ASSERT_TRUE(first.ok && first.integration.keyframe) << first.status;
    EXPECT_LT(first.news_fraction, 0.0) << "a new pose needs no news test";
    const double volume = pipeline.map().stats().volume_m3;
    const FrameReport standing = pipeline.process(frame(window, T), room.intrinsics, T);
    EXPECT_TRUE(standing.ok && !standing.scanned) << standing.status;
    EXPECT_LT(standing.news_fraction, 0.0) << "not tested at a keyframe's pose";
    const FrameReport through =
        pipeline.process(frame(window, T_beside), room.intrinsics, T_beside);
    ASSERT_TRUE(through.ok) << through.status;
    if (news_fraction > 0.0) {
      EXPECT_GT(through.news_fraction, 0.25);
      EXPECT_LT(through.news_fraction, 0.45);
      EXPECT_TRUE(through.scanned && through.integration.keyframe) << through.status;
      // The window's cone of free space, 0.4 x 0.6 m behind the wall, and more.
      EXPECT_GT(pipeline.map().stats().volume_m3, volume + 0.2);
    } else {
      EXPECT_FALSE(through.scanned) << through.status;
      EXPECT_EQ(pipeline.map().stats().volume_m3, volume);
    }
    const int faces = pipeline.map().size().faces;
    const FrameReport again = pipeline.process(frame(wall, T_on), room.intrinsics, T_on);
    EXPECT_TRUE(again.ok && !again.scanned) << again.status;
    EXPECT_EQ(again.status.rfind("ok: no new view", 0), 0u) << again.status;
    if (news_fraction > 0.0) {
      EXPECT_LT(again.news_fraction, 0.01);
    }
    EXPECT_EQ(pipeline.map().size().faces, faces);
  }
}

// A frame that sees an observed obstacle nearer than sensor_clearance is not unioned (its missing
// data may hide a surface the sensor is too near to see); from farther, or with the obstacle
// behind the sensor, it is.
TEST(MappingPipeline, AFrameFromBesideAnObstacleIsNotUnioned) {
  RoomScans room;
  room.scene.room = {{-3.0, -1.5, -2.0}, {1.5, 1.5, 2.0}};
  room.scene.obstacles.clear();
  const Eigen::Isometry3d T = testing::lookAlongX(Eigen::Vector3d::Zero()),
                          T_near = testing::lookAlongX(Eigen::Vector3d(1.1, 0.0, 0.0)),
                          T_turned = testing::lookAlongX(Eigen::Vector3d(-1.0, 0.0, 0.0));
  auto frame = [&](const Eigen::Isometry3d& pose) {
    return testing::renderDepth(room.scene, pose, room.intrinsics, 160, 120);
  };
  WorldMapConfig config;
  config.sensor_clearance = 0.5;
  MappingPipeline pipeline(room.config, WorldMap(config));
  ASSERT_TRUE(pipeline.process(frame(T), room.intrinsics, T).integration.keyframe);
  const int faces = pipeline.map().size().faces;
  // 0.4 m from the room's wall at x = 1.5, which the first frame saw.
  ASSERT_LT(pipeline.map().obstacleDistance(T_near.translation(), 1.0), 0.5);
  const FrameReport near = pipeline.process(frame(T_near), room.intrinsics, T_near);
  EXPECT_TRUE(near.ok && !near.scanned) << near.status;
  EXPECT_NE(near.status.find("sensor_clearance"), std::string::npos) << near.status;
  EXPECT_EQ(pipeline.map().size().faces, faces);
  const FrameReport far = pipeline.process(frame(T_turned), room.intrinsics, T_turned);
  EXPECT_TRUE(far.ok && far.scanned) << far.status;
  const Eigen::Isometry3d T_back = testing::lookAlongX(T_near.translation(), M_PI);
  const FrameReport back = pipeline.process(frame(T_back), room.intrinsics, T_back);
  EXPECT_TRUE(back.ok && back.scanned) << "the wall 0.4 m behind the sensor: " << back.status;
}

}  // namespace
}  // namespace polyhedral_exploration
