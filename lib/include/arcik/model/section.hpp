#pragma once
// One constant-curvature section (module) of a continuum robot.

#include <cmath>

namespace arcik {

constexpr double kPi = 3.14159265358979323846;

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Section {
  double length = 90.0;               // arc length of the backbone, mm (> 0)
  double phi = 0.0;                   // bending-plane angle about the local z axis, rad
  double theta_min = -2.0 * kPi / 3;  // bending-angle bounds, rad (paper Eq. 18)
  double theta_max = 2.0 * kPi / 3;
  bool phi_free = false;              // true: phi is a second variable within [phi_min, phi_max]
  double phi_min = -kPi;
  double phi_max = kPi;
  double radius = 0.0;                // backbone (tube) radius for collision checking, mm (>= 0)
};

}  // namespace arcik
