#include "polyhedral_exploration/core/sim/observability.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "polyhedral_exploration/core/sim/holonomic_robot.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

// Samples binned in cubes of `cell` metres, to find those near a viewpoint.
class SampleGrid {
 public:
  SampleGrid(const std::vector<Eigen::Vector3f>& points, double cell) : cell_(cell) {
    for (size_t i = 0; i < points.size(); ++i)
      bins_[key(points[i])].push_back(static_cast<uint32_t>(i));
  }
  template <class Visit>
  void forEachNear(const Eigen::Vector3f& p, double radius, Visit visit) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const Eigen::Vector3i c = index(p);
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dz = -reach; dz <= reach; ++dz) {
          const auto bin = bins_.find(pack(c + Eigen::Vector3i(dx, dy, dz)));
          if (bin == bins_.end()) continue;
          for (uint32_t i : bin->second) visit(i);
        }
      }
    }
  }

 private:
  Eigen::Vector3i index(const Eigen::Vector3f& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / cell_)),
                           static_cast<int>(std::floor(p.y() / cell_)),
                           static_cast<int>(std::floor(p.z() / cell_)));
  }
  static int64_t pack(const Eigen::Vector3i& i) {
    return (static_cast<int64_t>(i.x() + (1 << 20)) << 42) |
           (static_cast<int64_t>(i.y() + (1 << 20)) << 21) | (i.z() + (1 << 20));
  }
  int64_t key(const Eigen::Vector3f& p) const { return pack(index(p)); }
  double cell_;
  std::unordered_map<int64_t, std::vector<uint32_t>> bins_;
};

// Runs body(first, end) over [0, n) on `threads` threads.
template <class Body>
void parallelFor(size_t n, int threads, Body body) {
  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(body, n * t / workers, n * (t + 1) / workers);
  body(0, n / workers);
  for (auto& worker : pool) worker.join();
}

// Whether the camera's return from a surface at the sample is within `tolerance` of the depth
// `seen` along the ray: the sample lies on the first surface the ray meets.
bool sameSurface(float seen, float distance, float tolerance) {
  return std::isfinite(seen) && std::abs(seen - distance) <= tolerance;
}

}  // namespace

SurfaceSamples sampleSurface(const SceneMesh& scene, const Eigen::AlignedBox3d& bounds,
                             double per_m2, uint32_t seed) {
  requireInRange("samples per square metre", per_m2, aboveRange(0.0, 1e6));
  SurfaceSamples samples;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& t : scene.triangles) {
    const Eigen::Vector3d a = scene.vertices[t[0]].cast<double>(),
                          b = scene.vertices[t[1]].cast<double>(),
                          c = scene.vertices[t[2]].cast<double>();
    Eigen::AlignedBox3d box;
    box.extend(a).extend(b).extend(c);
    if (!bounds.isEmpty() && !bounds.intersects(box)) continue;
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0.0)) continue;
    const Eigen::Vector3f normal = (cross / cross.norm()).cast<float>();
    const double expected = area * per_m2;
    const int count = static_cast<int>(expected) + (unit(rng) < expected - std::floor(expected));
    for (int k = 0; k < count; ++k) {
      const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
      const Eigen::Vector3d p = (1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c;
      if (!bounds.isEmpty() && !bounds.contains(p)) continue;
      samples.points.push_back(p.cast<float>());
      samples.normals.push_back(normal);
    }
  }
  samples.area_m2 = static_cast<double>(samples.points.size()) / per_m2;
  return samples;
}

