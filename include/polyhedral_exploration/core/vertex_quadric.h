// Quadric error of a vertex (Garland and Heckbert 1997): the area-weighted sum of squared distances
// to a set of planes, as a function of where the vertex goes. Stored relative to the vertex's own
// position, so that single precision suffices (offsets are centimetres, not the metres of the
// camera frame).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace polyhedral_exploration {

struct VertexQuadric {
  // E(x) = x^T A x + 2 b^T x + c for x = position - centre; A symmetric (xx, xy, xz, yy, yz, zz).
  float a[6] = {0, 0, 0, 0, 0, 0};
  float b[3] = {0, 0, 0};
  float c = 0.0f;
  float weight = 0.0f;  // total plane area, m^2

  // Adds the plane with unit normal n through the centre, weighted by `area`.
  void addPlaneThroughCentre(const Eigen::Vector3f& n, float area) {
    a[0] += area * n.x() * n.x();
    a[1] += area * n.x() * n.y();
    a[2] += area * n.x() * n.z();
    a[3] += area * n.y() * n.y();
    a[4] += area * n.y() * n.z();
    a[5] += area * n.z() * n.z();
    weight += area;
  }

  // Squared error, m^2 * m^2 of area, at offset x from the centre.
  float error(const Eigen::Vector3f& x) const {
    const float ax = a[0] * x.x() + a[1] * x.y() + a[2] * x.z();
    const float ay = a[1] * x.x() + a[3] * x.y() + a[4] * x.z();
    const float az = a[2] * x.x() + a[4] * x.y() + a[5] * x.z();
    return x.x() * ax + x.y() * ay + x.z() * az +
           2.0f * (b[0] * x.x() + b[1] * x.y() + b[2] * x.z()) + c;
  }

  // Lowest squared error over `count` offsets (dx, dy, dz in separate arrays, so that the loop
  // vectorizes); *best_index receives its index.
  float lowestError(const float* dx, const float* dy, const float* dz, int count,
                    int* best_index) const {
    *best_index = 0;
    if (count <= 0) return 0.0f;
    float errors[kMaxOffsets];
    for (int i = 0; i < count; ++i) {
      const float x = dx[i], y = dy[i], z = dz[i];
      errors[i] = x * (a[0] * x + 2.0f * (a[1] * y + a[2] * z + b[0])) +
                  y * (a[3] * y + 2.0f * (a[4] * z + b[1])) + z * (a[5] * z + 2.0f * b[2]) + c;
    }
    int best = 0;
    for (int i = 1; i < count; ++i) best = errors[i] < errors[best] ? i : best;
    *best_index = best;
    return errors[best];
  }
  static constexpr int kMaxOffsets = 136;

  // RMS distance (metres) for a squared error.
  float rms(float squared_error) const {
    return weight > 0.0f ? std::sqrt(std::max(0.0f, squared_error) / weight) : 0.0f;
  }

  // RMS distance (metres) to the planes at offset x.
  float rmsDistance(const Eigen::Vector3f& x) const {
    return weight > 0.0f ? std::sqrt(std::max(0.0f, error(x)) / weight) : 0.0f;
  }

  // Adds `other`, whose centre lies at offset t from this one's (other's x = this x - t).
  void absorb(const VertexQuadric& other, const Eigen::Vector3f& t) {
    // other(x - t) = x^T A x + 2 (b - A t)^T x + (t^T A t - 2 b^T t + c)
    const float at[3] = {other.a[0] * t.x() + other.a[1] * t.y() + other.a[2] * t.z(),
                         other.a[1] * t.x() + other.a[3] * t.y() + other.a[4] * t.z(),
                         other.a[2] * t.x() + other.a[4] * t.y() + other.a[5] * t.z()};
    for (int i = 0; i < 6; ++i) a[i] += other.a[i];
    b[0] += other.b[0] - at[0];
    b[1] += other.b[1] - at[1];
    b[2] += other.b[2] - at[2];
    c += t.x() * at[0] + t.y() * at[1] + t.z() * at[2] -
         2.0f * (other.b[0] * t.x() + other.b[1] * t.y() + other.b[2] * t.z()) + other.c;
    weight += other.weight;
  }
};

}  // namespace polyhedral_exploration
