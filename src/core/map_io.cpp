#include "polyhedral_exploration/core/map_io.h"

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/rigid_pose.h"

namespace polyhedral_exploration {
namespace {
constexpr const char* kBlockSizeComment = "block_size ";
// Absent from maps saved before the grid could be shifted: their walls lie at multiples of the
// block size (shift 0).
constexpr const char* kBlockGridShiftComment = "block_grid_shift ";
constexpr const char* kKeyframeComment = "keyframe ";
}  // namespace

void saveMap(const std::string& path, const WorldMap& map) {
  Polyhedron all;
  PlyExtras extras;
  extras.double_precision = true;
  std::ostringstream size;
  size.precision(17);
  size << kBlockSizeComment << map.config().block_size;
  std::ostringstream shift;
  shift.precision(17);
  shift << kBlockGridShiftComment << map.config().block_grid_shift;
  extras.comments.push_back("polyhedral_exploration world map");
  extras.comments.push_back(size.str());
  extras.comments.push_back(shift.str());
  for (const auto& pose : map.keyframes()) {  // the keyframe rule continues after a reload
    std::ostringstream keyframe;
    keyframe.precision(17);
    keyframe << kKeyframeComment;
    const Eigen::Quaterniond q(pose.linear());
    keyframe << pose.translation().x() << ' ' << pose.translation().y() << ' '
             << pose.translation().z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' '
             << q.w();
    extras.comments.push_back(keyframe.str());
  }
  std::vector<int32_t> vx, vy, vz, fx, fy, fz;
  for (const auto& entry : map.blocks()) {
    const Polyhedron block = toPolyhedron(entry.second);
    const int offset = all.vertexCount();
    all.vertices.insert(all.vertices.end(), block.vertices.begin(), block.vertices.end());
    for (int i = 0; i < block.vertexCount(); ++i) {
      vx.push_back(entry.first.x);
      vy.push_back(entry.first.y);
      vz.push_back(entry.first.z);
    }
    for (int f = 0; f < block.faceCount(); ++f) {
      const auto& face = block.faces[f];
      all.faces.push_back({face[0] + offset, face[1] + offset, face[2] + offset});
      all.face_types.push_back(block.face_types[f]);
      fx.push_back(entry.first.x);
      fy.push_back(entry.first.y);
      fz.push_back(entry.first.z);
    }
  }
  extras.vertex_ints = {{"block_x", vx}, {"block_y", vy}, {"block_z", vz}};
  extras.face_ints = {{"block_x", fx}, {"block_y", fy}, {"block_z", fz}};
  writePolyhedronPly(path, all, PlyEncoding::kBinaryLittleEndian, &extras);
}

WorldMap loadMap(const std::string& path, WorldMapConfig config) {
  PlyExtras extras;
  const Polyhedron all = readPolyhedronPly(path, nullptr, &extras);
  bool has_block_size = false;
  config.block_grid_shift = 0.0;
  std::vector<Eigen::Isometry3d> keyframes;
  // The number after `prefix` in `comment`.
  auto numberIn = [&path](const std::string& comment, const char* prefix) {
    const std::string text = comment.substr(std::string(prefix).size());
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || text.find_first_not_of(' ', used) != std::string::npos)
      throw std::runtime_error(path + ": bad comment '" + comment + "'");
    return value;
  };
  for (const auto& comment : extras.comments) {
    if (comment.rfind(kBlockSizeComment, 0) == 0) {
      config.block_size = numberIn(comment, kBlockSizeComment);
      has_block_size = true;
    } else if (comment.rfind(kBlockGridShiftComment, 0) == 0) {
      config.block_grid_shift = numberIn(comment, kBlockGridShiftComment);
    } else if (comment.rfind(kKeyframeComment, 0) == 0) {
      try {
        keyframes.push_back(parsePose(comment.substr(std::string(kKeyframeComment).size())));
      } catch (const std::exception& error) {
        throw std::runtime_error(path + ": bad keyframe: " + error.what());
      }
    }
  }
  const auto* vx = extras.vertexInts("block_x");
  const auto* vy = extras.vertexInts("block_y");
  const auto* vz = extras.vertexInts("block_z");
  const auto* fx = extras.faceInts("block_x");
  const auto* fy = extras.faceInts("block_y");
  const auto* fz = extras.faceInts("block_z");
  if (!has_block_size || !vx || !vy || !vz || !fx || !fy || !fz) {
    throw std::runtime_error(
        path + ": not a polyhedral_exploration world map (no block size or block ids)");
  }
  // Vertices and faces of a block are contiguous and in the block's own index order; blocks are
  // rebuilt the way WorldMap keeps them (toSurfaceMesh of their vertex and face lists).
  std::map<BlockKey, Polyhedron> lists;
  std::map<BlockKey, int> first_vertex;
  for (int i = 0; i < all.vertexCount(); ++i) {
    const BlockKey key{(*vx)[i], (*vy)[i], (*vz)[i]};
    Polyhedron& block = lists[key];
    if (block.vertices.empty()) first_vertex[key] = i;
    if (i - first_vertex[key] != block.vertexCount()) {
      throw std::runtime_error(path + ": the vertices of a block are not contiguous");
    }
    block.vertices.push_back(all.vertices[i]);
  }
  for (int f = 0; f < all.faceCount(); ++f) {
    const BlockKey key{(*fx)[f], (*fy)[f], (*fz)[f]};
    const auto found = lists.find(key);
    if (found == lists.end())
      throw std::runtime_error(path + ": a face belongs to a block without vertices");
    Polyhedron& block = found->second;
    std::array<int, 3> face;
    for (int i = 0; i < 3; ++i) {
      face[i] = all.faces[f][i] - first_vertex[key];
      if (face[i] < 0 || face[i] >= block.vertexCount()) {
        throw std::runtime_error(path + ": a face uses a vertex of another block");
      }
    }
    block.faces.push_back(face);
    block.face_types.push_back(all.face_types[f]);
  }
  try {
    config.validate();  // the grid read from the file
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(path + ": " + error.what());
  }
  for (size_t k = 0; k < keyframes.size(); ++k) {
    try {
      requirePoseWithin("keyframe " + std::to_string(k), keyframes[k], config.max_coordinate);
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(path + ": " + error.what());
    }
  }
  // Every block inside its cube of that grid (else unions would cut scans to the wrong cubes);
  // checked on the vertex lists, before the blocks are built and checked as solids.
  const BlockGrid grid{config.block_size, config.block_grid_shift};
  const double key_bound = config.max_coordinate / config.block_size + 1.0;
  for (const auto& entry : lists) {
    const BlockKey& key = entry.first;
    for (int32_t index : {key.x, key.y, key.z}) {
      if (std::abs(static_cast<double>(index)) > key_bound) {
        throw std::runtime_error(path + ": block " + entry.first.text() +
                                 " lies beyond max_coordinate (" +
                                 std::to_string(config.max_coordinate) + " m)");
      }
    }
  }
  const double slack = 1e-9 * std::max(1.0, config.block_size);
  for (const auto& entry : lists) {
    const Kernel::Iso_cuboid_3 cube = grid.cubeOf(entry.first);
    for (const Eigen::Vector3d& v : entry.second.vertices) {
      for (int axis = 0; axis < 3; ++axis) {
        if (v[axis] < cube.min()[axis] - slack || v[axis] > cube.max()[axis] + slack) {
          throw std::runtime_error(path + ": block " + entry.first.text() +
                                   " lies outside its cube of the file's block grid (block_size " +
                                   std::to_string(config.block_size) + ", block_grid_shift " +
                                   std::to_string(config.block_grid_shift) + ")");
        }
      }
    }
  }
  std::map<BlockKey, SurfaceMesh> blocks;
  for (const auto& entry : lists) {
    try {
      blocks.emplace(entry.first, toSurfaceMesh(entry.second));
    } catch (const std::exception& error) {
      throw std::runtime_error(path + ": a block is not a polyhedron: " + error.what());
    }
    // A broken block would fail every later union of it: refused here, with the reason.
    const std::string defect = blockDefect(blocks.at(entry.first));
    if (!defect.empty()) {
      throw std::runtime_error(path + ": block " + entry.first.text() + " is not valid: " + defect);
    }
  }
  WorldMap map(config);
  map.restore(std::move(blocks), std::move(keyframes));
  map.weldBlocks();
  return map;
}

}  // namespace polyhedral_exploration
