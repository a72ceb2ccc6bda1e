// Clipping a closed polyhedron to a box: the same solid as CGAL's corefinement intersection with
// the box's mesh (volume, area per face type), closed, manifold, free of self-intersections, caps
// facing out, nested cut curves capped as rings, and the cases it leaves to the corefinement.
#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <array>
#include <cmath>
#include <string>

#include "../common/box_polyhedron.h"
#include "polyhedral_exploration/core/box_clipping.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

// A torus around the z axis (radii `ring` and `tube`), `n` x `m` quads split in two, outward.
Polyhedron torus(double ring, double tube, int n, int m, FaceType type) {
  Polyhedron torus;
  for (int i = 0; i < n; ++i) {
    const double u = 2.0 * M_PI * i / n;
    for (int j = 0; j < m; ++j) {
      const double v = 2.0 * M_PI * j / m;
      const double r = ring + tube * std::cos(v);
      torus.vertices.emplace_back(r * std::cos(u), r * std::sin(u), tube * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      torus.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      torus.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      torus.face_types.push_back(type);
      torus.face_types.push_back(type);
    }
  }
  return torus;
}

struct Measures {
  double volume_m3 = 0.0;
  std::array<double, kFaceTypeCount> area_by_type_m2{};
};

Measures measure(const SurfaceMesh& mesh) {
  Measures m;
  m.volume_m3 = PMP::volume(mesh);
  for (auto f : mesh.faces())
    m.area_by_type_m2[static_cast<int>(faceTypeOf(mesh, f))] += PMP::face_area(f, mesh);
  return m;
}

// The corefinement's solid (types carried: sub-faces keep their parent's).
struct KeepTypes : PMP::Corefinement::Default_visitor<SurfaceMesh> {
  uint8_t parent = 0;
  void before_subface_creations(SurfaceMesh::Face_index f, SurfaceMesh& mesh) {
    parent = faceTypeMap(mesh)[f];
  }
  void after_subface_created(SurfaceMesh::Face_index f, SurfaceMesh& mesh) {
    faceTypeMap(mesh)[f] = parent;
  }
  void after_face_copy(SurfaceMesh::Face_index from, const SurfaceMesh& source,
                       SurfaceMesh::Face_index to, SurfaceMesh& target) {
    auto types = source.property_map<SurfaceMesh::Face_index, uint8_t>(kFaceTypePropertyName);
    faceTypeMap(target)[to] = types.first[from];
  }
};

Measures corefinementClip(const Polyhedron& solid, const Eigen::AlignedBox3d& box) {
  SurfaceMesh a = toSurfaceMesh(solid), out;
  SurfaceMesh b = toSurfaceMesh(
      testing::boxPolyhedron(box.min(), box.max(), testing::allOf(FaceType::kBlockBoundary)));
  faceTypeMap(out);
  KeepTypes visitor;
  EXPECT_TRUE(
      PMP::corefine_and_compute_intersection(a, b, out, CGAL::parameters::visitor(visitor)));
  return measure(out);
}

// Clips, checks the result is a valid solid, and compares it with the corefinement's.
SurfaceMesh clipAndCompare(const Polyhedron& solid, const Eigen::AlignedBox3d& box) {
  Polyhedron clipped;
  std::string why;
  EXPECT_TRUE(clipToBox(solid, box, FaceType::kBlockBoundary, &clipped, &why)) << why;
  const SurfaceMesh mesh = toSurfaceMesh(clipped);  // throws unless manifold and oriented
  EXPECT_TRUE(CGAL::is_closed(mesh));
  EXPECT_FALSE(PMP::does_self_intersect(mesh));
  EXPECT_TRUE(mesh.is_empty() || PMP::does_bound_a_volume(mesh));
  for (const auto& v : clipped.vertices) {
    EXPECT_TRUE(box.contains(v)) << v.transpose();
  }
  const Measures ours = measure(mesh), theirs = corefinementClip(solid, box);
  EXPECT_NEAR(ours.volume_m3, theirs.volume_m3, 1e-9 * std::max(1.0, theirs.volume_m3));
  for (int t = 0; t < kFaceTypeCount; ++t) {
    EXPECT_NEAR(ours.area_by_type_m2[t], theirs.area_by_type_m2[t], 1e-9) << "type " << t;
  }
  return mesh;
}

TEST(ClipToBox, BoxCutByBoxIsTheirOverlap) {
  const Polyhedron solid = testing::boxPolyhedron(
      Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(2.1, 1.7, 1.9),
      {FaceType::kObstacle, FaceType::kFrontierFar, FaceType::kObstacle, FaceType::kFrontierSide,
       FaceType::kObstacle, FaceType::kFrontierOcclusion});
  const Eigen::AlignedBox3d box(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(3, 3, 3));
  const SurfaceMesh clipped = clipAndCompare(solid, box);
  EXPECT_NEAR(PMP::volume(clipped), 1.1 * 0.7 * 0.9, 1e-12);
}

TEST(ClipToBox, TorusCutThroughItsHoleIsCappedWithRings) {
  // z <= 0 cuts the torus across its tube: the cross-section is an annulus, a curve inside a
  // curve; the other planes cut the tube into pieces.
  const Polyhedron solid = torus(1.0, 0.3, 48, 24, FaceType::kObstacle);
  clipAndCompare(solid, Eigen::AlignedBox3d(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 0)));
  clipAndCompare(solid,
                 Eigen::AlignedBox3d(Eigen::Vector3d(-0.9, -2, -0.1), Eigen::Vector3d(2, 0.5, 2)));
}

