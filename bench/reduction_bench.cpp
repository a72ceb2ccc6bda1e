// reduction_bench: the measuring half of the scan-reduction benchmark (bench/reduction_bench.py
// drives it). Not a test.
//
//   reduction_bench grid FRAME.png OUT.ply
//       writes the valid-pixel grid mesh of a TUM depth frame (the peers' input).
//   reduction_bench measure FRAME.png --targets 1294,20518 [--repeat N] [--peer NAME=MESH.ply]...
//       prints JSON: our reduction (time per stage, best of N runs) at each target counted in
//       total grid faces and in surface faces (obstacle + occlusion, comparable to the peers'
//       output), CGAL edge collapse (Garland-Heckbert and Lindstrom-Turk) on the valid-pixel grid
//       mesh, and the error (RMS, max point-to-mesh distance over the frame's measured points) of
//       every result, peers' meshes included.
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/surface_distance.h"
#include "polyhedral_exploration/tools/json_writer.h"

namespace pe = polyhedral_exploration;
namespace SMS = CGAL::Surface_mesh_simplification;
using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The valid-pixel grid mesh: the thesis's grid triangulation restricted to faces whose three
// pixels have measured depth, and the measured points.
void validGridMesh(const pe::DepthImage& depth, const pe::PinholeIntrinsics& k,
                   pe::Polyhedron* mesh, std::vector<Eigen::Vector3f>* points) {
  std::vector<int> index(depth.depth_m.size(), -1);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      if (!std::isfinite(z)) continue;
      index[v * depth.width + u] = mesh->vertexCount();
      mesh->vertices.push_back(k.pointAtDepth(u, v, z).cast<double>());
      points->push_back(k.pointAtDepth(u, v, z));
    }
  }
  auto add = [&](int a, int b, int c) {
    if (index[a] >= 0 && index[b] >= 0 && index[c] >= 0) {
      mesh->faces.push_back({index[a], index[b], index[c]});
      mesh->face_types.push_back(pe::FaceType::kObstacle);
    }
  };
  for (int v = 0; v + 1 < depth.height; ++v) {
    for (int u = 0; u + 1 < depth.width; ++u) {
      const int p00 = v * depth.width + u, p10 = p00 + 1, p01 = p00 + depth.width, p11 = p01 + 1;
      add(p00, p11, p01);
      add(p00, p10, p11);
    }
  }
}

// CGAL 5.5 has no face-count stop predicate, and the mesh's face count is stale while it
// collapses (removals are only marked): a visitor counts the faces each collapse removes.
struct FaceCounter {
  long faces = 0;
};

struct CountingVisitor : SMS::Edge_collapse_visitor_base<Mesh> {
  FaceCounter* counter;
  explicit CountingVisitor(FaceCounter* c) : counter(c) {}
  template <class Profile>
  void OnCollapsed(const Profile& profile, const Mesh::Vertex_index&) {
    counter->faces -= (profile.left_face_exists() ? 1 : 0) + (profile.right_face_exists() ? 1 : 0);
  }
};

struct FaceCountStop {
  int target;
  const FaceCounter* counter;
  template <class F, class Profile>
  bool operator()(const F&, const Profile&, std::size_t, std::size_t) const {
    return counter->faces <= target;
  }
};

Mesh toSurfaceMesh(const pe::Polyhedron& soup) {
  std::vector<Kernel::Point_3> points;
  for (const auto& v : soup.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& f : soup.faces)
    polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  namespace PMP = CGAL::Polygon_mesh_processing;
  PMP::repair_polygon_soup(points, polygons);
  PMP::orient_polygon_soup(points, polygons);  // splits non-manifold pixel-grid vertices
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}

pe::Polyhedron fromSurfaceMesh(const Mesh& mesh) {
  pe::Polyhedron result;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (auto v : mesh.vertices()) {
    index[v.idx()] = result.vertexCount();
    const auto& p = mesh.point(v);
    result.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : mesh.faces()) {
    std::array<int, 3> face;
    int i = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) face[i++] = index[v.idx()];
    result.faces.push_back(face);
    result.face_types.push_back(pe::FaceType::kObstacle);
  }
  return result;
}

