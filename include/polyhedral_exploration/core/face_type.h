// The type of a polyhedron face: observed surface or one of the kinds of frontier.
#pragma once

#include <cstdint>

namespace polyhedral_exploration {

// Stored as these codes in PLY files (face property `type`) and in messages.
enum class FaceType : uint8_t {
  kObstacle = 0,      // observed surface
  kFrontierFar = 1,   // touches missing data re-projected to the frontier distance (thesis 5.7.1)
  kFrontierSide = 2,  // closing face from the scan boundary to the camera origin (thesis 3.8)
  kFrontierOcclusion = 3,  // spans a depth discontinuity seen at a grazing angle; unknown behind
  // Only in the world map: a face on a wall of a map block, where the block's free space continues
  // into the neighbouring block. Internal: neither surface nor frontier.
  kBlockBoundary = 4,
};

constexpr int kFaceTypeCount = 5;

inline bool isFrontier(FaceType type) {
  return type == FaceType::kFrontierFar || type == FaceType::kFrontierSide ||
         type == FaceType::kFrontierOcclusion;
}

// Obstacle or frontier: a face of the boundary of known free space (not a block wall).
inline bool isSurfaceOrFrontier(FaceType type) { return type != FaceType::kBlockBoundary; }

inline const char* faceTypeName(FaceType type) {
  switch (type) {
    case FaceType::kObstacle:
      return "obstacle";
    case FaceType::kFrontierFar:
      return "frontier_far";
    case FaceType::kFrontierSide:
      return "frontier_side";
    case FaceType::kFrontierOcclusion:
      return "frontier_occlusion";
    case FaceType::kBlockBoundary:
      return "block_boundary";
  }
  return "unknown";
}

// True for the codes 0..4.
inline bool isValidFaceTypeCode(int code) { return code >= 0 && code < kFaceTypeCount; }

}  // namespace polyhedral_exploration
