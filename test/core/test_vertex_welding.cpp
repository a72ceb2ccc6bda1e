// Welding of vertex clusters: clusters found along short edges only, the kept vertex on all the
// cluster's wall planes, faces inside a cluster dropped, the welded solid the one before the split.
#include <gtest/gtest.h>

#include <array>

#include "../common/box_polyhedron.h"
#include "polyhedral_exploration/core/mesh_validation.h"
#include "polyhedral_exploration/core/vertex_welding.h"

namespace polyhedral_exploration {
namespace {

const std::array<FaceType, 6> kObstacleBox = {FaceType::kObstacle, FaceType::kObstacle,
                                              FaceType::kObstacle, FaceType::kObstacle,
                                              FaceType::kObstacle, FaceType::kObstacle};

Polyhedron unitCube() {
  return testing::boxPolyhedron(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), kObstacleBox);
}

const Eigen::AlignedBox3d kFarWalls(Eigen::Vector3d::Constant(-10.0),
                                    Eigen::Vector3d::Constant(10.0));

void expectUnitCube(const Polyhedron& mesh) {
  EXPECT_EQ(mesh.vertexCount(), 8);
  EXPECT_EQ(mesh.faceCount(), 12);
  const MeshValidity validity = validateMesh(mesh);
  EXPECT_TRUE(validity.isValidSolid()) << validity.describe();
  EXPECT_NEAR(validity.volume_m3, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(shortestEdge(mesh), 1.0);
}

TEST(VertexWelding, NothingToWeldOnACube) {
  const Polyhedron cube = unitCube();
  EXPECT_DOUBLE_EQ(shortestEdge(cube), 1.0);
  int unweldable = -1;
  EXPECT_TRUE(findWeldClusters(kFarWalls, kWeldEdgeM, cube, &unweldable).empty());
  EXPECT_EQ(unweldable, 0);
}

TEST(VertexWelding, AVertexAnUlpFromAnotherIsWeldedBack) {
  Polyhedron mesh = unitCube();
  const int inserted = testing::insertVertexOnEdge(0, 4, 1e-15, &mesh);
  ASSERT_EQ(mesh.faceCount(), 14);
  ASSERT_LT(shortestEdge(mesh), kWeldEdgeM);
  const std::vector<WeldCluster> clusters = findWeldClusters(kFarWalls, kWeldEdgeM, mesh);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].keep, 0);  // no wall plane: the first vertex
  EXPECT_EQ(clusters[0].merged, std::vector<int>{inserted});
  EXPECT_EQ(weldClusters(clusters, &mesh), 2);  // the two faces on the short edge
  expectUnitCube(mesh);
  EXPECT_TRUE(mesh.vertices[0] == Eigen::Vector3d::Zero());  // vertex 0 kept where it was
}

TEST(VertexWelding, AChainOfShortEdgesIsOneCluster) {
  Polyhedron mesh = unitCube();
  const int first = testing::insertVertexOnEdge(0, 4, 2e-9, &mesh);
  const int second = testing::insertVertexOnEdge(0, first, 1e-9, &mesh);
  const std::vector<WeldCluster> clusters = findWeldClusters(kFarWalls, kWeldEdgeM, mesh);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].keep, 0);
  EXPECT_EQ(clusters[0].merged, (std::vector<int>{first, second}));
  EXPECT_EQ(weldClusters(clusters, &mesh), 4);
  expectUnitCube(mesh);
}

TEST(VertexWelding, EdgesAtTheWeldLengthAreNoCluster) {
  Polyhedron mesh = unitCube();
  testing::insertVertexOnEdge(0, 4, 2.0 * kWeldEdgeM, &mesh);
  EXPECT_TRUE(findWeldClusters(kFarWalls, kWeldEdgeM, mesh).empty());
}

// Walls: the unit box's planes. The kept vertex must lie on every plane a vertex of the cluster
// lies on, whatever the order of the vertices; a cluster with no such vertex is not welded.
TEST(VertexWelding, TheKeptVertexLiesOnAllTheClustersWallPlanes) {
  const Eigen::AlignedBox3d walls(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  Polyhedron mesh;
  mesh.vertices = {Eigen::Vector3d(0.0, 0.5, 1.0 - 1e-9),  // on x = 0
                   Eigen::Vector3d(0.0, 0.5, 1.0),         // on x = 0 and z = 1
                   Eigen::Vector3d(0.5, 0.5, 0.5)};
  mesh.faces = {{0, 1, 2}};
  mesh.face_types = {FaceType::kBlockBoundary};
  const std::vector<WeldCluster> clusters = findWeldClusters(walls, kWeldEdgeM, mesh);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].keep, 1);
  EXPECT_EQ(clusters[0].merged, std::vector<int>{0});

  mesh.vertices = {Eigen::Vector3d(0.0, 1e-9, 0.5),  // on x = 0 only
                   Eigen::Vector3d(1e-9, 0.0, 0.5),  // on y = 0 only
                   Eigen::Vector3d(0.5, 0.5, 0.5)};
  int unweldable = 0;
  EXPECT_TRUE(findWeldClusters(walls, kWeldEdgeM, mesh, &unweldable).empty());
  EXPECT_EQ(unweldable, 1);
}

}  // namespace
}  // namespace polyhedral_exploration