void writeError(pe::JsonWriter& json, const pe::SurfaceDistance& error) {
  json.field("rms_mm", 1000 * error.rms_m).field("max_mm", 1000 * error.max_m);
}

struct OursRun {
  pe::ScanStageTimes best;
  double best_total = std::numeric_limits<double>::infinity();
  int grid_faces = 0, surface_faces = 0, polyhedron_faces = 0;
  std::string stop_reason;
  double type_agreement = 0;
  pe::SurfaceDistance error;
};

// Our pipeline with one of its steps left out, to show what the step is worth.
struct OursVariant {
  bool flat_blocks = true;  // false: every vertex through the queue
  bool edge_flips = true;   // false: the reduction's own diagonals
};

OursRun runOurs(const pe::DepthImage& depth, const pe::PinholeIntrinsics& k, int target, int repeat,
                const OursVariant& variant = OursVariant()) {
  pe::ScanToPolyhedronConfig config;
  config.reduction.target_faces = target;
  if (!variant.flat_blocks) config.reduction.flat_block_tolerance = 0.0;
  config.flipping.flip_edges = variant.edge_flips;
  config.reduction.limit = std::numeric_limits<double>::infinity();
  OursRun run;
  for (int r = 0; r < repeat; ++r) {
    pe::ScanIntermediates intermediates;
    const auto result =
        pe::scanToPolyhedron(depth, k, Eigen::Isometry3d::Identity(), config, &intermediates);
    if (result.times.total() < run.best_total) {
      run.best_total = result.times.total();
      run.best = result.times;
    }
    if (r == 0) {
      const pe::Polyhedron surface = pe::buildScanPolyhedron(intermediates.reduced_mesh, false);
      run.grid_faces = surface.faceCount();
      run.surface_faces = 0;
      for (pe::FaceType type : surface.face_types)
        run.surface_faces += type != pe::FaceType::kFrontierFar;
      run.polyhedron_faces = result.polyhedron.faceCount();
      run.stop_reason = result.reduction.stop_reason;
      run.type_agreement = result.reduction.type_agreement;
      run.error = pe::pointToMeshDistance(intermediates.valid_points_camera, surface.vertices,
                                          surface.faces);
    }
  }
  return run;
}

