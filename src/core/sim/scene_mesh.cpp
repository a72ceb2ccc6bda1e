#include "polyhedral_exploration/core/sim/scene_mesh.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

std::runtime_error sceneError(const std::string& path, const std::string& reason) {
  return std::runtime_error(path + ": " + reason);
}

std::string lowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  std::string extension = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

uint64_t fileSize(std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  return size < 0 ? 0 : static_cast<uint64_t>(size);
}

SceneMesh fromPolyhedron(const Polyhedron& polyhedron) {
  SceneMesh scene;
  scene.vertices.reserve(polyhedron.vertices.size());
  for (const Eigen::Vector3d& v : polyhedron.vertices) scene.vertices.push_back(v.cast<float>());
  for (const auto& face : polyhedron.faces) {
    scene.triangles.push_back({static_cast<uint32_t>(face[0]), static_cast<uint32_t>(face[1]),
                               static_cast<uint32_t>(face[2])});
  }
  return scene;
}

// OBJ: `v x y z [w]` and `f a b c ...` with a, b, c as i, i/t, i//n or i/t/n (1-based; negative:
// from the end). Everything else (normals, texture coordinates, groups, materials) is skipped.
SceneMesh readObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw sceneError(path, std::strerror(errno));
  SceneMesh scene;
  std::string line;
  int number = 0;
  std::vector<int64_t> corners;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    const std::string where = "line " + std::to_string(number);
    try {
      if (key == "v") {
        std::string x, y, z;
        if (!(words >> x >> y >> z)) throw std::invalid_argument(where + ": a vertex needs x y z");
        scene.vertices.emplace_back(parseFiniteNumber(where + ": x", x),
                                    parseFiniteNumber(where + ": y", y),
                                    parseFiniteNumber(where + ": z", z));
      } else if (key == "f") {
        corners.clear();
        for (std::string corner; words >> corner;) {
          const std::string index = corner.substr(0, corner.find('/'));
          int64_t i =
              parseInteger(where + ": vertex index", index, -(int64_t{1} << 31), int64_t{1} << 31);
          i = i < 0 ? static_cast<int64_t>(scene.vertices.size()) + i : i - 1;
          if (i < 0 || i >= static_cast<int64_t>(scene.vertices.size())) {
            throw std::invalid_argument(where + ": vertex index " + index + " refers to no vertex");
          }
          corners.push_back(i);
        }
        if (corners.size() < 3) throw std::invalid_argument(where + ": a face needs 3 corners");
        for (size_t k = 2; k < corners.size(); ++k) {
          scene.triangles.push_back({static_cast<uint32_t>(corners[0]),
                                     static_cast<uint32_t>(corners[k - 1]),
                                     static_cast<uint32_t>(corners[k])});
        }
      }
    } catch (const std::invalid_argument& error) {
      throw sceneError(path, error.what());
    }
  }
  return scene;
}

