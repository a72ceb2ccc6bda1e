// Hole re-triangulation (thesis 3.6): valid, non-overlapping, exact in pixel space.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "polyhedral_exploration/core/hole_triangulation.h"

namespace pe = polyhedral_exploration;

namespace {

int64_t twiceArea(const std::vector<pe::PixelPoint>& polygon) {
  int64_t area = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    area += static_cast<int64_t>(a.x) * b.y - static_cast<int64_t>(b.x) * a.y;
  }
  return area;
}

// A random polygon star-shaped around (0, 0) with integer vertices, counter-clockwise in the
// mesh's sense (orient2d > 0), like the hole a removed grid vertex leaves.
std::vector<pe::PixelPoint> randomStarPolygon(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> radius(1.0, 12.0), jitter(0.0, 1.0);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(2 * M_PI * (i + 0.8 * jitter(rng)) / n);
  std::vector<pe::PixelPoint> polygon;
  for (double angle : angles) {
    const double r = radius(rng);
    pe::PixelPoint p{static_cast<int32_t>(std::lround(r * std::cos(angle))),
                     static_cast<int32_t>(std::lround(r * std::sin(angle)))};
    if (!polygon.empty() && p.x == polygon.back().x && p.y == polygon.back().y) continue;
    polygon.push_back(p);
  }
  return polygon;
}

// Checks a triangulation of `polygon`: n - 2 triangles, all strictly counter-clockwise, and
// together exactly the polygon's area, which for positive triangles inside means no overlap.
void expectValidTriangulation(const std::vector<pe::PixelPoint>& polygon,
                              const std::vector<std::array<int, 3>>& triangles) {
  ASSERT_EQ(triangles.size(), polygon.size() - 2);
  int64_t area = 0;
  for (const auto& t : triangles) {
    const int64_t o = pe::orient2d(polygon[t[0]], polygon[t[1]], polygon[t[2]]);
    ASSERT_GT(o, 0) << "flipped or degenerate triangle";
    area += o;
  }
  EXPECT_EQ(area, twiceArea(polygon));
}

// Star polygon is simple: every vertex sits at a distinct, increasing angle around the origin.
bool isSimpleStar(const std::vector<pe::PixelPoint>& polygon) {
  if (polygon.size() < 3) return false;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    if (pe::orient2d(pe::PixelPoint{0, 0}, a, b) <= 0) return false;
  }
  return true;
}

}  // namespace

TEST(EarClipper, TriangulatesRandomStarPolygonsWithoutFlips) {
  pe::EarClipper clipper;
  int tested = 0;
  for (unsigned seed = 1; seed <= 300; ++seed) {
    std::mt19937 rng(seed);
    const auto polygon = randomStarPolygon(rng, 3 + seed % 14);
    if (!isSimpleStar(polygon)) continue;
    std::vector<Eigen::Vector3f> points;
    for (const auto& p : polygon)
      points.emplace_back(p.x * 0.01f, p.y * 0.01f, 1.0f + 0.001f * (p.x % 3));
    std::vector<std::array<int, 3>> triangles;
    ASSERT_TRUE(clipper.triangulate(polygon.data(), points.data(), static_cast<int>(polygon.size()),
                                    &triangles))
        << "seed " << seed;
    expectValidTriangulation(polygon, triangles);
    ++tested;
  }
  EXPECT_GT(tested, 200);
}

TEST(EarClipper, HandlesCollinearVerticesOfABorderHole) {
  // A removed border vertex leaves a polygon with a straight chord along the border.
  const std::vector<pe::PixelPoint> polygon = {{2, 0}, {1, 1}, {0, 1}, {-1, 1}, {-2, 0}};
  std::vector<Eigen::Vector3f> points(polygon.size(), Eigen::Vector3f(0, 0, 1));
  std::vector<std::array<int, 3>> triangles;
  pe::EarClipper clipper;
  ASSERT_TRUE(clipper.triangulate(polygon.data(), points.data(), 5, &triangles));
  expectValidTriangulation(polygon, triangles);
}

TEST(EarClipper, RefusesAClockwisePolygon) {
  const std::vector<pe::PixelPoint> polygon = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  std::vector<Eigen::Vector3f> points(4, Eigen::Vector3f(0, 0, 1));
  std::vector<std::array<int, 3>> triangles;
  pe::EarClipper clipper;
  EXPECT_FALSE(clipper.triangulate(polygon.data(), points.data(), 4, &triangles));
}

TEST(FanTriangulate, AcceptsOnlyApexesThatSeeTheWholePolygon) {
  // An arrow-head: vertex 2 is reflex; the fan from 0 is valid, the fan from 1 is not.
  const std::vector<pe::PixelPoint> polygon = {{0, 0}, {4, -2}, {2, 0}, {4, 2}};
  std::vector<std::array<int, 3>> triangles;
  EXPECT_FALSE(pe::fanTriangulate(polygon.data(), 4, 1, &triangles));
  EXPECT_TRUE(triangles.empty());
  ASSERT_TRUE(pe::fanTriangulate(polygon.data(), 4, 2, &triangles));
  expectValidTriangulation(polygon, triangles);
}

TEST(FanTriangulate, ValidFansTileRandomStars) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    const auto polygon = randomStarPolygon(rng, 4 + seed % 10);
    if (!isSimpleStar(polygon)) continue;
    for (int apex = 0; apex < static_cast<int>(polygon.size()); ++apex) {
      std::vector<std::array<int, 3>> triangles;
      if (pe::fanTriangulate(polygon.data(), static_cast<int>(polygon.size()), apex, &triangles)) {
        expectValidTriangulation(polygon, triangles);
      }
    }
  }
}

TEST(IsPolygonDiagonal, SeparatesInsideFromOutside) {
  // A square with a notch: 0(0,0) 1(4,0) 2(4,4) 3(2,1) 4(0,4).
  const std::vector<pe::PixelPoint> polygon = {{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}};
  EXPECT_TRUE(pe::isPolygonDiagonal(polygon.data(), 5, 0, 3));
  EXPECT_TRUE(pe::isPolygonDiagonal(polygon.data(), 5, 1, 3));
  EXPECT_FALSE(pe::isPolygonDiagonal(polygon.data(), 5, 2, 4));  // crosses the notch, outside
  EXPECT_FALSE(pe::isPolygonDiagonal(polygon.data(), 5, 0, 1));  // an edge, not a diagonal
}
