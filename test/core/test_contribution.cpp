// Contribution values (thesis 3.5, 3.7) against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "polyhedral_exploration/core/contribution.h"

namespace pe = polyhedral_exploration;

namespace {

// Eq. 3.3-3.6 literally: the normal equations in camera coordinates, not centred.
double lsqByTheBook(const Eigen::Vector3f& p, const std::vector<Eigen::Vector3f>& n) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& q : n) {
    const double x = q.x(), y = q.y(), z = q.z();
    a(0, 0) += x * x;
    a(0, 1) += x * y;
    a(0, 2) += x;
    a(1, 1) += y * y;
    a(1, 2) += y;
    b(0) += x * z;
    b(1) += y * z;
    b(2) += z;
  }
  a(1, 0) = a(0, 1);
  a(2, 0) = a(0, 2);
  a(2, 1) = a(1, 2);
  a(2, 2) = static_cast<double>(n.size());
  const Eigen::Vector3d abd = a.fullPivLu().solve(b);
  return std::abs(p.z() - (abd(0) * p.x() + abd(1) * p.y() + abd(2)));
}

std::vector<Eigen::Vector3f> hexagon(double radius, double z, double tilt_x) {
  std::vector<Eigen::Vector3f> ring;
  for (int i = 0; i < 6; ++i) {
    const double angle = i * M_PI / 3;
    const double x = radius * std::cos(angle), y = radius * std::sin(angle);
    ring.emplace_back(x, y, z + tilt_x * x);
  }
  return ring;
}

}  // namespace

TEST(LsqContribution, ZeroOnAPlane) {
  const auto ring = hexagon(0.01, 1.0, 0.3);
  EXPECT_NEAR(pe::lsqContribution(Eigen::Vector3f(0, 0, 1.0), ring.data(), 6), 0.0, 1e-7);
}

TEST(LsqContribution, EqualsTheHeightAboveTheFittedPlane) {
  // Neighbours on z = 1 + 0.3 x; P lifted by 5 mm: |z_P - z| = 5 mm exactly.
  const auto ring = hexagon(0.01, 1.0, 0.3);
  EXPECT_NEAR(pe::lsqContribution(Eigen::Vector3f(0, 0, 1.005f), ring.data(), 6), 0.005, 1e-6);
}

TEST(LsqContribution, MatchesTheNormalEquationsOfEq33) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3f> ring;
    const double cx = 0.3 * jitter(rng) * 100, cy = 0.2 * jitter(rng) * 100;
    for (int i = 0; i < 6 + trial % 4; ++i) {
      const double angle = i * 2 * M_PI / (6 + trial % 4);
      ring.emplace_back(cx + 0.01 * std::cos(angle), cy + 0.01 * std::sin(angle),
                        1.5 + jitter(rng));
    }
    const Eigen::Vector3f p(cx, cy, 1.5 + 3 * jitter(rng));
    EXPECT_NEAR(pe::lsqContribution(p, ring.data(), static_cast<int>(ring.size())),
                lsqByTheBook(p, ring), 2e-6)
        << "trial " << trial;
  }
}

TEST(LsqContribution, FallsBackToThePlaneDistanceWhenZIsNotAFunctionOfXY) {
  // Neighbours on the plane y = 0.5 (a floor seen edge-on from the optical axis): z = ax + by + d
  // has no fit; the perpendicular distance (0.01) is used.
  std::vector<Eigen::Vector3f> ring = {
      {-0.01f, 0.5f, 1.0f}, {0.01f, 0.5f, 1.0f}, {0.01f, 0.5f, 1.02f}, {-0.01f, 0.5f, 1.02f}};
  EXPECT_NEAR(pe::lsqContribution(Eigen::Vector3f(0, 0.51f, 1.01f), ring.data(), 4), 0.01, 1e-6);
}

TEST(CentroidContribution, IsTheDistanceToTheMeanOfTheNeighbours) {
  std::vector<Eigen::Vector3f> ring = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  // Centroid (0.5, 0.5, 1); P = (0.5, 0.5, 1.25): 0.25 (Eq. 3.1-3.2).
  EXPECT_NEAR(pe::centroidContribution(Eigen::Vector3f(0.5f, 0.5f, 1.25f), ring.data(), 4), 0.25,
              1e-7);
  EXPECT_NEAR(pe::centroidContribution(Eigen::Vector3f(0.5f, 0.5f, 1.0f), ring.data(), 4), 0.0,
              1e-7);
}

TEST(PlaneContribution, IsThePerpendicularDistance) {
  // Plane z = x (45 degrees); P = (0, 0, 0.1) is 0.1 / sqrt(2) from it.
  std::vector<Eigen::Vector3f> ring = {{-1, -1, -1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, -1}};
  EXPECT_NEAR(pe::planeContribution(Eigen::Vector3f(0, 0, 0.1f), ring.data(), 4),
              0.1 / std::sqrt(2.0), 1e-6);
}

TEST(CurveRelevance, MatchesEq37) {
  // A right-angle turn with segments of 1 m and 3 m: beta = pi/2, K = pi/2 * 3 / 4.
  EXPECT_NEAR(pe::curveRelevance({0, 0, 0}, {1, 0, 0}, {1, 3, 0}), M_PI / 2 * 3.0 / 4.0, 1e-9);
  // Straight: no turn, no relevance.
  EXPECT_NEAR(pe::curveRelevance({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), 0.0, 1e-6);
  // A reversal turns by pi.
  EXPECT_NEAR(pe::curveRelevance({0, 0, 0}, {1, 0, 0}, {0, 0, 0}), M_PI * 0.5, 1e-9);
}

TEST(Contribution, DispatchesOnTheMethod) {
  std::vector<Eigen::Vector3f> ring = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const Eigen::Vector3f p(0.5f, 0.5f, 1.25f);
  EXPECT_DOUBLE_EQ(pe::contribution(pe::ContributionMethod::kCentroid, p, ring.data(), 4),
                   pe::centroidContribution(p, ring.data(), 4));
  EXPECT_DOUBLE_EQ(pe::contribution(pe::ContributionMethod::kLsq, p, ring.data(), 4),
                   pe::lsqContribution(p, ring.data(), 4));
  EXPECT_DOUBLE_EQ(pe::contribution(pe::ContributionMethod::kPlane, p, ring.data(), 4),
                   pe::planeContribution(p, ring.data(), 4));
}
