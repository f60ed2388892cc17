#pragma once
// Brute-force oracles for capsule-mesh distances, independent of the library's kernel
// (lib/src/collision/segment_distance.hpp): the point-triangle distance by projection onto the
// plane, and the segment-triangle distance as the minimum over the segment of that convex
// function, by golden-section search. Used by the tests and the mesh fuzz harness.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "arcik/collision/obstacle.hpp"
#include "arcik/kinematics/capsule_chain.hpp"

namespace arcik::reference {

inline double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance from p to the triangle: the foot of p on the plane when it lies inside (barycentric
// weights by areas), else the nearest of the three edges. Degenerate triangles: edges only.
inline double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  double d = std::min({pointSegmentDistance(p, a, b), pointSegmentDistance(p, b, c), pointSegmentDistance(p, c, a)});
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0.0) {
    const Eigen::Vector3d foot = p - (n.dot(p - a) / n2) * n;
    const double u = (c - b).cross(foot - b).dot(n), v = (a - c).cross(foot - c).dot(n),
                 w = (b - a).cross(foot - a).dot(n);
    if (u >= 0.0 && v >= 0.0 && w >= 0.0) d = std::min(d, (p - foot).norm());
  }
  return d;
}

// min over t in [0, 1] of pointTriangleDistance(p + t (q - p)): convex in t, golden section
// (200 steps) plus both ends.
inline double segmentTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto f = [&](double t) { return pointTriangleDistance(p + t * (q - p), a, b, c); };
  constexpr double g = 0.6180339887498949;
  double lo = 0.0, hi = 1.0, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 200; ++k) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f1, f2, f(0.0), f(1.0)});
}

// Signed capsule-mesh distance as docs/collision.md defines it, over every triangle: the axis
// distance to the surface minus the radius (world frame: the mesh's vertices under its pose).
inline double capsuleMeshDistance(const Capsule& cap, const Obstacle& mesh) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.mesh->triangles)
    d = std::min(d, segmentTriangleDistance(cap.a, cap.b, mesh.pose * mesh.mesh->vertices[static_cast<std::size_t>(t[0])],
                                            mesh.pose * mesh.mesh->vertices[static_cast<std::size_t>(t[1])],
                                            mesh.pose * mesh.mesh->vertices[static_cast<std::size_t>(t[2])]));
  return d - cap.radius;
}

}  // namespace arcik::reference