std::vector<Eigen::Vector3f> reachableViewpoints(const SceneMesh& scene,
                                                 const Eigen::AlignedBox3d& bounds,
                                                 const Eigen::Vector3d& start,
                                                 const ObservabilityConfig& config) {
  if (!bounds.contains(start)) throw std::invalid_argument("the start lies outside the bounds");
  const SceneClearance clearance(scene);
  if (clearance.distance(start) < config.robot_radius) {
    throw std::invalid_argument("the start lies nearer than robot_radius to the scene");
  }
  const double h = config.voxel;
  const Eigen::Vector3i n = ((bounds.sizes() / h).array().floor()).cast<int>().max(1);
  const auto indexOf = [&](int i, int j, int k) {
    return (static_cast<size_t>(k) * n.y() + j) * n.x() + i;
  };
  const auto centre = [&](int i, int j, int k) {
    return Eigen::Vector3d(bounds.min() + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
  };
  if (static_cast<double>(n.x()) * n.y() * n.z() > 5e7) {
    throw std::invalid_argument("the bounds hold more than 5e7 voxels of " + std::to_string(h) +
                                " m");
  }
  std::vector<int8_t> state(static_cast<size_t>(n.x()) * n.y() * n.z(), -1);  // -1 unknown
  auto isFree = [&](int i, int j, int k) {
    int8_t& s = state[indexOf(i, j, k)];
    if (s < 0) s = clearance.distance(centre(i, j, k)) >= config.robot_radius ? 1 : 0;
    return s == 1;
  };
  Eigen::Vector3i first = ((start - bounds.min()) / h).array().floor().cast<int>();
  first = first.cwiseMax(0).cwiseMin(n - Eigen::Vector3i::Ones());
  std::vector<uint8_t> reached(state.size(), 0);
  std::deque<Eigen::Vector3i> queue;
  if (isFree(first.x(), first.y(), first.z())) {
    queue.push_back(first);
    reached[indexOf(first.x(), first.y(), first.z())] = 1;
  }
  const int step = std::max(1, static_cast<int>(std::lround(config.viewpoint_spacing / h)));
  std::vector<Eigen::Vector3f> viewpoints;
  const Eigen::Vector3i offsets[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  while (!queue.empty()) {
    const Eigen::Vector3i v = queue.front();
    queue.pop_front();
    if (v.x() % step == 0 && v.y() % step == 0 && v.z() % step == 0) {
      viewpoints.push_back(centre(v.x(), v.y(), v.z()).cast<float>());
    }
    for (const auto& o : offsets) {
      const Eigen::Vector3i w = v + o;
      if ((w.array() < 0).any() || (w.array() >= n.array()).any()) continue;
      uint8_t& seen = reached[indexOf(w.x(), w.y(), w.z())];
      if (seen || !isFree(w.x(), w.y(), w.z())) continue;
      seen = 1;
      queue.push_back(w);
    }
  }
  return viewpoints;
}

namespace {

// Per sample: the eyes within `radius` that `sees(sample, eye)` accepts (range, field of view,
// incidence), nearest first; a ray from each (at most max_candidates) until one reaches the
// sample before anything else. The index of that eye (kNotSeen: none); with `earliest`, of the
// first eye in their order that sees the sample (the eyes before the nearest seeing one are
// tried in order, at most max_candidates of them: the poses of a trajectory, in time).
template <typename Sees>
std::vector<uint32_t> seeingEyes(const RayCaster& scene, const SurfaceSamples& samples,
                                 const std::vector<Eigen::Vector3f>& eyes, double radius,
                                 const ObservabilityConfig& config, bool earliest,
                                 const Sees& sees) {
  std::vector<uint32_t> seen_by(samples.points.size(), kNotSeen);
  const SampleGrid grid(eyes, config.max_range);
  const float cos_incidence = static_cast<float>(std::cos(config.max_incidence_angle * M_PI / 180));
  parallelFor(samples.points.size(), config.threads, [&](size_t first, size_t end) {
    std::vector<std::pair<float, uint32_t>> candidates;
    std::vector<uint32_t> earlier;
    for (size_t i = first; i < end; ++i) {
      const Eigen::Vector3f& point = samples.points[i];
      const auto reaches = [&](uint32_t e) {
        const Eigen::Vector3f offset = point - eyes[e];
        const float distance = offset.norm();
        const RayHit hit = scene.cast(eyes[e], offset / distance, 0.0f, distance + 0.05f);
        return hit.hit && sameSurface(hit.distance_m, distance, 0.005f + 0.002f * distance);
      };
      candidates.clear();
      grid.forEachNear(point, radius, [&](uint32_t e) {
        if (!sees(point, e)) return;
        const Eigen::Vector3f offset = point - eyes[e];
        const float distance = offset.norm();
        if (std::abs(offset.dot(samples.normals[i])) < cos_incidence * distance) return;
        candidates.emplace_back(distance, e);
      });
      const size_t tries = std::min<size_t>(candidates.size(), config.max_candidates);
      std::partial_sort(candidates.begin(), candidates.begin() + tries, candidates.end());
      for (size_t c = 0; c < tries && seen_by[i] == kNotSeen; ++c) {
        if (reaches(candidates[c].second)) seen_by[i] = candidates[c].second;
      }
      if (!earliest || seen_by[i] == kNotSeen) continue;
      earlier.clear();
      for (const auto& candidate : candidates) {
        if (candidate.second < seen_by[i]) earlier.push_back(candidate.second);
      }
      std::sort(earlier.begin(), earlier.end());
      const size_t earlier_tries = std::min<size_t>(earlier.size(), config.max_candidates);
      for (size_t c = 0; c < earlier_tries; ++c) {
        if (reaches(earlier[c])) {
          seen_by[i] = earlier[c];
          break;
        }
      }
    }
  });
  return seen_by;
}

std::vector<uint8_t> flags(const std::vector<uint32_t>& seen_by) {
  std::vector<uint8_t> observable(seen_by.size());
  for (size_t i = 0; i < seen_by.size(); ++i) observable[i] = seen_by[i] != kNotSeen;
  return observable;
}

}  // namespace

std::vector<uint8_t> observableFromViewpoints(const RayCaster& scene, const SurfaceSamples& samples,
                                              const std::vector<Eigen::Vector3f>& viewpoints,
                                              const ObservabilityConfig& config) {
  const float tan_fov = static_cast<float>(std::tan(config.half_vertical_fov * M_PI / 180));
  return flags(seeingEyes(scene, samples, viewpoints, config.max_range, config, false,
                          [&](const Eigen::Vector3f& point, uint32_t v) {
                            const Eigen::Vector3f offset = point - viewpoints[v];
                            // A level camera turned towards the sample: its depth is the
                            // horizontal distance.
                            const float horizontal = std::hypot(offset.x(), offset.y());
                            return horizontal >= config.min_range &&
                                   horizontal <= config.max_range &&
                                   std::abs(offset.z()) <= tan_fov * horizontal;
                          }));
}

std::vector<uint32_t> firstSeeingPoses(const RayCaster& scene, const SurfaceSamples& samples,
                                       const std::vector<Eigen::Isometry3d>& T_world_optical,
                                       const PinholeIntrinsics& k, int width, int height,
                                       const ObservabilityConfig& config) {
  std::vector<Eigen::Vector3f> eyes;
  std::vector<Eigen::Isometry3f> inverses;
  for (const auto& T : T_world_optical) {
    eyes.push_back(T.translation().cast<float>());
    inverses.push_back(T.inverse().cast<float>());
  }
  // The farthest a sample in the image can lie: max_range of depth at an image corner.
  const double max_ray =
      config.max_range *
      std::sqrt(1.0 + std::pow(std::max(width, height) / std::min(k.fx, k.fy), 2));
  return seeingEyes(scene, samples, eyes, max_ray, config, true,
                    [&](const Eigen::Vector3f& point, uint32_t p) {
                      const Eigen::Vector3f q = inverses[p] * point;  // in the optical frame
                      if (q.z() < config.min_range || q.z() > config.max_range) return false;
                      const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
                      return u >= -0.5 && v >= -0.5 && u <= width - 0.5 && v <= height - 0.5;
                    });
}

}  // namespace polyhedral_exploration