// The total-face target at which our surface (non-far) faces come closest to `surface_target`.
int targetForSurfaceFaces(const pe::DepthImage& depth, const pe::PinholeIntrinsics& k,
                          int surface_target) {
  int low = surface_target, high = 4 * surface_target;
  for (int step = 0; step < 9 && high - low > surface_target / 100; ++step) {
    const int middle = (low + high) / 2;
    if (runOurs(depth, k, middle, 1).surface_faces < surface_target) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return high;
}

void writeOurs(pe::JsonWriter& json, const std::string& method, const std::string& count_mode,
               int target, const OursRun& run) {
  json.beginObject()
      .field("method", method)
      .field("count", count_mode)
      .field("target", target)
      .field("faces", run.grid_faces)
      .field("surface_faces", run.surface_faces)
      .field("polyhedron_faces", run.polyhedron_faces)
      .field("stop_reason", run.stop_reason)
      .field("type_agreement", run.type_agreement)
      .field("time_ms", run.best.total());
  json.key("stage_ms").beginObject();
  run.best.forEachStage([&json](const char* stage, double ms) { json.field(stage, ms); });
  json.endObject();
  writeError(json, run.error);
  json.endObject();
}

int measure(int argc, char** argv) {
  const std::string frame = argv[2];
  std::vector<int> targets;
  std::vector<std::pair<std::string, std::string>> peers;
  int repeat = 3;
  std::string save_dir;  // when set, every result mesh is written there as PLY
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--targets" && i + 1 < argc) {
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) targets.push_back(std::stoi(item));
    } else if (arg == "--save-dir" && i + 1 < argc) {
      save_dir = argv[++i];
    } else if (arg == "--repeat" && i + 1 < argc) {
      repeat = std::stoi(argv[++i]);
    } else if (arg == "--peer" && i + 1 < argc) {
      const std::string spec = argv[++i];
      const size_t eq = spec.find('=');
      peers.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  const pe::PinholeIntrinsics k;
  const pe::DepthImage depth = pe::readTumDepthPng(frame);
  pe::Polyhedron grid;
  std::vector<Eigen::Vector3f> points;
  validGridMesh(depth, k, &grid, &points);

  pe::JsonWriter json;
  json.beginObject()
      .field("frame", frame)
      .field("valid_points", points.size())
      .field("grid_faces", grid.faceCount());
  json.key("results").beginArray();
  for (int target : targets) {
    writeOurs(json, "ours", "total", target, runOurs(depth, k, target, repeat));
    writeOurs(json, "ours", "surface", target,
              runOurs(depth, k, targetForSurfaceFaces(depth, k, target), repeat));
    OursVariant without_flat_blocks, without_flips;
    without_flat_blocks.flat_blocks = false;
    without_flips.edge_flips = false;
    writeOurs(json, "ours_without_flat_blocks", "total", target,
              runOurs(depth, k, target, repeat, without_flat_blocks));
    writeOurs(json, "ours_without_edge_flips", "total", target,
              runOurs(depth, k, target, repeat, without_flips));
    for (const char* policy : {"cgal_garland_heckbert", "cgal_lindstrom_turk"}) {
      double best_ms = std::numeric_limits<double>::infinity();
      pe::Polyhedron result;
      for (int r = 0; r < repeat; ++r) {
        Mesh mesh = toSurfaceMesh(grid);
        const auto start = std::chrono::steady_clock::now();
        FaceCounter counter{static_cast<long>(mesh.number_of_faces())};
        const FaceCountStop stop{target, &counter};
        if (std::strcmp(policy, "cgal_garland_heckbert") == 0) {
          SMS::GarlandHeckbert_plane_policies<Mesh, Kernel> gh(mesh);
          SMS::edge_collapse(mesh, stop,
                             CGAL::parameters::get_cost(gh.get_cost())
                                 .get_placement(gh.get_placement())
                                 .visitor(CountingVisitor(&counter)));
        } else {  // Lindstrom-Turk cost and placement, CGAL's default
          SMS::edge_collapse(mesh, stop, CGAL::parameters::visitor(CountingVisitor(&counter)));
        }
        best_ms = std::min(best_ms, msSince(start));
        if (r == 0) {
          mesh.collect_garbage();
          result = fromSurfaceMesh(mesh);
          if (!save_dir.empty()) {
            pe::writePolyhedronPly(save_dir + "/" + policy + "_" + std::to_string(target) + ".ply",
                                   result);
          }
        }
      }
      json.beginObject()
          .field("method", policy)
          .field("target", target)
          .field("faces", result.faceCount())
          .field("time_ms", best_ms);
      writeError(json, pe::pointToMeshDistance(points, result.vertices, result.faces));
      json.endObject();
    }
    for (const auto& peer : peers) {
      const std::string suffix = "_" + std::to_string(target) + ".ply";
      if (peer.second.size() < suffix.size() ||
          peer.second.compare(peer.second.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      const pe::Polyhedron mesh = pe::readPolyhedronPly(peer.second);
      json.beginObject()
          .field("method", peer.first)
          .field("target", target)
          .field("faces", mesh.faceCount());
      writeError(json, pe::pointToMeshDistance(points, mesh.vertices, mesh.faces));
      json.endObject();
    }
  }
  json.endArray().endObject();
  std::cout << json.str() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 4 && std::string(argv[1]) == "grid") {
      pe::Polyhedron grid;
      std::vector<Eigen::Vector3f> points;
      validGridMesh(pe::readTumDepthPng(argv[2]), pe::PinholeIntrinsics(), &grid, &points);
      pe::writePolyhedronPly(argv[3], grid);
      return 0;
    }
    if (argc >= 3 && std::string(argv[1]) == "measure") return measure(argc, argv);
    std::fprintf(stderr,
                 "usage: reduction_bench grid FRAME.png OUT.ply | measure FRAME.png --targets N,M "
                 "[--repeat R] [--peer NAME=MESH_TARGET.ply]...\n");
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "reduction_bench: error: %s\n", error.what());
    return 1;
  }
}