// STL, binary (an 80-byte header, a triangle count, 50 bytes a triangle) or ascii ("solid ...").
SceneMesh readStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw sceneError(path, std::strerror(errno));
  const uint64_t bytes = fileSize(in);
  char header[84] = {0};
  in.read(header, sizeof(header));
  const bool maybe_ascii = std::strncmp(header, "solid", 5) == 0;
  uint32_t count = 0;
  std::memcpy(&count, header + 80, 4);
  SceneMesh scene;
  if (in.gcount() == 84 && bytes == 84 + 50 * static_cast<uint64_t>(count)) {
    scene.vertices.reserve(3 * static_cast<size_t>(count));
    char record[50];
    for (uint32_t t = 0; t < count; ++t) {
      in.read(record, sizeof(record));
      if (in.gcount() != 50) throw sceneError(path, "binary STL ends early");
      for (int corner = 0; corner < 3; ++corner) {
        float v[3];
        std::memcpy(v, record + 12 + 12 * corner, 12);
        scene.vertices.emplace_back(v[0], v[1], v[2]);
      }
      const uint32_t first = 3 * t;
      scene.triangles.push_back({first, first + 1, first + 2});
    }
    return scene;
  }
  if (!maybe_ascii) {
    throw sceneError(path, "neither ascii STL ('solid') nor binary STL (" + std::to_string(bytes) +
                               " bytes, not 84 + 50 x the triangle count " + std::to_string(count) +
                               ")");
  }
  in.clear();
  in.seekg(0);
  std::string word;
  std::vector<Eigen::Vector3f> corners;
  int vertex_words = 0;
  while (in >> word) {
    if (word != "vertex") continue;
    std::string x, y, z;
    if (!(in >> x >> y >> z)) throw sceneError(path, "ascii STL: a vertex needs x y z");
    ++vertex_words;
    const std::string where = "ascii STL vertex " + std::to_string(vertex_words);
    try {
      scene.vertices.emplace_back(parseFiniteNumber(where, x), parseFiniteNumber(where, y),
                                  parseFiniteNumber(where, z));
    } catch (const std::invalid_argument& error) {
      throw sceneError(path, error.what());
    }
    if (scene.vertices.size() % 3 == 0) {
      const uint32_t first = static_cast<uint32_t>(scene.vertices.size() - 3);
      scene.triangles.push_back({first, first + 1, first + 2});
    }
  }
  if (scene.vertices.size() % 3 != 0) throw sceneError(path, "ascii STL: a facet is incomplete");
  return scene;
}

}  // namespace

Eigen::AlignedBox3d SceneMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& t : triangles) {
    for (uint32_t v : t) box.extend(vertices[v].cast<double>());
  }
  return box;
}

double SceneMesh::area() const {
  double sum = 0.0;
  for (const auto& t : triangles) {
    sum += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  }
  return sum;
}

SceneMesh readSceneMesh(const std::string& path, double max_coordinate_m) {
  const std::string extension = lowerExtension(path);
  SceneMesh scene;
  if (extension == "ply") {
    scene = fromPolyhedron(readPolyhedronPly(path, nullptr, nullptr, PlyPolygons::kFanTriangulate));
  } else if (extension == "obj") {
    scene = readObj(path);
  } else if (extension == "stl") {
    scene = readStl(path);
  } else {
    throw sceneError(path, "unknown scene format '." + extension + "'; allowed: .ply, .obj, .stl");
  }
  for (size_t i = 0; i < scene.vertices.size(); ++i) {
    const Eigen::Vector3f& v = scene.vertices[i];
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > max_coordinate_m) {
      throw sceneError(path, "vertex " + std::to_string(i) +
                                 " is not finite or lies beyond max_coordinate (" +
                                 std::to_string(max_coordinate_m) + " m)");
    }
  }
  // Degenerate triangles (repeated corners, zero area) hit nothing: dropped.
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(scene.triangles.size());
  for (const auto& t : scene.triangles) {
    const Eigen::Vector3f& a = scene.vertices[t[0]];
    if ((scene.vertices[t[1]] - a).cross(scene.vertices[t[2]] - a).squaredNorm() > 0.0f) {
      kept.push_back(t);
    }
  }
  scene.triangles.swap(kept);
  if (scene.triangles.empty()) throw sceneError(path, "the scene has no (non-degenerate) triangle");
  return scene;
}

void addGroundPlane(SceneMesh* scene, double margin_m) {
  const Eigen::AlignedBox3d box = scene->bounds();
  const float x0 = static_cast<float>(box.min().x() - margin_m),
              x1 = static_cast<float>(box.max().x() + margin_m),
              y0 = static_cast<float>(box.min().y() - margin_m),
              y1 = static_cast<float>(box.max().y() + margin_m);
  const uint32_t first = static_cast<uint32_t>(scene->vertices.size());
  scene->vertices.emplace_back(x0, y0, 0.0f);
  scene->vertices.emplace_back(x1, y0, 0.0f);
  scene->vertices.emplace_back(x1, y1, 0.0f);
  scene->vertices.emplace_back(x0, y1, 0.0f);
  scene->triangles.push_back({first, first + 1, first + 2});  // facing up
  scene->triangles.push_back({first, first + 2, first + 3});
}

}  // namespace polyhedral_exploration