TEST(ClipToBox, SolidInsideStaysAndSolidOutsideVanishes) {
  const Polyhedron solid = torus(1.0, 0.3, 16, 8, FaceType::kFrontierFar);
  Polyhedron clipped;
  ASSERT_TRUE(clipToBox(solid,
                        Eigen::AlignedBox3d(Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)),
                        FaceType::kBlockBoundary, &clipped));
  EXPECT_EQ(clipped.faces, solid.faces);
  ASSERT_TRUE(clipToBox(solid,
                        Eigen::AlignedBox3d(Eigen::Vector3d(3, 3, 3), Eigen::Vector3d(5, 5, 5)),
                        FaceType::kBlockBoundary, &clipped));
  EXPECT_TRUE(clipped.faces.empty());
  EXPECT_TRUE(clipped.vertices.empty());
}

TEST(ClipToBox, BoxInsideSolidComesOutAsTheBox) {
  const Polyhedron solid = testing::boxPolyhedron(
      Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(3, 3, 3), testing::allOf(FaceType::kObstacle));
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 0.5));
  const SurfaceMesh clipped = clipAndCompare(solid, box);
  for (auto f : clipped.faces()) EXPECT_EQ(faceTypeOf(clipped, f), FaceType::kBlockBoundary);
  EXPECT_NEAR(PMP::volume(clipped), 1.0, 1e-12);
}

TEST(ClipToBox, FaceInAWallPlaneIsLeftToTheCorefinement) {
  const Polyhedron solid = testing::boxPolyhedron(
      Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 1), testing::allOf(FaceType::kObstacle));
  Polyhedron clipped;
  std::string why;
  EXPECT_FALSE(clipToBox(solid,
                         Eigen::AlignedBox3d(Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(1, 2, 2)),
                         FaceType::kBlockBoundary, &clipped, &why));
  EXPECT_EQ(why, "a face lies in a wall plane");
}

// A real scan (hundreds of cut points, missing-data holes in its cross-sections) cut by the blocks
// of the world map's default 4 m grid that it reaches, and by a box through its middle.
TEST(ClipToBox, RealScanMatchesTheCorefinement) {
  const TumSequence sequence = readTumSequence(PE_TUM_DIR);
  ASSERT_FALSE(sequence.frames.empty());
  const TumFrame& frame = sequence.frames[60];
  ScanToPolyhedronConfig config;
  const Polyhedron scan = scanToPolyhedron(readTumDepthPng(frame.depth_path), PinholeIntrinsics(),
                                           frame.T_world_camera, config)
                              .polyhedron;
  Eigen::AlignedBox3d bounds;
  for (const auto& v : scan.vertices) bounds.extend(v);
  int cut = 0;
  for (double x = 4.0 * std::floor(bounds.min().x() / 4.0); x < bounds.max().x(); x += 4.0) {
    for (double y = 4.0 * std::floor(bounds.min().y() / 4.0); y < bounds.max().y(); y += 4.0) {
      for (double z = 4.0 * std::floor(bounds.min().z() / 4.0); z < bounds.max().z(); z += 4.0) {
        const SurfaceMesh piece =
            clipAndCompare(scan, Eigen::AlignedBox3d(Eigen::Vector3d(x, y, z),
                                                     Eigen::Vector3d(x + 4.0, y + 4.0, z + 4.0)));
        if (!piece.is_empty()) ++cut;
      }
    }
  }
  EXPECT_GE(cut, 2);
  const Eigen::Vector3d centre = bounds.center();
  clipAndCompare(scan, Eigen::AlignedBox3d(centre - Eigen::Vector3d(0.5, 0.6, 0.7),
                                           centre + Eigen::Vector3d(0.8, 0.7, 0.6)));
}

}  // namespace
}  // namespace polyhedral_exploration
