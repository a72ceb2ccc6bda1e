// Contribution values of grid mesh vertices (thesis 3.5, 3.7): how much the shape changes when a
// vertex is removed, in metres. The reduction removes the lowest-valued vertex first.
#pragma once

#include <Eigen/Core>

namespace polyhedral_exploration {

// Thesis -m: how the contribution of an interior vertex is measured.
enum class ContributionMethod : int {
  kLsq = 0,       // |z_P - z| against the least-squares plane z = a x + b y + d (Eq. 3.3-3.6)
  kCentroid = 1,  // distance to the centroid of the neighbours (Eq. 3.1-3.2)
  kPlane = 2,     // perpendicular distance to the total-least-squares plane of the neighbours
  // Not in the thesis: RMS distance to all original faces the vertex has absorbed (a quadric,
  // Garland-Heckbert), at the neighbour it would collapse onto. Unlike 0-2 it remembers what
  // earlier removals took away, so errors do not pile up. Computed by the reducer.
  kQuadric = 3,
};

// Thesis Eq. 3.3-3.6: fits z = a x + b y + d to the neighbours (camera frame) and returns
// |z_P - (a x_P + b y_P + d)|. Solved in coordinates centred on P, which is the same fit, better
// conditioned. When the neighbours' x-y projections are collinear (a plane containing the viewing
// direction, where z = a x + b y + d has no solution) it falls back to kPlane.
double lsqContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours, int count);

// Thesis Eq. 3.1-3.2: ||P - C|| with C the mean of the neighbours (Eq. 3.1 prints the sums; the
// centroid is the sums divided by k).
double centroidContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours,
                            int count);

// Perpendicular distance of P to the total-least-squares plane through the neighbours; unlike
// Eq. 3.3 it is well defined for surfaces parallel to the optical axis (floors, side walls).
double planeContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours,
                         int count);

double contribution(ContributionMethod method, const Eigen::Vector3f& point,
                    const Eigen::Vector3f* neighbours, int count);

// Thesis Eq. 3.7 (Latecki-Lakaemper relevance) of the curve vertex B between A and F:
// K = beta * l1 * l2 / (l1 + l2), beta the turn angle (radians) from segment AB to BF, l1 = |AB|,
// l2 = |BF|. Metres, comparable with the other contribution values (about the distance of B from
// the chord AF for small turns).
double curveRelevance(const Eigen::Vector3f& previous, const Eigen::Vector3f& point,
                      const Eigen::Vector3f& next);

}  // namespace polyhedral_exploration
