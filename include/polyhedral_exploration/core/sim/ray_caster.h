// Ray casting against a scene with Embree 3 (rtcIntersect1: one ray at a time, the path that
// hits correctly here; Open3D 0.16's packet path misses everything on these machines).
#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace polyhedral_exploration {

struct RayHit {
  bool hit = false;
  float distance_m = 0.0f;                           // along the (unit) direction
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal of the triangle hit
  uint32_t triangle = 0;
};

class RayCaster {
 public:
  // Builds the scene's acceleration structure (a copy: the scene may go). Throws
  // std::runtime_error when Embree cannot start.
  explicit RayCaster(const SceneMesh& scene);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // The first surface along origin + t * direction (unit) for t in (min_m, max_m). Thread-safe.
  RayHit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float min_m,
              float max_m) const;
  // Whether any surface lies along the ray for t in (min_m, max_m). Thread-safe.
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float min_m,
                float max_m) const;

 private:
  struct Embree;
  std::unique_ptr<Embree> embree_;
};

}  // namespace polyhedral_exploration
