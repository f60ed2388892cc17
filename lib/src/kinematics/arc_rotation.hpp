#pragma once
// The rotation of one constant-curvature arc, shared by the FK and the capsule chain (internal,
// not installed).

#include <Eigen/Core>

#include "arcik/model/robot.hpp"

namespace arcik::detail {

// R = Rz(phi) Ry(theta) Rz(-phi) (Webster & Jones 2010) from cos/sin of theta (c, s) and of
// phi (cp, sp): the rotation by theta about (-sp, cp, 0).
inline Eigen::Matrix3d arcRotation(double c, double s, double cp, double sp) {
  const double v = 1.0 - c;
  Eigen::Matrix3d r;
  r << 1.0 - v * cp * cp, -v * cp * sp, s * cp,
      -v * cp * sp, 1.0 - v * sp * sp, s * sp,
      -s * cp, -s * sp, c;
  return r;
}

// The rotation of a section's end frame in `convention` (RotationConvention): the paper's
// rot(u, theta) with u = (sp, cp, 0) is Rz(-phi) Ry(theta) Rz(phi), the form above at -phi.
inline Eigen::Matrix3d arcRotation(double c, double s, double cp, double sp, RotationConvention convention) {
  return arcRotation(c, s, cp, convention == RotationConvention::paper ? -sp : sp);
}

}  // namespace arcik::detail
