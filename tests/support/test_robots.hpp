#pragma once
// Robots shared by several test files.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "arcik/model/robot.hpp"

namespace arcik::testing {

// Three extensible sections (length in [length_min, length_max], home `length`) with free
// bending planes (9 variables) on a base moved by `offset` and turned 0.3 rad about (1, 0.5, 0).
inline Robot extensibleOnPlacedBase(double length, double length_min, double length_max, const Eigen::Vector3d& offset,
                                    double radius = 0.0, const std::string& name = "extensible3") {
  std::vector<Section> s(3);
  for (auto& x : s) {
    x.length = length;
    x.length_free = true;
    x.length_min = length_min;
    x.length_max = length_max;
    x.phi_free = true;
    x.radius = radius;
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(offset);
  base.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 0.5, 0.0).normalized()));
  return Robot(s, name, RotationConvention::webster_jones, base);
}

}  // namespace arcik::testing
