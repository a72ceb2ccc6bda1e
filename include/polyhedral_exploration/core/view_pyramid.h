// The part of space a pinhole camera's image sees: the pyramid from its optical centre through the
// image's outer pixel edges, and the distance from the centre to what of a triangle lies inside.
#pragma once

#include <array>

#include <Eigen/Core>

#include "polyhedral_exploration/core/pinhole_intrinsics.h"

namespace polyhedral_exploration {

class ViewPyramid {
 public:
  // The pyramid of an image of width x height pixels (pixel centres at integers, so the image
  // spans -0.5 .. width - 0.5 in u) with the given intrinsics; camera optical frame.
  ViewPyramid(const PinholeIntrinsics& intrinsics, int width, int height);

  // Metres from the optical centre to the nearest point of triangle (a, b, c) (camera optical
  // frame) that lies inside the pyramid; +infinity when none does.
  double distanceTo(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c) const;

 private:
  // Inward normals of the four side planes through the optical centre, and of z >= 0.
  std::array<Eigen::Vector3d, 5> normals_;
};

}  // namespace polyhedral_exploration
