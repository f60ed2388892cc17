#pragma once
// Closest points between segments and points (Ericson, Real-Time Collision Detection, 2005,
// sections 5.1.2 and 5.1.9). Private to the library: capsules are segments with a radius, so
// capsule-sphere and capsule-capsule signed distances are exact and allocation-free.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace arcik::detail {

// Closest point to p on segment [a, b].
inline Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) * ab;
}

// Closest points c1 on [p1, q1] and c2 on [p2, q2].
inline void closestSegmentSegment(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                  const Eigen::Vector3d& q2, Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
  constexpr double eps = 1e-18;
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s, t;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      t = 0.0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      // Parallel segments (denom 0): any s works; take 0 and let the clamps below fix t and s.
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

// Signed distance between two swept spheres given the closest points of their cores, and the
// surface points: c1 -> c1 + r1 n, c2 -> c2 - r2 n with n from c1 to c2. `fallback` is the
// direction used when the cores touch (any unit vector perpendicular to a core).
inline double sweptSphereDistance(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2, double r2,
                                  const Eigen::Vector3d& fallback, Eigen::Vector3d* p1, Eigen::Vector3d* p2) {
  const Eigen::Vector3d d = c2 - c1;
  const double len = d.norm();
  if (p1 || p2) {
    const Eigen::Vector3d n = len > 0.0 ? Eigen::Vector3d(d / len) : fallback;
    if (p1) *p1 = c1 + r1 * n;
    if (p2) *p2 = c2 - r2 * n;
  }
  return len - r1 - r2;
}

// A unit vector perpendicular to v (any, when v is 0).
inline Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d w = std::abs(v.x()) < 0.9 * v.norm() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d p = v.cross(w);
  const double n = p.norm();
  return n > 0.0 ? Eigen::Vector3d(p / n) : Eigen::Vector3d::UnitX();
}

}  // namespace arcik::detail

namespace arcik::detail {

// Signed distance of p to a convex solid centred at the origin, with the nearest surface
// point q and the outward unit normal n there (p = q + sd n up to the sign convention).
struct SurfacePoint {
  double sd;
  Eigen::Vector3d q, n;
};

// Axis-aligned box of half extents h.
inline SurfacePoint boxSurface(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = p.cwiseAbs() - h;
  SurfacePoint s;
  if ((d.array() > 0.0).any()) {
    s.q = p.cwiseMax(-h).cwiseMin(h);
    const Eigen::Vector3d v = p - s.q;
    s.sd = v.norm();
    s.n = v / s.sd;
  } else {
    int i = 0;
    s.sd = d.maxCoeff(&i);
    const double sign = p[i] < 0.0 ? -1.0 : 1.0;
    s.q = p;
    s.q[i] = sign * h[i];
    s.n = Eigen::Vector3d::Zero();
    s.n[i] = sign;
  }
  return s;
}

// Cylinder of radius r along z from -hl to hl.
inline SurfacePoint cylinderSurface(const Eigen::Vector3d& p, double r, double hl) {
  const double rho = std::hypot(p.x(), p.y());
  const Eigen::Vector3d u = rho > 0.0 ? Eigen::Vector3d(p.x() / rho, p.y() / rho, 0.0) : Eigen::Vector3d::UnitX();
  const double dr = rho - r, dz = std::abs(p.z()) - hl, sz = p.z() < 0.0 ? -1.0 : 1.0;
  SurfacePoint s;
  if (dr > 0.0 || dz > 0.0) {
    s.q = std::min(rho, r) * u;
    s.q.z() = std::clamp(p.z(), -hl, hl);
    const Eigen::Vector3d v = p - s.q;
    s.sd = v.norm();
    s.n = v / s.sd;
  } else if (dr > dz) {
    s.sd = dr;
    s.q = r * u;
    s.q.z() = p.z();
    s.n = u;
  } else {
    s.sd = dz;
    s.q = p;
    s.q.z() = sz * hl;
    s.n = Eigen::Vector3d(0, 0, sz);
  }
  return s;
}

// min over t in [0, 1] of sd(a + t (b - a)) for the signed distance function of a convex
// solid, which is convex along any line: golden-section search (64 steps shrink the interval
// by 0.618^64 ~ 4e-14) plus the two ends. Returns t at the minimum.
template <class Sdf>
inline double minimiseAlongSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Sdf&& sd) {
  constexpr double g = 0.6180339887498949;
  const Eigen::Vector3d ab = b - a;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = sd(a + x1 * ab), f2 = sd(a + x2 * ab);
  for (int k = 0; k < 64 && hi - lo > 1e-15; ++k) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = sd(a + x1 * ab);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = sd(a + x2 * ab);
    }
  }
  double t = f1 <= f2 ? x1 : x2, f = std::min(f1, f2);
  if (const double f0 = sd(a); f0 <= f) {
    t = 0.0;
    f = f0;
  }
  if (sd(b) < f) t = 1.0;
  return t;
}

}  // namespace arcik::detail

namespace arcik::detail {

// Closest point to p on triangle (a, b, c) by its Voronoi regions (Ericson 2005, 5.1.5).
// Requires a non-degenerate triangle (see triangleIsDegenerate); the result is always a point
// of the triangle (barycentric weights in [0, 1]).
inline Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Whether the triangle is too close to a segment or a point for its face formulas (zero or
// sub-1e-12 relative area, or not finite): it is then treated as its three edges, which is
// exact for a degenerate triangle and within its width for a sliver.
inline bool triangleIsDegenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double n2 = ab.cross(ac).squaredNorm();
  return !(n2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm());
}

// Closest points s on segment [p, q] and t on triangle (a, b, c); returns |s - t|^2 (0 up to
// rounding when the segment crosses the triangle). Segment vs triangle (Ericson 2005, 5.1.9):
// unless they intersect, a closest pair has an endpoint of the segment or a point of a
// triangle edge, so the minimum over the segment vs each edge (5.1.9), each endpoint vs the
// triangle (5.1.5) and the segment's crossing of the plane vs the triangle is exact. Every
// candidate is a pair of real points of the two sets: rounding errs by ulps, never by a pair
// that does not exist.
// Zero-length segments and degenerate triangles are handled (edges only).
inline double closestSegmentTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, const Eigen::Vector3d& c, Eigen::Vector3d& s,
                                     Eigen::Vector3d& t) {
  double best = std::numeric_limits<double>::infinity();
  s = p;
  t = a;
  auto consider = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    const double d2 = (x - y).squaredNorm();
    if (d2 < best) {
      best = d2;
      s = x;
      t = y;
    }
  };
  const bool flat = triangleIsDegenerate(a, b, c);
  if (!flat) {
    // Where the segment crosses the triangle's plane, x and its closest triangle point (x
    // itself when x is inside: distance 0 up to rounding). A segment in the plane (both ends
    // at 0) is left to the edge and endpoint candidates.
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    if (((dp <= 0.0 && dq >= 0.0) || (dp >= 0.0 && dq <= 0.0)) && dp != dq) {
      const Eigen::Vector3d x = p + std::clamp(dp / (dp - dq), 0.0, 1.0) * (q - p);
      consider(x, closestOnTriangle(x, a, b, c));
    }
    consider(p, closestOnTriangle(p, a, b, c));
    consider(q, closestOnTriangle(q, a, b, c));
  }
  Eigen::Vector3d x, y;
  closestSegmentSegment(p, q, a, b, x, y);
  consider(x, y);
  closestSegmentSegment(p, q, b, c, x, y);
  consider(x, y);
  closestSegmentSegment(p, q, c, a, x, y);
  consider(x, y);
  return best;
}

}  // namespace arcik::detail
